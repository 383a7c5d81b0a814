<ServerManagerConfiguration>
  <ProxyGroup name="internal_writers">
    <!-- The VTK writer itself; the "writers" proxy below wraps it in vtkParallelSerialWriter,
         which gathers the data to rank 0 under MPI (pvbatch in symmetric mode) and writes one file. -->
    <Proxy name="ShapeModelWriterCore" class="vtkShapeModelWriter">
      <StringVectorProperty name="ErrorText" command="GetErrorText" information_only="1">
        <Documentation>The message of the last failed run; empty after a success.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WarningText" command="GetWarningText" information_only="1">
        <Documentation>The warnings of the last run, one a line; empty if none.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="WriteLandmarkFile" command="SetWriteLandmarkFile"
        number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Also write the landmarks as Scalismo landmark JSON (NAME.landmarks.json) when the
          model has landmarks.
        </Documentation>
      </IntVectorProperty>
    </Proxy>
  </ProxyGroup>
  <ProxyGroup name="writers">
    <PSWriterProxy name="ShapeModelWriter" class="vtkParallelSerialWriter"
      file_name_method="SetFileName" label="Shape Model Writer"
      base_proxygroup="internal_writers" base_proxyname="ParallelSerialWriter">
      <Documentation
        long_help="Writes a shape model (mean mesh with Mode0.. point arrays and Variance field data) as a Statismo 0.9 .h5 file."
        short_help="Write a Statismo shape model.">
        Writes the input, a triangle mesh whose points are the model mean with 3-component
        point arrays Mode0, Mode1, ... (each mode scaled by sqrt(variance)) and field data
        Variance (one value per mode) and optionally NoiseVariance, BuildTime, BuilderName and
        landmarks (LandmarkLabels, LandmarkPointIds, LandmarkPositions), as a Statismo HDF5
        shape model, version 0.9, readable by Statismo and Scalismo. Landmarks go into a
        /landmarks group and into the Scalismo landmark file NAME.landmarks.json next to it.
        The file is written to a temporary file and renamed, so it is never half-written.
        This is the output format of BuildShapeModel and of the Shape Model Reader (with every
        Mode weight at 0).
      </Documentation>
      <SubProxy>
        <Proxy name="Writer" proxygroup="internal_writers" proxyname="ShapeModelWriterCore" />
        <ExposedProperties>
          <Property name="WriteLandmarkFile" />
          <Property name="ErrorText" />
          <Property name="WarningText" />
        </ExposedProperties>
      </SubProxy>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>The shape model as a mean mesh with Mode arrays and Variance field data.</Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1">
        <Documentation>The .h5 file to write.</Documentation>
      </StringVectorProperty>
      <Hints>
        <Property name="Input" show="0" />
        <Property name="FileName" show="0" />
        <WriterFactory extensions="h5" file_description="Statismo shape model" />
      </Hints>
    </PSWriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
