<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="TransferLandmarks" class="vtkTransferLandmarks" label="Transfer Landmarks">
      <Documentation long_help="Transfers the landmarks of a shape model to a patient bone: rigid alignment (optionally mirrored), model fitting, nearest bone vertex; with the posterior covariance and standard deviation (mm) of each landmark." short_help="Shape-model landmarks onto a patient bone, with their uncertainty.">
        Transfers the landmarks of a statistical shape model to a patient bone (mm). The model
        (Model) is a PCA or Gaussian process model as a mesh (output of BuildShapeModel or of a
        Shape Model Reader: mean points, Mode0.. point arrays, Variance field data and the model
        landmarks LandmarkLabels / LandmarkPointIds), or a plain reference surface with labelled
        landmarks (ModelLandmarks), on which a Gaussian process model is built with the kernel
        properties. Steps: rigid alignment of the model mean to the Bone (principal axes and
        trimmed ICP; Mirror for a left model on a right bone), coarse-to-fine L-BFGS-B fitting
        of the model to the bone, and each fitted model landmark moved to the nearest bone
        vertex. Output: labelled points (vertex cells) with point arrays Label, BoneVertexId,
        ModelPointId, DistanceToFit (mm from the fitted model landmark to the chosen vertex),
        FittedPosition, Covariance (3x3 posterior covariance of the fitted landmark, row-major,
        mm^2), StandardDeviation (sqrt(trace/3), mm) and LargestStandardDeviation (square root
        of the largest eigenvalue, mm); field data RMSDistance (fit), RigidRMSDistance,
        Transform (16 values, row-major, model to bone), Mirrored, NoiseStandardDeviation, PoseRefinements,
        Coefficients, Scale (uniform scale of the transform, 1 without EstimateScale) and ScaleEstimation. The second output is the fitted model on the bone. The covariance is the
        Gaussian (Laplace, Gauss-Newton) posterior of the model coefficients given the fitted
        surface as point-to-plane observations with noise ObservationNoise
        (docs/TransferLandmarks.md).
      </Documentation>
      <StringVectorProperty name="ErrorText" command="GetErrorText" information_only="1">
        <Documentation>The message of the last failed run; empty after a success.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WarningText" command="GetWarningText" information_only="1">
        <Documentation>The warnings of the last run, one a line; empty if none.</Documentation>
      </StringVectorProperty>
      <InputProperty name="Model" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>The shape model (mean mesh with Mode0.. point arrays and Variance field data, with model landmarks), or a plain reference surface (mm) to build a Gaussian process model on (then connect ModelLandmarks).</Documentation>
      </InputProperty>
      <InputProperty name="Bone" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>The patient bone surface (mm) that receives the landmarks.</Documentation>
      </InputProperty>
      <InputProperty name="ModelLandmarks" port_index="2" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Hints>
          <Optional />
        </Hints>
        <Documentation>Optional labelled points (string point array Label) on the model's mean; attached to the nearest mean vertex, they replace the model's own landmarks. Required when Model is a plain surface.</Documentation>
      </InputProperty>
      <IntVectorProperty name="Mirror" command="SetMirror" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off" />
          <Entry value="1" text="On" />
          <Entry value="2" text="Automatic" />
        </EnumerationDomain>
        <Documentation>Mirror the model first (a left-side model on a right bone): Off, On, or Automatic (try both, keep the better rigid fit).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PoseEstimation" command="SetPoseEstimation" number_of_elements="1"
        default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Joint" />
          <Entry value="1" text="Alternating" />
          <Entry value="2" text="Off" />
        </EnumerationDomain>
        <Documentation>How the model's pose is found after the rigid alignment of its mean (the mean alone is biased by the patient's shape). Joint: the three rotations and three translations are optimised together with the shape coefficients in every fitting stage (L-BFGS-B). Alternating (default): fit the shape at a fixed pose, re-align the fitted model rigidly (ICP), refit; at most MaximumPoseRefinements rounds (about twice as slow; on real pairs the atlas has not seen the joint fit can slide the model along a featureless shaft). Off: keep the pose of the rigid alignment of the mean.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MaximumPoseRefinements" command="SetMaximumPoseRefinements"
        number_of_elements="1" default_values="10" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="100" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="PoseEstimation" value="1" />
        </Hints>
        <Documentation>Alternating pose estimation only: at most this many rigid re-alignments of the fitted model to the bone, each followed by a refit from the last coefficients (stops when the pose changes by less than 0.01 mm). 0: only the mean is aligned.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="EstimateScale" command="SetEstimateScale" number_of_elements="1"
        default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off" />
          <Entry value="1" text="On" />
          <Entry value="2" text="Automatic" />
        </EnumerationDomain>
        <Documentation>Estimate one uniform scale with the pose (a similarity transform from the model to the bone): the rigid alignment of the mean with scaling (symmetric ICP), then the scale as a seventh pose parameter of the joint fit. Automatic (default): on when Model is a plain reference surface (the Gaussian process built on it has no length variation, so a bone of another length could only be matched by sliding along the shaft), off for a shape model (a PCA model of bones of different lengths has its length modes). Field data Scale and ScaleEstimation report it.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ObservationNoise" command="SetObservationNoise" number_of_elements="1"
        default_values="0.0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Standard deviation (mm) of the surface observations in the posterior of the landmarks; 0 uses the RMS fit distance (at least 0.05 mm).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="AlignRigidly" command="SetAlignRigidly" number_of_elements="1"
        default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Rigidly align the model mean to the bone first (principal axes with their sign candidates, then trimmed ICP: the RigidAlign core). Off: the model and the bone are already in one frame.</Documentation>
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
        <Documentation>Only when Model is a plain reference surface: number of basis functions of the Gaussian process model built on it (1 to 3 x vertices).</Documentation>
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
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="64" />
        <Documentation>Threads for the closest-point queries and kernel evaluations; 0 uses all hardware threads.</Documentation>
      </IntVectorProperty>
      <OutputPort name="Landmarks" index="0" />
      <OutputPort name="FittedModel" index="1" />
      <PropertyGroup label="Alignment">
        <Property name="AlignRigidly" />
        <Property name="Mirror" />
        <Property name="PoseEstimation" />
        <Property name="MaximumPoseRefinements" />
        <Property name="EstimateScale" />
      </PropertyGroup>
      <PropertyGroup label="Gaussian process kernel (plain reference surface only)">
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
        <Property name="NumberOfThreads" />
      </PropertyGroup>
      <PropertyGroup label="Uncertainty">
        <Property name="ObservationNoise" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Ligament Modeling" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
