<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="CheckBone" class="vtkCheckBone" label="Check Bone">
      <Documentation
        long_help="Checks that a surface is a usable bone in millimetres and passes it through with its largest extent and length."
        short_help="Bone checks (triangles, finite, millimetres) and size.">
        Runs the checks every filter of the plugin applies to its bones: triangles present,
        finite coordinates (no NaN or Inf), coordinates within 1e6 mm (1 km) of the origin,
        not only degenerate triangles, and a largest extent between 10 and 3000 mm (a smaller
        bone is taken to be in metres or centimetres, a larger one in micrometres, with the
        scale to apply). A bone that fails is an error naming BoneName. The output is the
        input surface unchanged, with field data MaxExtent (the largest side of its bounding
        box, mm) and MainAxisLength (its extent along the area-weighted principal axis, mm).
        The command-line tools run it on every bone before any work.
      </Documentation>
      <StringVectorProperty name="ErrorText" command="GetErrorText" information_only="1">
        <Documentation>The message of the last failed run; empty after a success.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WarningText" command="GetWarningText" information_only="1">
        <Documentation>The warnings of the last run, one a line; empty if none.</Documentation>
      </StringVectorProperty>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>The bone surface (triangles, mm).</Documentation>
      </InputProperty>
      <StringVectorProperty name="BoneName" command="SetBoneName" number_of_elements="1"
        default_values="Bone">
        <Documentation>The bone's name in the error messages (for example "BoneA (radius) bone.vtp").</Documentation>
      </StringVectorProperty>
      <PropertyGroup label="Messages">
        <Property name="BoneName" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Ligament Modeling" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
