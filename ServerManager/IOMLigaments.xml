<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="IOMLigaments" class="vtkIOMLigaments" label="IOM Ligaments">
      <Documentation
        long_help="All ligaments of a definition (the forearm IOM: CB, AB, DOAC, DOB, POC) between a radius and an ulna in one step, as a multiblock with one named block per ligament."
        short_help="All IOM ligaments in one step.">
        The whole IOM workflow in one filter (millimetres). Inputs: the Radius and the Ulna
        surfaces and either Landmarks (labelled points with a string point array Label) or an
        atlas (RadiusModel and UlnaModel: shape models with landmarks from Build Shape Model
        or the Shape Model Reader, whose landmarks are transferred to the bones as Transfer
        Landmarks does). For every ligament ticked in Ligaments, read from the Definition File
        (empty: the shipped Data/iom_definition.json), it runs Ligament Sheet (the
        definition's landmarks, widths and samples), Extrude Ligament (the definition's
        thickness) and, with Tetrahedralize on, Tetrahedralize Ligament: the same filters and
        settings as when applied one by one. Output 0: a multiblock with one block per
        ligament named after it (the closed solid, or its tetrahedra); output 1: the
        landmarks used; outputs 2 and 3: the radius and the ulna with every ligament's
        contact vertices; outputs 4 (Sheets) and 5 (Solids): one named block per ligament
        with its sheet and its solid (and their field data: widths, length, area, volume,
        measured thickness); output 6 (Summary): a table with one row per ligament (Name,
        Status ok / failed, Error, Warnings, Seconds and the numbers of the sheet, the solid
        and the tetrahedra). Progress runs across the ligaments (the progress text names the
        ligament being built); a missing landmark or an unknown ligament is refused with a
        message naming the ligament; with Continue On Failure a failed ligament is a failed
        row (and a warning) and the others are still built.
      </Documentation>
      <StringVectorProperty name="ErrorText" command="GetErrorText" information_only="1">
        <Documentation>The message of the last failed run; empty after a success.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WarningText" command="GetWarningText" information_only="1">
        <Documentation>The warnings of the last run, one a line; empty if none.</Documentation>
      </StringVectorProperty>
      <OutputPort name="Ligaments" index="0" />
      <OutputPort name="Landmarks" index="1" />
      <OutputPort name="Radius" index="2" />
      <OutputPort name="Ulna" index="3" />
      <OutputPort name="Sheets" index="4" />
      <OutputPort name="Solids" index="5" />
      <OutputPort name="Summary" index="6" />
      <InputProperty name="Radius" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>The radius surface (BoneA of the definition), in mm.</Documentation>
      </InputProperty>
      <InputProperty name="Ulna" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>The ulna surface (BoneB of the definition), in mm.</Documentation>
      </InputProperty>
      <InputProperty name="Landmarks" port_index="2" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>Labelled landmarks of both bones (string point array Label with the definition's labels, e.g. CBP_R). Optional: without it the atlas models are used.</Documentation>
        <Hints><Optional /></Hints>
      </InputProperty>
      <InputProperty name="RadiusModel" port_index="3" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>Atlas: the radius shape model with landmarks (Build Shape Model, or a Statismo .h5 opened with the Shape Model Reader). Used when Landmarks is not connected.</Documentation>
        <Hints><Optional /></Hints>
      </InputProperty>
      <InputProperty name="UlnaModel" port_index="4" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>Atlas: the ulna shape model with landmarks. Used when Landmarks is not connected.</Documentation>
        <Hints><Optional /></Hints>
      </InputProperty>

      <StringVectorProperty name="DefinitionFile" command="SetDefinitionFile"
        number_of_elements="1" default_values="">
        <FileListDomain name="files" />
        <Documentation>The ligament definition (.json, the format of Data/iom_definition.json). Empty: the shipped IOM definition.</Documentation>
        <Hints><FileChooser extensions="json" file_description="Ligament definition" /></Hints>
      </StringVectorProperty>
      <StringVectorProperty name="LigamentInfo" command="GetLigamentInfo"
        number_of_elements_per_command="2" information_only="1"
        si_class="vtkSIDataArraySelectionProperty">
        <Documentation>The ligaments of the definition file.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="Ligaments" command="SetLigamentStatus"
        clean_command="ClearLigamentStatus" information_property="LigamentInfo"
        number_of_elements_per_command="2" element_types="2 0" repeat_command="1">
        <ArraySelectionDomain name="array_list">
          <RequiredProperties><Property name="LigamentInfo" function="ArrayList" /></RequiredProperties>
        </ArraySelectionDomain>
        <Documentation>Which ligaments of the definition to build (all by default).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Tetrahedralize" command="SetTetrahedralize"
        number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Fill every solid with tetrahedra (Tetrahedralize Ligament, with its quality remeshing and the cell array FiberDirection: the fibre direction of every tetrahedron); off: the closed surfaces only.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaxRadiusEdgeRatio" command="SetMaxRadiusEdgeRatio"
        number_of_elements="1" default_values="1.5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="10" />
        <Documentation>TetGen quality bound (circumradius / shortest edge, -q); 0 = no refinement, else at least 1.</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
          property="Tetrahedralize" value="1" /></Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="ContactVertices" command="SetContactVertices"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Insert into the bone" />
          <Entry value="1" text="Snap to bone vertices" />
          <Entry value="2" text="Projected only" />
        </EnumerationDomain>
        <Documentation>How the contact points of every sheet become bone vertices (Ligament Sheet). Insert (default): every ligament's contact points are inserted into the bones, one after the other, and the refined bones (outputs 2 and 3) hold the contact vertices of all ligaments.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaxLandmarkDistance" command="SetMaxLandmarkDistance"
        number_of_elements="1" default_values="5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.01" max="100" />
        <Documentation>Landmarks farther than this from their bone (mm) are refused as misplaced.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Mirror" command="SetMirror" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off" />
          <Entry value="1" text="On" />
          <Entry value="2" text="Automatic" />
        </EnumerationDomain>
        <Documentation>Atlas mode: mirror the models before fitting (left/right forearm; Transfer Landmarks Mirror).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="LandmarksOntoCrest" command="SetLandmarksOntoCrest"
        number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Atlas mode: move every transferred landmark onto its bone's crest facing the other bone, at its transferred height (Place Landmarks By Percentage with AtHeightsOf). Off: the nearest bone vertex of the fit (the paper).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ContinueOnFailure" command="SetContinueOnFailure"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Keep going after a ligament fails: its blocks stay empty, the Summary row has Status failed and the message, the message is also a warning, and the next ligaments are built with the bones as refined so far. Off (default): the first failure fails the filter with its message (Output Messages), so nothing half-built looks like a result; the command-line tools turn it on.</Documentation>
      </IntVectorProperty>

      <PropertyGroup label="Definition">
        <Property name="DefinitionFile" />
        <Property name="Ligaments" />
        <Property name="ContinueOnFailure" />
      </PropertyGroup>
      <PropertyGroup label="Landmarks">
        <Property name="MaxLandmarkDistance" />
        <Property name="ContactVertices" />
        <Property name="Mirror" />
        <Property name="LandmarksOntoCrest" />
      </PropertyGroup>
      <PropertyGroup label="Quality">
        <Property name="Tetrahedralize" />
        <Property name="MaxRadiusEdgeRatio" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Ligament Modeling" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
