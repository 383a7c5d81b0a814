<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="PrepareBone" class="vtkPrepareBone" label="Prepare Bone">
      <Documentation
        long_help="Makes a bone mesh model-ready: units to mm, CGAL repair, remeshing to about 3,000 vertices, length axis, ends and side as field data."
        short_help="Units, repair, resolution and anatomy of a bone mesh.">
        Prepares a bone surface from a segmentation, a musculoskeletal model or an anatomy
        database for the other filters. Repair first (CGAL Polygon Mesh Processing): merges
        duplicate points, removes degenerate and duplicate triangles, cuts non-manifold edges and
        vertices apart, orients consistently, stitches borders, removes small disconnected
        pieces and spike vertices, orients every piece outward, fills holes (cuts, the planar
        openings where a scan or segmentation ends, stay open unless FillHoles is Holes and
        cuts) and counts self-intersections (reported, not repaired). Units: the bone length
        (along the cut's normal for a partial bone, else the principal axis) is checked against
        the expected length of the bone type (radius 190-290 mm, ulna 210-320 mm, generic:
        ExpectedLengthRange; partial bones down to 5 % of the minimum) in mm, m, cm and um, in
        that order; an explicit unit or scale overrides. Resolution: CGAL isotropic remeshing
        (dense meshes are first coarsened by edge collapse) or Garland-Heckbert decimation to
        TargetVertices or TargetEdgeLength; the Hausdorff distance to the repaired mesh is
        reported (warning above Tolerance). Anatomy: length axis, length, distal and proximal
        ends (radius: distal at the larger end; ulna: at the smaller end; a partial bone: the
        intact end, the cut being proximal; or given), side (given, or told by the optional
        Reference input: a bone of the same type whose side is known, rigidly aligned to the
        prepared bone as it is and mirrored; the better fit tells the side, undetermined when
        the two RMS distances differ by less than SideRatioThreshold). Output field data:
        Units, UnitScale, UnitReason, the repair counts, ResolutionMethod, TargetEdgeLength,
        HausdorffDistance, MeanDistance, BoneLength, LengthAxis (distal to proximal when the
        distal end is known), LengthAxisMethod, PartialBone, DistalEnd, ProximalEnd,
        DistalEndMethod, DistalEndReason, Side, SideMethod (with a Reference also
        ReferenceSide, SideRMSDirect, SideRMSMirrored, SideRatio, SideRatioThreshold,
        SideFromReference), BoundaryEdges, Closed, Area, Volume,
        PreparationSummary. PlaceLandmarksByPercentage and LigamentSheet use LengthAxis and
        DistalEnd when present.
      </Documentation>
      <StringVectorProperty name="ErrorText" command="GetErrorText" information_only="1">
        <Documentation>The message of the last failed run; empty after a success.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WarningText" command="GetWarningText" information_only="1">
        <Documentation>The warnings of the last run, one a line; empty if none.</Documentation>
      </StringVectorProperty>
      <InputProperty name="Input" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>The bone surface (any polygons; triangulated here), in any units.</Documentation>
      </InputProperty>
      <InputProperty name="Landmarks" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>Optional labelled points (string point array Label), in the prepared bone's units (mm); DistalLandmark names the one near the distal end.</Documentation>
        <Hints><Optional /></Hints>
      </InputProperty>
      <InputProperty name="Reference" port_index="2" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>Optional bone surface of the same type (and the same part: full bone or the same segment) whose side is known, for example an atlas mean or a labelled bone (mm, m, cm or um: converted like the bone). The prepared bone is rigidly aligned to it (principal axes, ICP, one uniform scale) as it is and mirrored; the clearly better fit tells the side (Side, SideMethod with both RMS distances). Ignored for Side when Side is given (then only checked: a warning when they disagree).</Documentation>
        <Hints><Optional /></Hints>
      </InputProperty>

      <IntVectorProperty name="BoneType" command="SetBoneType" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Radius" />
          <Entry value="1" text="Ulna" />
          <Entry value="2" text="Generic" />
        </EnumerationDomain>
        <Documentation>Which bone: sets the expected length used for the units (radius 190-290 mm, ulna 210-320 mm; generic: ExpectedLengthRange) and the distal-end rule.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ExpectedLengthRange" command="SetExpectedLengthRange"
        number_of_elements="2" default_values="10 1000">
        <Documentation>Expected full length (mm, min max) of a Generic bone.</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="BoneType" value="2" /></Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="Units" command="SetUnits" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic (mm, m, cm, um)" />
          <Entry value="1" text="Millimetres" />
          <Entry value="2" text="Centimetres" />
          <Entry value="3" text="Metres" />
          <Entry value="4" text="Explicit scale factor" />
          <Entry value="5" text="Normalise to the typical length" />
        </EnumerationDomain>
        <Documentation>
          Automatic: the first of mm, m, cm, um that puts the bone length in the expected range
          (refused with a message when none does). Normalise: arbitrary units, scaled so that
          the length is the middle of the expected range (say so when you report results).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ScaleFactor" command="SetScaleFactor" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="1e-6" max="1e6" />
        <Documentation>Millimetres per input unit (Units = Explicit scale factor).</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Units" value="4" /></Hints>
      </DoubleVectorProperty>

      <IntVectorProperty name="FillHoles" command="SetFillHoles" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="None" />
          <Entry value="1" text="Holes, keep cuts open" />
          <Entry value="2" text="Holes and cuts" />
        </EnumerationDomain>
        <Documentation>Which openings to close (CGAL triangulate_and_refine_hole). A cut is a planar boundary loop at least half the bone's width across (the end of a partial shaft); other loops are holes.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RemoveSmallComponents" command="SetRemoveSmallComponents"
        number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Remove disconnected pieces with fewer than 5 % of the triangles of the largest.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RemoveSpikes" command="SetRemoveSpikes" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Move spike vertices (far off the centroid of their neighbours) onto that centroid.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SpikeFactor" command="SetSpikeFactor" number_of_elements="1"
        default_values="8" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1.5" max="100" />
        <Documentation>A vertex is a spike when its distance to its neighbours' centroid exceeds this many times their mean distance to that centroid.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="ResolutionMethod" command="SetResolutionMethod" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Keep" />
          <Entry value="1" text="Isotropic remeshing" />
          <Entry value="2" text="Decimation" />
        </EnumerationDomain>
        <Documentation>Isotropic remeshing (CGAL isotropic_remeshing; near-equilateral triangles, refines coarse bones and coarsens dense ones) or decimation (CGAL edge collapse with Garland-Heckbert costs; coarsens only).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TargetVertices" command="SetTargetVertices" number_of_elements="1" default_values="3000">
        <IntRangeDomain name="range" min="100" max="200000" />
        <Documentation>Vertices wanted (about; 3,000 as in the paper). Used when TargetEdgeLength is 0.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TargetEdgeLength" command="SetTargetEdgeLength" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="100" />
        <Documentation>Edge length wanted (mm); 0 = derived from TargetVertices and the surface area.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="RemeshingIterations" command="SetRemeshingIterations"
        number_of_elements="1" default_values="3" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="20" />
        <Documentation>Iterations of isotropic remeshing.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Tolerance" command="SetTolerance" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0.001" max="100" />
        <Documentation>Largest acceptable Hausdorff distance (mm) between the repaired and the remeshed bone; above it the filter warns.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="DistalEnd" command="SetDistalEnd" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic" />
          <Entry value="1" text="Towards -axis" />
          <Entry value="2" text="Towards +axis" />
          <Entry value="3" text="Nearer to DistalHint" />
          <Entry value="4" text="Nearer to a landmark" />
        </EnumerationDomain>
        <Documentation>
          Which end is distal. Automatic: a partial bone's intact end (the cut is taken as
          proximal, as for distal segments from wrist CT); a full radius: the larger end
          (distal flare vs radial head); a full ulna: the smaller end (ulnar head vs
          olecranon); the ends must differ by 15 % in largest section diameter, else (and for
          generic bones) the distal end is left undetermined with a warning. Axis sign:
          largest coordinate component positive.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="DistalHint" command="SetDistalHint" number_of_elements="3" default_values="0 0 0">
        <Documentation>A point near the distal end, in mm (DistalEnd = Nearer to DistalHint).</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="DistalEnd" value="3" /></Hints>
      </DoubleVectorProperty>
      <StringVectorProperty name="DistalLandmark" command="SetDistalLandmark" number_of_elements="1" default_values="">
        <Documentation>Label of the landmark near the distal end (DistalEnd = Nearer to a landmark).</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="DistalEnd" value="4" /></Hints>
      </StringVectorProperty>
      <IntVectorProperty name="Side" command="SetSide" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Unknown" />
          <Entry value="1" text="Left" />
          <Entry value="2" text="Right" />
        </EnumerationDomain>
        <Documentation>The body side, stored as field data Side (SideMethod "given"); overrides the Reference. Unknown: told by the Reference input when connected (a single bone's shape does not tell its side without a reference), else unknown.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ReferenceSide" command="SetReferenceSide" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="From the Reference's field data Side" />
          <Entry value="1" text="Left" />
          <Entry value="2" text="Right" />
        </EnumerationDomain>
        <Documentation>The side of the Reference bone: its field data Side (a PrepareBone output with Side given), or left or right. Refused when taken from field data that has no left/right Side.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SideRatioThreshold" command="SetSideRatioThreshold"
        number_of_elements="1" default_values="1.2" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1.01" max="10" />
        <Documentation>The worse of the two Reference fits (as it is, mirrored) must have at least this many times the RMS distance of the better one; below it the side is undetermined (a nearly mirror-symmetric shape, such as the synthetic demo bones or a cylinder).</Documentation>
      </DoubleVectorProperty>

      <PropertyGroup label="Units">
        <Property name="BoneType" />
        <Property name="ExpectedLengthRange" />
        <Property name="Units" />
        <Property name="ScaleFactor" />
      </PropertyGroup>
      <PropertyGroup label="Repair">
        <Property name="FillHoles" />
        <Property name="RemoveSmallComponents" />
        <Property name="RemoveSpikes" />
        <Property name="SpikeFactor" />
      </PropertyGroup>
      <PropertyGroup label="Resolution">
        <Property name="ResolutionMethod" />
        <Property name="TargetVertices" />
        <Property name="TargetEdgeLength" />
        <Property name="RemeshingIterations" />
        <Property name="Tolerance" />
      </PropertyGroup>
      <PropertyGroup label="Anatomy">
        <Property name="DistalEnd" />
        <Property name="DistalHint" />
        <Property name="DistalLandmark" />
        <Property name="Side" />
        <Property name="Reference" />
        <Property name="ReferenceSide" />
        <Property name="SideRatioThreshold" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Ligament Modeling" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
