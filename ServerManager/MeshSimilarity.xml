<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="MeshSimilarity" class="vtkMeshSimilarity" label="Mesh Similarity">
      <Documentation
        long_help="Distances between a mesh and a reference (mm): per-vertex Distance, mean, ASSD, RMS, Hausdorff and Hausdorff95."
        short_help="Mesh-to-reference distance metrics.">
        Compares the Mesh input (M) with the Reference input (R), both any point set or
        surface in millimetres. Every vertex of M gets its distance to R (point array
        Distance on the output, a copy of Mesh) and every vertex of R its distance to M.
        Field data (mm): MeanEuclideanDistance = mean of the M-to-R distances;
        AverageSymmetricSurfaceDistance (ASSD) = (sum of the M-to-R distances + sum of the
        R-to-M distances) / (number of vertices of M + of R); RMSSymmetricSurfaceDistance =
        square root of (sum of the squared distances of both directions) / (number of vertices
        of M + of R); HausdorffDistance = max of the two directed maxima; Hausdorff95 = max of
        the two directed 95th percentiles (linear interpolation between sorted distances, as
        numpy.percentile); and the directed values MeanDistanceMeshToReference,
        MeanDistanceReferenceToMesh, MaxDistanceMeshToReference, MaxDistanceReferenceToMesh,
        Percentile95MeshToReference, Percentile95ReferenceToMesh. With point-to-point distance
        the numbers equal those of VTK's vtkHausdorffDistancePointSetFilter (HausdorffDistance,
        RelativeDistanceAtoB/BtoA, Distance), computed several times faster on all cores.
      </Documentation>
      <StringVectorProperty name="ErrorText" command="GetErrorText" information_only="1">
        <Documentation>The message of the last failed run; empty after a success.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="WarningText" command="GetWarningText" information_only="1">
        <Documentation>The warnings of the last run, one a line; empty if none.</Documentation>
      </StringVectorProperty>
      <InputProperty name="Mesh" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>
          The mesh to evaluate (M), for example a generated bone or ligament model. The output
          is a copy of it with the point array Distance (distance of each vertex to Reference).
        </Documentation>
      </InputProperty>
      <InputProperty name="Reference" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>
          The reference (R), for example the segmented ground-truth surface, in the same
          coordinate frame as Mesh (register them first; nothing is aligned here).
        </Documentation>
      </InputProperty>
      <IntVectorProperty name="TargetDistanceMethod" command="SetTargetDistanceMethod"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Point to Point" />
          <Entry value="1" text="Point to Surface" />
        </EnumerationDomain>
        <Documentation>
          Point to Point (default, as in the method): the distance of a vertex to the other
          input is the distance to its nearest vertex (same as
          vtkHausdorffDistancePointSetFilter's PointToPoint). Point to Surface: the distance to
          the closest point on the other input's triangles; both inputs must have triangles
          (polygons are triangulated), and the distances are never larger than point to point.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="64" />
        <Documentation>
          Threads used for the distance queries; 0 uses all hardware threads.
        </Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Distance">
        <Property name="TargetDistanceMethod" />
        <Property name="NumberOfThreads" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Ligament Modeling" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
