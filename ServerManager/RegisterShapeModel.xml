<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="RegisterShapeModel" class="vtkRegisterShapeModel" label="Register Shape Model">
      <Documentation long_help="Deforms a reference surface onto a target with a low-rank Gaussian process model (L-BFGS-B, coarse-to-fine); output in correspondence with the reference, with ResidualDistance (mm)." short_help="Gaussian process registration of a reference surface to a target.">
        Non-rigid registration with a Gaussian process morphable model (mm). A multi-scale
        Gaussian kernel k(x, y) = (LandmarkScale exp(-|x-y|^2 / LandmarkSigma^2) + BoneScale
        exp(-|x-y|^2 / BoneSigma^2)) I3 is approximated on the Reference's vertices (Rank basis
        functions) and fitted to the Target with L-BFGS-B, minimising the mean squared distance
        of the deformed reference's vertices to their closest points on the Target plus
        eta |alpha|^2 (coarse-to-fine stages RegularisationWeights / IterationCounts) plus,
        when both landmark inputs are connected, LandmarkWeight times the mean squared distance
        of the reference landmarks (labels in both sets) to the target's. Output: the deformed
        reference (same vertices, order and triangles, so in correspondence with it) with the
        point array ResidualDistance (mm to the Target) and field data RMSDistance,
        MeanDistance, MaxDistance, Rank, Iterations, Evaluations, Coefficients, LowRankSeconds and
        FittingSeconds (wall-clock seconds of the two steps), Transform (16 values,
        row-major: the fitted pose, reference to target) and Scale (its uniform scale) and, with
        landmarks, LandmarkDistance and LandmarkLabels. By default the pose and one uniform
        scale are optimised with the shape (EstimatePose, EstimateScale), so that a reference
        of another length keeps its correspondence along the shaft; the output is the fitted
        instance placed on the target by that pose.
      </Documentation>
      <StringVectorProperty name="ErrorText" command="GetErrorText" information_only="1">
        <Documentation>The message of the last failed run; empty after a success.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WarningText" command="GetWarningText" information_only="1">
        <Documentation>The warnings of the last run, one a line; empty if none.</Documentation>
      </StringVectorProperty>
      <InputProperty name="Reference" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>The reference surface (mm) that is deformed; its vertices define the model (the output has the same vertices and triangles).</Documentation>
      </InputProperty>
      <InputProperty name="Target" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>The surface (mm) to register the reference to, in the same frame (or switch on AlignRigidly).</Documentation>
      </InputProperty>
      <InputProperty name="ReferenceLandmarks" port_index="2" command="SetInputConnection">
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
        <Documentation>Optional landmarks on the reference: points with a string point array Label.</Documentation>
      </InputProperty>
      <InputProperty name="TargetLandmarks" port_index="3" command="SetInputConnection">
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
        <Documentation>Optional landmarks on the target, with the same Label values as ReferenceLandmarks.</Documentation>
      </InputProperty>
      <IntVectorProperty name="AlignRigidly" command="SetAlignRigidly" number_of_elements="1"
        default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>Rigidly align the reference to the target first (landmarks when at least 3 pairs are given, then landmark-weighted ICP; else principal axes, then ICP); with EstimateScale the alignment estimates a uniform scale too (symmetric ICP).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="EstimatePose" command="SetEstimatePose" number_of_elements="1"
        default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Optimise the pose of the reference (three rotations, three translations) with the shape coefficients in every fitting stage (joint pose and shape, exact gradient). Off: the deformation alone moves the reference from its (aligned) pose.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="EstimateScale" command="SetEstimateScale" number_of_elements="1"
        default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Also optimise one uniform scale of the pose (a similarity; implies EstimatePose). The Gaussian kernel has no uniform scale, so without it a reference shorter or longer than the target is matched by sliding along the shaft (correspondence lost there). Field data Scale.</Documentation>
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
      <PropertyGroup label="Alignment">
        <Property name="AlignRigidly" />
        <Property name="EstimatePose" />
        <Property name="EstimateScale" />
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
