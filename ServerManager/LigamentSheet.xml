<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="LigamentSheet" class="vtkLigamentSheet" label="Ligament Sheet">
      <Documentation
        long_help="Ligament sheet spanned between two bone surfaces from insertion landmarks (mm)."
        short_help="Ligament sheet between two bones.">
        Builds a ligament surface between two bone meshes (millimetres). Four end vertices,
        given as landmark labels (A1, A2 on bone A; B1, B2 on bone B; A1 and B1 at the same
        end) or as one mid-point label per bone plus a width along the bone's main axis, span
        a quadrilateral. Its bone sides are sampled (Intra Bone Samples points each) and every
        sample is projected onto the nearest bone triangle; each contact point then moves along
        its fibre (the straight line to the other bone's contact point) to where the fibre
        first meets the bone (at most Max Contact Shift), and becomes a bone vertex, so that an
        FE model can share nodes with the bones: by default it is inserted into a locally
        refined copy of the bone (outputs 1 and 2, BoneA and BoneB, with the point array
        LigamentContact), or snapped to the nearest existing vertex (the paper's method). The
        interior (Inter Bone Samples rows from bone A to bone B) is interpolated and
        triangulated with CGAL, consistently oriented. Output point arrays: BoneContact (0
        none, 1 bone A, 2 bone B), BoneVertexId (its vertex of the output bone, or -1). Field
        data: LigamentName, WidthA, WidthB, Length (mm), IntraBoneSamples, MaxContactShift,
        ContactVertices, BoneAAxis, BoneBAxis. Refused with a message: landmarks far from their
        bone, bones that touch where the ligament runs, a sheet that would pass through a bone
        (deeper than 0.05 mm).
      </Documentation>
      <StringVectorProperty name="ErrorText" command="GetErrorText" information_only="1">
        <Documentation>The message of the last failed run; empty after a success.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WarningText" command="GetWarningText" information_only="1">
        <Documentation>The warnings of the last run, one a line; empty if none.</Documentation>
      </StringVectorProperty>
      <InputProperty name="BoneA" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>First bone surface (for the IOM: the radius), in mm.</Documentation>
      </InputProperty>
      <InputProperty name="BoneB" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>Second bone surface (for the IOM: the ulna), in mm.</Documentation>
      </InputProperty>
      <InputProperty name="Landmarks" port_index="2" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" optional="1" />
        <Documentation>Landmark points with a string point array named Label.</Documentation>
      </InputProperty>

      <StringVectorProperty name="LandmarkLabels" command="GetLandmarkLabels"
        information_only="1">
        <StringArrayHelper />
        <Documentation>The labels of the Landmarks input (its string point array Label): the choices of the landmark properties.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="LigamentName" command="SetLigamentName"
        number_of_elements="1" default_values="Ligament">
        <Documentation>Name stored in the output's field data (for example CB).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="EndPointMode" command="SetEndPointMode" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Four landmarks" />
          <Entry value="1" text="Mid-point and width" />
        </EnumerationDomain>
        <Documentation>
          How the four end vertices are given: four landmark labels, or one mid-point label per
          bone with a width along the bone's main axis.
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="BoneALandmark1" command="SetBoneALandmark1"
        number_of_elements="1" default_values="CBP_R">
        <StringListDomain name="labels">
          <RequiredProperties><Property name="LandmarkLabels" function="ArrayList" /></RequiredProperties>
        </StringListDomain>
        <Documentation>Label of end vertex A1 on bone A (for the CB: CBP_R).</Documentation>
        <Hints><NoDefault /><PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
          property="EndPointMode" value="0" /></Hints>
      </StringVectorProperty>
      <StringVectorProperty name="BoneALandmark2" command="SetBoneALandmark2"
        number_of_elements="1" default_values="CBD_R">
        <StringListDomain name="labels">
          <RequiredProperties><Property name="LandmarkLabels" function="ArrayList" /></RequiredProperties>
        </StringListDomain>
        <Documentation>Label of end vertex A2 on bone A (for the CB: CBD_R).</Documentation>
        <Hints><NoDefault /><PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
          property="EndPointMode" value="0" /></Hints>
      </StringVectorProperty>
      <StringVectorProperty name="BoneBLandmark1" command="SetBoneBLandmark1"
        number_of_elements="1" default_values="CBP_U">
        <StringListDomain name="labels">
          <RequiredProperties><Property name="LandmarkLabels" function="ArrayList" /></RequiredProperties>
        </StringListDomain>
        <Documentation>Label of end vertex B1 on bone B, same end as A1 (CB: CBP_U).</Documentation>
        <Hints><NoDefault /><PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
          property="EndPointMode" value="0" /></Hints>
      </StringVectorProperty>
      <StringVectorProperty name="BoneBLandmark2" command="SetBoneBLandmark2"
        number_of_elements="1" default_values="CBD_U">
        <StringListDomain name="labels">
          <RequiredProperties><Property name="LandmarkLabels" function="ArrayList" /></RequiredProperties>
        </StringListDomain>
        <Documentation>Label of end vertex B2 on bone B, same end as A2 (CB: CBD_U).</Documentation>
        <Hints><NoDefault /><PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
          property="EndPointMode" value="0" /></Hints>
      </StringVectorProperty>
      <StringVectorProperty name="BoneAMidLandmark" command="SetBoneAMidLandmark"
        number_of_elements="1" default_values="AB_R">
        <StringListDomain name="labels">
          <RequiredProperties><Property name="LandmarkLabels" function="ArrayList" /></RequiredProperties>
        </StringListDomain>
        <Documentation>Label of the attachment mid-point on bone A (for example AB_R).</Documentation>
        <Hints><NoDefault /><PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
          property="EndPointMode" value="1" /></Hints>
      </StringVectorProperty>
      <StringVectorProperty name="BoneBMidLandmark" command="SetBoneBMidLandmark"
        number_of_elements="1" default_values="AB_U">
        <StringListDomain name="labels">
          <RequiredProperties><Property name="LandmarkLabels" function="ArrayList" /></RequiredProperties>
        </StringListDomain>
        <Documentation>Label of the attachment mid-point on bone B (for example AB_U).</Documentation>
        <Hints><NoDefault /><PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
          property="EndPointMode" value="1" /></Hints>
      </StringVectorProperty>
      <DoubleVectorProperty name="BoneAWidth" command="SetBoneAWidth" number_of_elements="1"
        default_values="9.7">
        <DoubleRangeDomain name="range" min="0.5" max="60" />
        <Documentation>Attachment width on bone A in mm, along its main axis (CB 9.7, DOAC 3.2, DOB 4.4, AB 7).</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
          property="EndPointMode" value="1" /></Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BoneBWidth" command="SetBoneBWidth" number_of_elements="1"
        default_values="9.7">
        <DoubleRangeDomain name="range" min="0.5" max="60" />
        <Documentation>Attachment width on bone B in mm, along its main axis.</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
          property="EndPointMode" value="1" /></Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="ComputeBoneAxes" command="SetComputeBoneAxes"
        number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Compute each bone's main axis from its mesh (principal axis); off: use BoneAAxis and BoneBAxis.</Documentation>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
          property="EndPointMode" value="1" /></Hints>
      </IntVectorProperty>
      <DoubleVectorProperty name="BoneAAxis" command="SetBoneAAxis" number_of_elements="3"
        default_values="0 0 1" panel_visibility="advanced">
        <Documentation>Main axis of bone A, used when ComputeBoneAxes is off.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BoneBAxis" command="SetBoneBAxis" number_of_elements="3"
        default_values="0 0 1" panel_visibility="advanced">
        <Documentation>Main axis of bone B, used when ComputeBoneAxes is off.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="IntraBoneSamples" command="SetIntraBoneSamples"
        number_of_elements="1" default_values="10">
        <IntRangeDomain name="range" min="2" max="100" />
        <Documentation>Points along each bone contact line (the method uses 10).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="InterBoneSamples" command="SetInterBoneSamples"
        number_of_elements="1" default_values="12">
        <IntRangeDomain name="range" min="2" max="100" />
        <Documentation>Points from bone A to bone B, both contact points included (the method uses 12).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ContactVertices" command="SetContactVertices"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Insert into the bone" />
          <Entry value="1" text="Snap to bone vertices" />
          <Entry value="2" text="Projected only" />
        </EnumerationDomain>
        <Documentation>
          How the contact points become bone vertices (for FE models that share nodes with the
          bones). Insert (default): each contact point is inserted as a new vertex of a locally
          refined copy of its bone (outputs BoneA and BoneB; the surface keeps its shape, the
          original vertices keep their ids), so narrow ligaments keep all their samples. Snap:
          the paper's method, the nearest existing bone vertex (fewer samples where the bone
          is coarser than the sampling). Projected only: where the fibres meet the surface.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaxContactShift" command="SetMaxContactShift"
        number_of_elements="1" default_values="2" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="100" />
        <Documentation>A contact point moves along its fibre (the straight line to the other bone's contact point) to where the fibre first meets the bone, at most this far (mm); farther, the fibre passes through the bone and the sheet is refused (Insert and Projected modes).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaxLandmarkDistance" command="SetMaxLandmarkDistance"
        number_of_elements="1" default_values="5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.01" max="100" />
        <Documentation>Landmarks farther than this from their bone (mm) are refused as misplaced.</Documentation>
      </DoubleVectorProperty>

      <PropertyGroup label="Landmarks">
        <Property name="LigamentName" />
        <Property name="EndPointMode" />
        <Property name="BoneALandmark1" />
        <Property name="BoneALandmark2" />
        <Property name="BoneBLandmark1" />
        <Property name="BoneBLandmark2" />
        <Property name="BoneAMidLandmark" />
        <Property name="BoneBMidLandmark" />
        <Property name="MaxLandmarkDistance" />
      </PropertyGroup>
      <PropertyGroup label="Width and axes">
        <Property name="BoneAWidth" />
        <Property name="BoneBWidth" />
        <Property name="ComputeBoneAxes" />
        <Property name="BoneAAxis" />
        <Property name="BoneBAxis" />
      </PropertyGroup>
      <PropertyGroup label="Sampling">
        <Property name="IntraBoneSamples" />
        <Property name="InterBoneSamples" />
        <Property name="ContactVertices" />
        <Property name="MaxContactShift" />
      </PropertyGroup>
      <OutputPort name="Sheet" index="0" />
      <OutputPort name="BoneA" index="1" />
      <OutputPort name="BoneB" index="2" />
      <Hints>
        <ShowInMenu category="Ligament Modeling" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
