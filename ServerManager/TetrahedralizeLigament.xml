<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="TetrahedralizeLigament" class="vtkTetrahedralizeLigament"
      label="Tetrahedralize Ligament">
      <Documentation
        long_help="Fills a closed ligament solid with linear tetrahedra (TetGen) for finite-element models."
        short_help="Closed ligament solid to tetrahedral mesh.">
        Fills a closed, manifold, consistently oriented triangle surface (the output of
        Extrude Ligament) with linear tetrahedra using TetGen, optionally after an isotropic
        remeshing of the surface (CGAL). Self-intersecting surfaces are refused before TetGen
        runs. Input vertices keep their positions, ids and integer point arrays (BoneContact,
        BoneVertexId, Layer); a new point on the surface takes the value shared by the corners
        of the vertex, edge or triangle it lies on (so Steiner points on a bone-contact wall
        are contact nodes too), otherwise BoneContact 0 and -1 for the other arrays. The
        array SurfacePointId gives each node's input point id (-1 for new points). Field
        data: MinRadiusEdgeRatio, MaxRadiusEdgeRatio, MinDihedralAngle, MaxDihedralAngle,
        Volume, SurfaceVolume, NumberOfTetrahedra, InvertedTetrahedra,
        NumberOfSteinerPoints, TetGenSwitches, TetrahedraAboveRadiusEdgeBound,
        ShareAboveRadiusEdgeBound, SurfaceRemeshed, RemeshEdgeLength,
        FirstPassShareAboveBound and FiberLength. With Auto Remesh on (default), a mesh that
        leaves more than Max Share Above Bound of its tetrahedra above the radius-edge bound
        (curved sheets over real bones) is made again from the surface remeshed at half the
        thickness (contact vertices kept) with Preserve Boundary. The cell array
        FiberDirection holds the unit fibre direction of every tetrahedron, along the
        ligament from the bone-A contact line to the bone-B contact line (the rulings of the
        sheet).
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
        <Documentation>The closed ligament solid (triangle surface without boundary).</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="MaxRadiusEdgeRatio" command="SetMaxRadiusEdgeRatio"
        number_of_elements="1" default_values="1.5">
        <DoubleRangeDomain name="range" min="0" max="4" />
        <Documentation>
          TetGen -q: upper bound of circumradius / shortest edge of the tetrahedra (0.612 for
          the regular tetrahedron). 0 turns quality refinement off; otherwise at least 1.0
          (TetGen does not terminate below). With Preserve Boundary on, tetrahedra touching a
          coarse boundary may stay above the bound (see MaxRadiusEdgeRatio in the field data).
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinDihedralAngle" command="SetMinDihedralAngle"
        number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="20" />
        <Documentation>
          TetGen -q.../d: lower bound of the dihedral angles in degrees. 0 keeps TetGen's
          default (no bound); at most 20. TetGen does not guarantee it: see MinDihedralAngle
          in the field data. With Maximum Radius-Edge Ratio 0, TetGen's ratio 2.0 applies.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaxVolume" command="SetMaxVolume" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="10" />
        <Documentation>
          TetGen -a: upper bound of the tetrahedron volume in mm^3; 0 means none.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PreserveBoundary" command="SetPreserveBoundary"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          TetGen -Y: keep the surface triangles as they are (no new points on the surface).
          TetGen then adds almost no interior points unless the surface is already fine: use a
          Target Edge Length with it.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TargetEdgeLength" command="SetTargetEdgeLength"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="5" />
        <Documentation>
          When positive, the surface is first remeshed isotropically (CGAL, 3 iterations) to
          this edge length in mm, keeping the vertices with a nonzero label (bone-contact
          nodes) and sharp edges. 0: no remeshing. About the ligament thickness or less.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="AutoRemesh" command="SetAutoRemesh" number_of_elements="1"
        default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          When Target Edge Length is 0 and more than Max Share Above Bound of the tetrahedra
          exceed Maximum Radius-Edge Ratio (TetGen cannot refine next to the small angles of
          a curved sheet's triangles), remesh the surface isotropically at half the thickness
          (field data Thickness of Extrude Ligament, else 2 x volume / area), keeping the
          contact vertices, and tetrahedralize it again with Preserve Boundary; the mesh with
          fewer tetrahedra above the bound is kept (field data SurfaceRemeshed).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaxShareAboveBound" command="SetMaxShareAboveBound"
        number_of_elements="1" default_values="0.01" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          The share (0 to 1) of tetrahedra above Maximum Radius-Edge Ratio accepted without
          quality remeshing (default 0.01 = 1 %).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ComputeFiberDirection" command="SetComputeFiberDirection"
        number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Add the cell array FiberDirection: per tetrahedron, the unit direction of the
          straight fibre (ruling) from the bone-A contact line to the bone-B contact line
          through it. Needs nodes labelled 1 and 2; the FE writers and the renders use it.
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="LabelArrayName" command="SetLabelArrayName"
        number_of_elements="1" default_values="BoneContact" panel_visibility="advanced">
        <Documentation>
          Integer point array of the labels (0 free, 1 bone A, 2 bone B): its nonzero vertices
          stay fixed when remeshing, and new points not on a labelled simplex get 0.
        </Documentation>
      </StringVectorProperty>
      <PropertyGroup label="Quality">
        <Property name="MaxRadiusEdgeRatio" />
        <Property name="MinDihedralAngle" />
        <Property name="MaxVolume" />
        <Property name="AutoRemesh" />
        <Property name="MaxShareAboveBound" />
      </PropertyGroup>
      <PropertyGroup label="Surface">
        <Property name="PreserveBoundary" />
        <Property name="TargetEdgeLength" />
        <Property name="LabelArrayName" />
        <Property name="ComputeFiberDirection" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Ligament Modeling" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
