<ServerManagerConfiguration>
  <ProxyGroup name="writers">
    <WriterProxy name="LandmarkWriter" class="vtkLandmarkWriter" label="Landmark Writer"
      supports_parallel="1">
      <Documentation
        long_help="Writes labelled points as a landmark file: .mrk.json or .fcsv (3D Slicer), .json (Scalismo), .pp (MeshLab) or .csv (label,x,y,z)."
        short_help="Labelled points to a landmark file.">
        Writes the points of a point set with their labels (string point array Label; if
        missing, L0, L1, ...) in the format of the file extension: 3D Slicer markups JSON
        (.mrk.json) or fiducial CSV (.fcsv), both stating coordinateSystem LPS; Scalismo
        landmark JSON (.json); MeshLab picked points (.pp); CSV label,x,y,z (.csv). Numbers
        are written round-trip exact, coordinates unchanged (mm, mesh frame). The file is
        written to a temporary file in the same folder and renamed. Duplicate or empty
        labels and NaN points are refused. See docs/LandmarkFiles.md.
      </Documentation>
      <StringVectorProperty name="ErrorText" command="GetErrorText" information_only="1">
        <Documentation>The message of the last failed run; empty after a success.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WarningText" command="GetWarningText" information_only="1">
        <Documentation>The warnings of the last run, one a line; empty if none.</Documentation>
      </StringVectorProperty>
      <InputProperty name="Input" command="SetInputConnection" panel_visibility="never">
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>The labelled points.</Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
        panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>The file to write (.mrk.json, .fcsv, .json, .pp, .csv).</Documentation>
      </StringVectorProperty>
      <Hints>
        <Property name="Input" show="0" />
        <Property name="FileName" show="0" />
        <WriterFactory extensions="mrk.json json fcsv pp csv"
          file_description="Landmark file (Slicer, Scalismo, MeshLab, CSV)" />
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
