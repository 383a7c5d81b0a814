<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="ExtrudeLigament" class="vtkExtrudeLigament" label="Extrude Ligament">
      <Documentation
        long_help="Closes a ligament sheet into a watertight solid of a given thickness (mm)."
        short_help="Ligament sheet to closed solid.">
        Closes an open, consistently oriented ligament sheet (the output of Ligament Sheet)
        into a watertight, manifold, outward-oriented solid: the sheet, its offset by
        Thickness millimetres along the vertex normals, and side walls. The bone-contact point
        arrays (BoneContact, BoneVertexId) are kept on both layers and a Layer array (0 sheet,
        1 offset) is added. Field data: Thickness, SheetArea and Volume (= area x thickness
        for a flat sheet), MovedOntoBone. With the two bones connected (BoneA and BoneB:
        Ligament Sheet's outputs 1 and 2) the solid conforms to them: at every bone-contact
        vertex the top layer is laid onto the bone, the thickness along the bone's surface (the
        insertion footprint: the solid's end faces lie on the bone), and those vertices are
        inserted into the bones (outputs 1 and 2); any other solid vertex that would lie inside
        a bone is moved onto its surface. A thickness that folds the offset surface is refused.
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
        <Documentation>The ligament sheet (triangle surface with a boundary).</Documentation>
      </InputProperty>
      <InputProperty name="BoneA" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Hints><Optional /></Hints>
        <Documentation>Optional: bone A of the sheet (Ligament Sheet's output BoneA); with BoneB the solid conforms to the bones.</Documentation>
      </InputProperty>
      <InputProperty name="BoneB" port_index="2" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Hints><Optional /></Hints>
        <Documentation>Optional: bone B of the sheet (Ligament Sheet's output BoneB).</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="Thickness" command="SetThickness" number_of_elements="1"
        default_values="1.3">
        <DoubleRangeDomain name="range" min="0.1" max="10" />
        <Documentation>
          Ligament thickness in millimetres (IOM central band 1.3 +/- 0.2 mm, Noda et al. 2009;
          the modelling paper uses 1 to 4 mm).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Centered" command="SetCentered" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Off: the sheet is the bottom face, so its bone-contact vertices stay exactly on the
          bone vertices (for FE boundary conditions). On: the sheet is the mid-surface.
        </Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Thickness">
        <Property name="Thickness" />
        <Property name="Centered" />
      </PropertyGroup>
      <OutputPort name="Solid" index="0" />
      <OutputPort name="BoneA" index="1" />
      <OutputPort name="BoneB" index="2" />
      <Hints>
        <ShowInMenu category="Ligament Modeling" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
