<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="PlaceLandmarksByPercentage" class="vtkPlaceLandmarksByPercentage"
      label="Place Landmarks By Percentage">
      <Documentation
        long_help="Landmarks at percentages of bone length from the distal end, on the interosseous crest facing the other bone (mm)."
        short_help="Landmarks at percentages of bone length on the crest.">
        Places labelled landmarks on a bone (millimetres) at given percentages of its length
        measured from the distal end, on the border facing the other bone of the pair (for the
        forearm: the interosseous crest). The length axis is the bone's principal axis (its
        sign: largest coordinate component positive); the bone length is the extent along it.
        The distal end is given (-axis, +axis, or the end nearer a hint point) or detected:
        the longer bone of the pair is taken as the ulna, the shorter as the radius; the
        radius is distal at its larger end (distal flare), the ulna at its smaller end (ulnar
        head); the filter refuses when the lengths or the end sizes are too alike. The crest
        facing the other bone is found on cross-sections normal to the length axis, every
        Section Spacing mm: in each, the contour points whose outward normal faces the other
        bone (within Facing Half Angle) are scored by their sharpness (the turning angle of
        the contour over +/- Sharpness Window mm) plus Facing Weight x the cosine of their
        facing angle, and one continuous curve through the sections maximises the total score
        (dynamic programming; Continuity Weight penalises the change of its angle about the
        section centroid). Where the border is sharp the sharpest facing point wins, where it
        is round the most directly facing one. Each landmark is the crest point at its
        height, on the bone surface. Output 0 (Landmarks): vertex points with point arrays
        Label, PercentOfLength (realised), RequestedPercent, BoneVertexId (nearest vertex),
        VertexDistance, CrestTurning, FacingAngle; field data BoneLength, MeasuredLength,
        DistalEnd, LengthAxis (distal to proximal), DistalEndMethod, DistalEndReason. Output 1
        (Crest): the crest as a polyline with Height, PercentOfLength, Turning, FacingAngle.
        A partial bone (a distal CT segment, PrepareBone's PartialBone) needs Bone Length, the
        whole bone's length; a percentage beyond the segment is refused ("no crest in the
        segment").
      </Documentation>
      <StringVectorProperty name="ErrorText" command="GetErrorText" information_only="1">
        <Documentation>The message of the last failed run; empty after a success.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WarningText" command="GetWarningText" information_only="1">
        <Documentation>The warnings of the last run, one a line; empty if none.</Documentation>
      </StringVectorProperty>
      <InputProperty name="Bone" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>The bone to place landmarks on (triangle surface, mm).</Documentation>
      </InputProperty>
      <InputProperty name="OtherBone" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>The other bone of the pair, in the same frame (for the radius: the ulna).</Documentation>
      </InputProperty>
      <InputProperty name="AtHeightsOf" port_index="2" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Hints><Optional /></Hints>
        <Documentation>Optional labelled points (string point array Label, e.g. the output of Transfer Landmarks): each is placed on the crest at its own height, so a landmark keeps how far along the bone the shape model put it and lies on the interosseous border; Labels and Percentages are then ignored. Output point array MovedBy: mm from the given point.</Documentation>
      </InputProperty>

      <StringVectorProperty name="Labels" command="AddLabel" clean_command="ClearLabels"
        repeat_command="1" number_of_elements_per_command="1" number_of_elements="0">
        <Documentation>Landmark labels, one per percentage (for the IOM radius e.g. CBP_R, CBD_R).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="Percentages" command="AddPercentage"
        clean_command="ClearPercentages" repeat_command="1"
        number_of_elements_per_command="1" number_of_elements="0">
        <Documentation>Percentage of bone length from the distal end for each label, 0..100 (e.g. 64, 53).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BoneLength" command="SetBoneLength"
        number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="10000" />
        <Documentation>The whole bone's length in mm that the percentages refer to; 0 (default) uses the bone's measured extent along its axis. Give it for a partial bone (a distal CT segment), whose extent is not the bone's length.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SectionSpacing" command="SetSectionSpacing"
        number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0.05" max="50" />
        <Documentation>Distance (mm) between the cross-sections on which the crest is searched.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SharpnessWindow" command="SetSharpnessWindow"
        number_of_elements="1" default_values="2">
        <DoubleRangeDomain name="range" min="0.05" max="50" />
        <Documentation>Arc length (mm) on each side of a contour point over which its turning angle (sharpness) is measured: about the size of the crest's rounding; larger values ignore mesh noise.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FacingHalfAngle" command="SetFacingHalfAngle"
        number_of_elements="1" default_values="45" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1" max="180" />
        <Documentation>Contour points whose outward normal is within this angle (degrees) of the direction to the other bone are crest candidates.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FacingWeight" command="SetFacingWeight"
        number_of_elements="1" default_values="30" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000" />
        <Documentation>Degrees of sharpness that facing the other bone squarely is worth (the score is turning angle + weight x cosine of the facing angle); it decides where the border is round.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ContinuityWeight" command="SetContinuityWeight"
        number_of_elements="1" default_values="0.5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000" />
        <Documentation>Penalty per squared degree of change of the crest's angle about the section centroid per mm of height: keeps the crest one continuous curve.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="DistalEnd" command="SetDistalEnd" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic" />
          <Entry value="1" text="Towards -axis" />
          <Entry value="2" text="Towards +axis" />
          <Entry value="3" text="Nearer to DistalHint" />
        </EnumerationDomain>
        <Documentation>
          Which end of the length axis is distal: detected from the shapes of the two bones
          (radius: larger end; ulna: smaller end; the longer bone is the ulna), the -axis or
          +axis end (axis sign: largest coordinate component positive), or the end nearer
          the DistalHint point.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="DistalHint" command="SetDistalHint" number_of_elements="3"
        default_values="0 0 0">
        <Documentation>A point near the distal end (used when DistalEnd is Nearer to DistalHint).</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
          property="DistalEnd" value="3" /></Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaxBoneGap" command="SetMaxBoneGap" number_of_elements="1"
        default_values="30" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1" max="1000" />
        <Documentation>An OtherBone farther than this from Bone at their closest (mm) is refused as being in another frame.</Documentation>
      </DoubleVectorProperty>

      <PropertyGroup label="Landmarks">
        <Property name="Labels" />
        <Property name="Percentages" />
        <Property name="BoneLength" />
      </PropertyGroup>
      <PropertyGroup label="Crest">
        <Property name="SectionSpacing" />
        <Property name="SharpnessWindow" />
        <Property name="FacingHalfAngle" />
        <Property name="FacingWeight" />
        <Property name="ContinuityWeight" />
      </PropertyGroup>
      <PropertyGroup label="Distal end">
        <Property name="DistalEnd" />
        <Property name="DistalHint" />
        <Property name="MaxBoneGap" />
      </PropertyGroup>
      <OutputPort name="Landmarks" index="0" />
      <OutputPort name="Crest" index="1" />
      <Hints>
        <ShowInMenu category="Ligament Modeling" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
