<ServerManagerConfiguration>
  <ProxyGroup name="writers">
    <WriterProxy name="AbaqusWriter" class="vtkAbaqusWriter" label="Abaqus input file"
      supports_parallel="1">
      <Documentation
        long_help="Writes a tetrahedral ligament mesh as an Abaqus input file (.inp) with bone-contact node sets and the outer surface."
        short_help="Tetrahedral ligament mesh to Abaqus input file (.inp).">
        Writes the tetrahedral ligament mesh (the output of Tetrahedralize Ligament) as an
        Abaqus input file: *NODE, *ELEMENT TYPE=C3D4, one *NSET per bone with the
        bone-contact nodes (BoneContact 1 and 2), one *ELSET per C3D4 face number and an
        element-based *SURFACE (faces S1..S4) of the outer boundary. Ids are 1-based;
        coordinates in mm, every number at most 20 characters (CalculiX reads no more)
        and exact to about 1e-13. With FE Model Static the file is a complete static model
        (*MATERIAL with engineering constants, per-element *DISTRIBUTION / *ORIENTATION,
        *SOLID SECTION, *BOUNDARY, *STEP with *NODE FILE, *EL FILE and *NODE PRINT of the
        reaction forces) that CalculiX (ccx) solves as it is.
        The file is written to a temporary file in the same folder and then renamed, so an
        existing file is replaced only by a complete one. Node set names: BoneAName and
        BoneBName (else the field data BoneAName / BoneBName, else BoneA / BoneB) followed
        by _contact. Serial (builtin) sessions only.
      </Documentation>
      <StringVectorProperty name="ErrorText" command="GetErrorText" information_only="1">
        <Documentation>The message of the last failed run; empty after a success.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WarningText" command="GetWarningText" information_only="1">
        <Documentation>The warnings of the last run, one a line; empty if none.</Documentation>
      </StringVectorProperty>
      <InputProperty name="Input" command="SetInputConnection" panel_visibility="never">
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid" />
        </DataTypeDomain>
        <Documentation>The tetrahedral mesh (VTK_TETRA cells).</Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
        panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>The file to write (.inp).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="BoneAName" command="SetBoneAName" number_of_elements="1"
        default_values="">
        <Documentation>
          Name of bone A (label 1); its node set is NAME_contact. Empty: the field data
          BoneAName, else BoneA.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="BoneBName" command="SetBoneBName" number_of_elements="1"
        default_values="">
        <Documentation>
          Name of bone B (label 2); its node set is NAME_contact. Empty: the field data
          BoneBName, else BoneB.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="LabelArrayName" command="SetLabelArrayName"
        number_of_elements="1" default_values="BoneContact" panel_visibility="advanced">
        <Documentation>Integer point array of the bone-contact labels (1 bone A, 2 bone B).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="PartName" command="SetPartName" number_of_elements="1"
        default_values="" panel_visibility="advanced">
        <Documentation>
          Name of the part (element set). Empty: the field data LigamentName, else Ligament.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="SurfaceName" command="SetSurfaceName" number_of_elements="1"
        default_values="OuterSurface" panel_visibility="advanced">
        <Documentation>Name of the outer boundary surface.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="FEModel" command="SetFEModel" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Mesh" />
          <Entry value="1" text="Static" />
        </EnumerationDomain>
        <Documentation>
          Mesh: the mesh, node sets and surface only. Static: a ready-to-run static model of
          the ligament: a fibre-reinforced material with the fibre direction per element (the
          input's cell array FiberDirection, else computed from the contact labels), bone A's
          contact nodes fixed, bone B's displaced along their fibres by Strain, a static step
          and output requests (displacements, stresses, reaction forces). Needs both contact
          node sets.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Strain" command="SetStrain" number_of_elements="1"
        default_values="0.02">
        <DoubleRangeDomain name="range" min="0" max="0.2" />
        <Documentation>Fibre strain applied by displacing bone B's contact nodes along their fibres (Static).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FiberModulus" command="SetFiberModulus" number_of_elements="1"
        default_values="166">
        <DoubleRangeDomain name="range" min="0" max="2000" />
        <Documentation>E1 along the fibres in MPa (default 166: the central band pulled along its fibres, Blangino et al.; docs/FEExport.md).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TransverseModulus" command="SetTransverseModulus"
        number_of_elements="1" default_values="11">
        <DoubleRangeDomain name="range" min="0" max="200" />
        <Documentation>E2 = E3 across the fibres in MPa (default 11: human MCL across its fibres, Quapp and Weiss 1998).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AxialPoissonRatio" command="SetAxialPoissonRatio"
        number_of_elements="1" default_values="0.4" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="-1" max="3" />
        <Documentation>nu12 = nu13 (CalculiX; default 0.4).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TransversePoissonRatio" command="SetTransversePoissonRatio"
        number_of_elements="1" default_values="0.4" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="-1" max="1" />
        <Documentation>nu23 (default 0.4).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AxialShearModulus" command="SetAxialShearModulus"
        number_of_elements="1" default_values="3.9285714285714284" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="200" />
        <Documentation>G12 = G13 in MPa (CalculiX; default E2/(2(1+nu23)) = 3.93, the matrix shear modulus).</Documentation>
      </DoubleVectorProperty>
      <PropertyGroup label="Model">
        <Property name="FEModel" />
        <Property name="Strain" />
        <Property name="FiberModulus" />
        <Property name="TransverseModulus" />
        <Property name="AxialPoissonRatio" />
        <Property name="TransversePoissonRatio" />
        <Property name="AxialShearModulus" />
        
      </PropertyGroup>
      <PropertyGroup label="Names">
        <Property name="BoneAName" />
        <Property name="BoneBName" />
        <Property name="PartName" />
        <Property name="SurfaceName" />
        <Property name="LabelArrayName" />
      </PropertyGroup>
      <Hints>
        <Property name="Input" show="0" />
        <Property name="FileName" show="0" />
        <WriterFactory extensions="inp" file_description="Abaqus input file" />
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
