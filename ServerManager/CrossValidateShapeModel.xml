<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="CrossValidateShapeModel" class="vtkCrossValidateShapeModel" label="Cross Validate Shape Model">
      <Documentation long_help="Leave-one-out cross-validation of the shape model: per-shape surface error and per-landmark error (mm) in a table." short_help="Leave-one-out errors of the shape model (mm).">
        Leave-one-out cross-validation of the model Build Shape Model makes (same inputs and
        parameters, at least 3 shapes). The alignment and Gaussian process registration run
        once; then for every shape i a PCA model of the other registered shapes is fitted to
        shape i's surface (no landmark terms). Output: a table with one row per shape: Shape,
        MeanDistance, RMSDistance, MaxDistance (mm, fitted model vertices to the left-out
        surface: the generalisation error) and, with landmarks, LandmarkError_LABEL (mm, the
        fitted model's landmark vertex to the labelled landmark of the left-out shape).
        The training shapes' field data are checked as in Build Shape Model (both sides by
        Side refused, unconverted or mixed normalised/measured Units refused).
      </Documentation>
      <StringVectorProperty name="ErrorText" command="GetErrorText" information_only="1">
        <Documentation>The message of the last failed run; empty after a success.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WarningText" command="GetWarningText" information_only="1">
        <Documentation>The warnings of the last run, one a line; empty if none.</Documentation>
      </StringVectorProperty>
      <InputProperty name="Shapes" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkMultiBlockDataSet" />
          <DataType value="vtkPartitionedDataSetCollection" />
        </DataTypeDomain>
        <Documentation>Collection of the training bone surfaces (vtkPolyData leaves, mm), one leaf per shape.</Documentation>
      </InputProperty>
      <InputProperty name="Landmarks" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkMultiBlockDataSet" />
          <DataType value="vtkPartitionedDataSetCollection" />
        </DataTypeDomain>
        <Hints>
          <Optional />
        </Hints>
        <Documentation>Optional collection of landmark point sets (string point array Label), one per shape in the same order.</Documentation>
      </InputProperty>
      <IntVectorProperty name="ReferenceIndex" command="SetReferenceIndex" number_of_elements="1"
        default_values="0">
        <IntRangeDomain name="range" min="0" />
        <Documentation>Index (0-based, in the collection's order) of the reference shape: its vertices and triangles become the model's.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="AlignRigidly" command="SetAlignRigidly" number_of_elements="1"
        default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Rigidly align every shape to the reference first (with 3 or more landmarks: their least-squares Kabsch fit, refined by landmark-weighted ICP on the surfaces with SurfaceAlignment; without landmarks: principal axes, then ICP).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SurfaceAlignment" command="SetSurfaceAlignment" number_of_elements="1"
        default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>With landmarks: refine their Kabsch fit by ICP on the surfaces with the landmark pairs as weighted extra correspondences (landmark-weighted point-to-plane ICP). The landmarks hold the position along the shaft (where surface ICP alone slides bones of different lengths), the surfaces set the rotation about the shaft (which nearly collinear crest landmarks leave to their noise). Off: the landmark fit alone.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="AlignmentLandmarkWeight" command="SetAlignmentLandmarkWeight"
        number_of_elements="1" default_values="1.0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Weight of the landmarks' mean squared distance (mm^2) against the surfaces' mean squared point-to-plane distance in the alignment ICP (SurfaceAlignment); > 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="NoiseVariance" command="SetNoiseVariance" number_of_elements="1"
        default_values="0.0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Isotropic noise variance (mm^2) of the PCA model (probabilistic PCA, as Statismo): subtracted from the sample variances and stored as NoiseVariance.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfModes" command="SetNumberOfModes" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" />
        <Documentation>Modes kept in the PCA model; 0 keeps all (at most shapes - 1).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LandmarkScale" command="SetLandmarkScale" number_of_elements="1"
        default_values="4.0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Variance s_L (mm^2) of the fine, landmark-scale term s_L exp(-d^2/sigma_L^2) of the multi-scale Gaussian kernel (per coordinate): 4 mm^2 = 2 mm standard deviation. Must be > 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LandmarkSigma" command="SetLandmarkSigma" number_of_elements="1"
        default_values="15.0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Length scale sigma_L (mm) of the fine term (Scalismo convention exp(-d^2/sigma^2), not 2 sigma^2). Must be > 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BoneScale" command="SetBoneScale" number_of_elements="1"
        default_values="25.0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Variance s_B (mm^2) of the coarse, bone-scale term s_B exp(-d^2/sigma_B^2): 25 mm^2 = 5 mm standard deviation. Must be > 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BoneSigma" command="SetBoneSigma" number_of_elements="1"
        default_values="80.0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Length scale sigma_B (mm) of the coarse term, of the order of the bone's length. Must be > 0.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Rank" command="SetRank" number_of_elements="1"
        default_values="100">
        <IntRangeDomain name="range" min="1" max="1000" />
        <Documentation>Number of basis functions of the low-rank Gaussian process approximation on the reference's vertices (1 to 3 x vertices). Registration time grows linearly with it.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="LowRankMethod" command="SetLowRankMethod" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Pivoted Cholesky" />
          <Entry value="1" text="Nystrom" />
        </EnumerationDomain>
        <Documentation>Low-rank approximation: pivoted Cholesky of the kernel matrix (default, oversampled then eigen-truncated) or Nystrom on a farthest-point subset of Rank + 50 vertices.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="RegularisationWeights" command="AddRegularisationWeight"
        clean_command="RemoveAllRegularisationWeights" repeat_command="1"
        number_of_elements_per_command="1" use_index="0" number_of_elements="4"
        default_values="0.1 0.01 0.0001 0.000001">
        <Documentation>Weights eta of the prior term eta |alpha|^2 of the coarse-to-fine fitting stages (Scalismo tutorial default 0.1, 0.01, 1e-4, 1e-6). The surface term is the mean squared closest-point distance (mm^2). As many values as IterationCounts.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="IterationCounts" command="AddIterationCount"
        clean_command="RemoveAllIterationCounts" repeat_command="1"
        number_of_elements_per_command="1" use_index="0" number_of_elements="4"
        default_values="20 30 40 50">
        <Documentation>L-BFGS-B iterations of each fitting stage (default 20, 30, 40, 50).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="CoefficientBound" command="SetCoefficientBound" number_of_elements="1"
        default_values="5.0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Box bound of the L-BFGS-B fit: every model coefficient stays within +-this many standard deviations.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LandmarkWeight" command="SetLandmarkWeight" number_of_elements="1"
        default_values="1.0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Weight of the landmark term (mean squared landmark distance) relative to the surface term; used only with landmarks.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="64" />
        <Documentation>Threads for the closest-point queries and kernel evaluations; 0 uses all hardware threads.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Model">
        <Property name="ReferenceIndex" />
        <Property name="AlignRigidly" />
        <Property name="SurfaceAlignment" />
        <Property name="AlignmentLandmarkWeight" />
        <Property name="NoiseVariance" />
        <Property name="NumberOfModes" />
      </PropertyGroup>
      <PropertyGroup label="Gaussian process kernel">
        <Property name="LandmarkScale" />
        <Property name="LandmarkSigma" />
        <Property name="BoneScale" />
        <Property name="BoneSigma" />
        <Property name="Rank" />
        <Property name="LowRankMethod" />
      </PropertyGroup>
      <PropertyGroup label="Fitting">
        <Property name="RegularisationWeights" />
        <Property name="IterationCounts" />
        <Property name="CoefficientBound" />
        <Property name="LandmarkWeight" />
        <Property name="NumberOfThreads" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Ligament Modeling" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
