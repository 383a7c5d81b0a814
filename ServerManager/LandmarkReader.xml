<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="LandmarkReader" class="vtkLandmarkReader" label="Landmark Reader">
      <Documentation
        long_help="Reads landmarks from 3D Slicer (.mrk.json, .fcsv), Scalismo (.json), MeshLab (.pp) or CSV (label,x,y,z) files as labelled points."
        short_help="Landmark file to labelled points.">
        Reads a landmark file as points with vertex cells and the string point array Label
        (the input the Ligament Sheet and Rigid Align filters take). Formats, chosen by the
        extension: 3D Slicer markups JSON (.mrk.json), Slicer fiducial CSV (.fcsv), Scalismo
        landmark JSON (.json; other JSON files are left to other readers), MeshLab picked
        points (.pp; points with active="0" are skipped) and CSV with the header
        label,x,y,z. Coordinates are in mm in the frame of the bone meshes, taken as LPS:
        Slicer files stating RAS are converted (x and y negated). Duplicate labels, missing
        fields, non-numeric or NaN coordinates and empty files are refused with a message
        naming the file and the line or field. See docs/LandmarkFiles.md.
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
        <Documentation>The landmark file.</Documentation>
      </StringVectorProperty>
      <Hints>
        <ReaderFactory extensions="mrk.json json fcsv pp csv"
          file_description="Landmark files (Slicer, Scalismo, MeshLab, CSV)" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
