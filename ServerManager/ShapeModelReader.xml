<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="ShapeModelReader" class="vtkShapeModelReader"
      label="Shape Model Reader">
      <Documentation
        long_help="Reads a Statismo (0.9) shape model (.h5) and shows the instance for the mode weights Mode0..Mode9 (in standard deviations)."
        short_help="Statismo shape model instance.">
        Reads a statistical shape model in the Statismo HDF5 layout, version 0.9, as written
        by Statismo, Scalismo and LigamentModeling (see docs/ShapeModelFiles.md). Output
        Instance: the triangle mesh mean + sum of Mode_j weight x sqrt(variance_j) x basis_j,
        with the modes as 3-component point arrays Mode0, Mode1, ... (scaled by
        sqrt(variance)) and field data Variance, NoiseVariance, Rank, ModeWeights, BuildTime,
        BuilderName and the landmarks (LandmarkLabels, LandmarkPointIds, LandmarkPositions).
        Output Landmarks: the model's landmarks as labelled points (point array Label);
        landmarks attached to a vertex move with the instance. Drag the Mode sliders (-3..3
        standard deviations) to see the shape vary; the file is read once.
      </Documentation>
      <StringVectorProperty name="ErrorText" command="GetErrorText" information_only="1">
        <Documentation>The message of the last failed run; empty after a success.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WarningText" command="GetWarningText" information_only="1">
        <Documentation>The warnings of the last run, one a line; empty if none.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
        animateable="0" panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>The Statismo shape model (.h5).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="Mode0" command="SetMode0" number_of_elements="1"
        default_values="0">
        <DoubleRangeDomain name="range" min="-3" max="3" />
        <Documentation>Weight of mode 0 in standard deviations (0 = mean).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Mode1" command="SetMode1" number_of_elements="1"
        default_values="0">
        <DoubleRangeDomain name="range" min="-3" max="3" />
        <Documentation>Weight of mode 1 in standard deviations (0 = mean).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Mode2" command="SetMode2" number_of_elements="1"
        default_values="0">
        <DoubleRangeDomain name="range" min="-3" max="3" />
        <Documentation>Weight of mode 2 in standard deviations (0 = mean).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Mode3" command="SetMode3" number_of_elements="1"
        default_values="0">
        <DoubleRangeDomain name="range" min="-3" max="3" />
        <Documentation>Weight of mode 3 in standard deviations (0 = mean).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Mode4" command="SetMode4" number_of_elements="1"
        default_values="0">
        <DoubleRangeDomain name="range" min="-3" max="3" />
        <Documentation>Weight of mode 4 in standard deviations (0 = mean).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Mode5" command="SetMode5" number_of_elements="1"
        default_values="0">
        <DoubleRangeDomain name="range" min="-3" max="3" />
        <Documentation>Weight of mode 5 in standard deviations (0 = mean).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Mode6" command="SetMode6" number_of_elements="1"
        default_values="0">
        <DoubleRangeDomain name="range" min="-3" max="3" />
        <Documentation>Weight of mode 6 in standard deviations (0 = mean).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Mode7" command="SetMode7" number_of_elements="1"
        default_values="0">
        <DoubleRangeDomain name="range" min="-3" max="3" />
        <Documentation>Weight of mode 7 in standard deviations (0 = mean).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Mode8" command="SetMode8" number_of_elements="1"
        default_values="0">
        <DoubleRangeDomain name="range" min="-3" max="3" />
        <Documentation>Weight of mode 8 in standard deviations (0 = mean).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Mode9" command="SetMode9" number_of_elements="1"
        default_values="0">
        <DoubleRangeDomain name="range" min="-3" max="3" />
        <Documentation>Weight of mode 9 in standard deviations (0 = mean).</Documentation>
      </DoubleVectorProperty>
      <PropertyGroup label="Mode Weights (standard deviations)">
        <Property name="Mode0" />
        <Property name="Mode1" />
        <Property name="Mode2" />
        <Property name="Mode3" />
        <Property name="Mode4" />
        <Property name="Mode5" />
        <Property name="Mode6" />
        <Property name="Mode7" />
        <Property name="Mode8" />
        <Property name="Mode9" />
      </PropertyGroup>
      <OutputPort name="Instance" index="0" />
      <OutputPort name="Landmarks" index="1" />
      <Hints>
        <ReaderFactory extensions="h5" file_description="Statismo shape model" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
