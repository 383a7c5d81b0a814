<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="RigidAlign" class="vtkRigidAlign" label="Rigid Align">
      <Documentation
        long_help="Aligns a Moving surface to a Fixed surface (mm): principal axes, then trimmed point-to-plane ICP; optional mirror (left/right) and uniform scale."
        short_help="Rigid (or similarity) alignment of two surfaces.">
        Moves the Moving surface onto the Fixed surface, both triangle surfaces in millimetres.
        Coarse alignment (Use Principal Axes): the area-weighted principal axes of both
        surfaces are matched; because an axis has no sign, the 4 proper rotations (8 with
        Mirror = Automatic) are each refined by a few ICP iterations on a subsample and the one
        with the smallest RMS distance is kept. Then point-to-plane ICP: every Moving vertex is
        matched to its closest point on Fixed (with that triangle's normal), the closest
        Trim Fraction of the matches are kept, and a linearised least-squares step (rotation,
        translation and, with Allow Scaling, one uniform scale) is solved, until the RMS
        distance changes by less than Tolerance mm or after Maximum Iterations.
        Output: the Moving mesh with all its arrays, transformed (if mirrored, the polygon
        orientation is reversed so that normals still point outward). Field data:
        Transform (16 values: the 4x4 moving-to-fixed matrix, row-major), RMSDistance (mm,
        over the kept matches), RMSDistanceAll (mm, all Moving vertices), Iterations,
        Converged, Scale, Mirrored, FlipCandidate, Initialisation (principal axes, landmarks
        or identity) and, with landmarks, LandmarkRMSDistance (of their own fit) and
        FinalLandmarkRMSDistance (at the final transform). Optional MovingLandmarks and
        FixedLandmarks inputs give the initial alignment instead of the principal axes. Refused: empty or NaN meshes,
        metre-scaled meshes, meshes whose sizes differ by more than a factor of 8 (different
        units) unless Allow Scaling is on, and out-of-range parameters.
      </Documentation>
      <StringVectorProperty name="ErrorText" command="GetErrorText" information_only="1">
        <Documentation>The message of the last failed run; empty after a success.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WarningText" command="GetWarningText" information_only="1">
        <Documentation>The warnings of the last run, one a line; empty if none.</Documentation>
      </StringVectorProperty>
      <InputProperty name="Moving" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>
          The surface to move (for example a template or the contralateral bone). The output
          is this mesh, transformed.
        </Documentation>
      </InputProperty>
      <InputProperty name="Fixed" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>
          The target surface, which stays where it is (for example the patient's bone).
        </Documentation>
      </InputProperty>
      <InputProperty name="MovingLandmarks" port_index="2" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>
          Optional: landmark points on Moving, for the initial alignment instead of the
          principal axes (with FixedLandmarks; at least 3 pairs, not on one line). Paired with
          FixedLandmarks by a string point array Label if both have one, else by point order.
          The landmarks only start ICP; they need not be exact.
        </Documentation>
        <Hints>
          <Optional />
        </Hints>
      </InputProperty>
      <InputProperty name="FixedLandmarks" port_index="3" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>
          Optional: the corresponding landmark points on Fixed (see MovingLandmarks).
        </Documentation>
        <Hints>
          <Optional />
        </Hints>
      </InputProperty>
      <IntVectorProperty name="Mirror" command="SetMirror" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off" />
          <Entry value="1" text="On" />
          <Entry value="2" text="Automatic" />
        </EnumerationDomain>
        <Documentation>
          Off: rigid only. On: Moving is first mirrored across the plane through its
          area-weighted centroid normal to its x axis (x to 2 cx - x), to align a left bone to
          a right one; the mirror is part of Transform (negative determinant). Automatic: both
          are tried (8 principal-axis candidates) and the better fit is kept.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="AllowScaling" command="SetAllowScaling" number_of_elements="1"
        default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Also estimate one uniform scale factor (similarity transform), for example between
          two people's bones. The scale is reported in the Scale field.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UsePrincipalAxes" command="SetUsePrincipalAxes"
        number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Coarse alignment by the principal axes of both surfaces, trying every axis sign
          combination. Turn off when the meshes are already roughly aligned, or when only
          part of one overlaps the other (then its principal axes differ).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MaximumIterations" command="SetMaximumIterations"
        number_of_elements="1" default_values="100">
        <IntRangeDomain name="range" min="1" max="1000" />
        <Documentation>Maximum number of ICP iterations of the final alignment.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TrimFraction" command="SetTrimFraction"
        number_of_elements="1" default_values="1.0">
        <DoubleRangeDomain name="range" min="0.05" max="1.0" />
        <Documentation>
          Fraction of the Moving vertices (the closest ones to Fixed) used in every ICP step:
          1 when the two surfaces overlap completely, less (for example 0.9) when part of
          Moving has no counterpart on Fixed (cut shafts, partial scans).
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LandmarkWeight" command="SetLandmarkWeight"
        number_of_elements="1" default_values="0.0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          With MovingLandmarks and FixedLandmarks: weight of the landmark pairs in every ICP
          step (landmark-weighted ICP: the mean squared point-to-plane surface distance plus
          LandmarkWeight times the mean squared landmark distance, both mm^2). The landmarks
          then hold what the surfaces leave free (for example the position along the shaft of
          bones of different lengths) and the surfaces what the landmarks leave free (the
          rotation about the line of nearly collinear landmarks). 0 (default): the landmarks
          only start ICP. Field data FinalLandmarkRMSDistance.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Tolerance" command="SetTolerance" number_of_elements="1"
        default_values="1e-6" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1e-12" max="1" />
        <Documentation>
          ICP stops when the RMS distance changes by less than this between two iterations
          (mm).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ExactClosestPoints" command="SetExactClosestPoints"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Off (default, fast): a Moving vertex's match is the closest point on the Fixed
          triangles around its nearest Fixed vertex (k-d tree). On: the exact closest point on
          the whole Fixed surface (CGAL AABB tree; slower to build, for very coarse or
          irregular Fixed meshes).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="64" />
        <Documentation>
          Threads used for the closest-point search; 0 uses all hardware threads.
        </Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Transform">
        <Property name="Mirror" />
        <Property name="AllowScaling" />
        <Property name="UsePrincipalAxes" />
      </PropertyGroup>
      <PropertyGroup label="ICP">
        <Property name="MaximumIterations" />
        <Property name="TrimFraction" />
        <Property name="LandmarkWeight" />
        <Property name="Tolerance" />
        <Property name="ExactClosestPoints" />
        <Property name="NumberOfThreads" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Ligament Modeling" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
