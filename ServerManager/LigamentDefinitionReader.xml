<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="LigamentDefinitionReader" class="vtkLigamentDefinitionReader"
      label="Ligament Definition Reader">
      <Documentation
        long_help="Reads a ligament definition file (.json, format_version 1) as a table with one row per ligament."
        short_help="Ligament definition file to a table.">
        Reads a LigamentModeling ligament definition (such as Data/iom_definition.json: the
        ligaments between two bones, their landmark labels, percentages of bone length,
        widths, thickness, sample counts and the sources of the values) with the same
        checks as the IOM Ligaments filter; every problem is an error naming the file and
        the field. Output: a table with one row per ligament (Name, FullName, Mode,
        EndPointMode, BoneA, BoneB, LandmarkRoles, the label, Percent, Source and Note of
        each role BoneA1, BoneA2, BoneB1, BoneB2, BoneAMid, BoneBMid, WidthA, WidthB,
        Thickness, IntraBoneSamples, InterBoneSamples and the sources and notes of the
        values) and the file's global entries as field data (DefinitionName, Units,
        BoneAName, BoneBName, suffixes, defaults, SourceKeys, SourceCitations, SourceDOIs).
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
        <Documentation>The ligament definition file (.json).</Documentation>
      </StringVectorProperty>
      <Hints>
        <ReaderFactory extensions="json"
          file_description="LigamentModeling ligament definition" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
