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
        coordinates in mm, written exactly.
        The file is written to a temporary file in the same folder and then renamed, so an
        existing file is replaced only by a complete one. Node set names: BoneAName and
        BoneBName (else the field data BoneAName / BoneBName, else BoneA / BoneB) followed
        by _contact. Serial (builtin) sessions only.
      </Documentation>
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
