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
        head); the filter refuses when the lengths or the end sizes are too alike. At each
        height the landmark is the bone vertex of the cross-section slab with the largest
        projection onto the direction from the bone's section centroid to the other bone's
        section centroid at the same height. Output: vertex points with point arrays Label,
        PercentOfLength (realised), RequestedPercent, BoneVertexId; field data BoneLength,
        DistalEnd, LengthAxis (distal to proximal), DistalEndMethod, DistalEndReason.
      </Documentation>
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

      <StringVectorProperty name="Labels" command="AddLabel" clean_command="ClearLabels"
        repeat_command="1" number_of_elements_per_command="1" number_of_elements="0">
        <Documentation>Landmark labels, one per percentage (for the IOM radius e.g. CBP_R, CBD_R).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="Percentages" command="AddPercentage"
        clean_command="ClearPercentages" repeat_command="1"
        number_of_elements_per_command="1" number_of_elements="0">
        <Documentation>Percentage of bone length from the distal end for each label, 0..100 (e.g. 64, 53).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SlabThickness" command="SetSlabThickness"
        number_of_elements="1" default_values="2">
        <DoubleRangeDomain name="range" min="0.1" max="20" />
        <Documentation>Thickness (mm) of the cross-section slab searched at each height; widened with a warning when it holds fewer than 3 vertices.</Documentation>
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
        <Property name="SlabThickness" />
      </PropertyGroup>
      <PropertyGroup label="Distal end">
        <Property name="DistalEnd" />
        <Property name="DistalHint" />
        <Property name="MaxBoneGap" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Ligament Modeling" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
