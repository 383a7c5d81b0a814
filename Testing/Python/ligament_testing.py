"""Shared helpers of the Python tests (run under pvpython / pvbatch by CTest).

Real bones come from $LIGAMENT_BONE_DATA (default: the project's Data/bones, where the meshes
the tests use ship with their licences).
"""

import math
import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints, vtkStringArray
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkMultiBlockDataSet, vtkPolyData

import ligament_modeling as lm

BONE_DATA = os.environ.get("LIGAMENT_BONE_DATA",
                           os.path.join(lm.project_root(), "Data", "bones"))


def setup():
    """Load the plugin; return paraview.simple."""
    lm.load_plugin()
    from paraview import simple
    return simple


def check(cond, message):
    """Assertion that survives python -O and prints what failed."""
    if not cond:
        raise AssertionError(message)


def close(a, b, tol, what):
    check(abs(a - b) <= tol, "%s: %r differs from %r by more than %g" % (what, a, b, tol))


def producer(data):
    """A paraview.simple source proxy serving an in-memory VTK data object."""
    from paraview import simple
    p = simple.TrivialProducer()
    p.GetClientSideObject().SetOutput(data)
    p.UpdatePipeline()
    return p


def multiblock(items):
    """A vtkMultiBlockDataSet of the data objects `items` (blocks 0, 1, ...)."""
    mb = vtkMultiBlockDataSet()
    for i, d in enumerate(items):
        mb.SetBlock(i, d)
    return mb


def polydata(points, triangles):
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(points, dtype=float), deep=True))
    pd.SetPoints(pts)
    cells = vtkCellArray()
    for t in triangles:
        cells.InsertNextCell(3, [int(i) for i in t])
    pd.SetPolys(cells)
    return pd


def landmarks(named):
    """Point set with a string point array Label from {label: (x, y, z)}."""
    pd = vtkPolyData()
    pts = vtkPoints()
    labels = vtkStringArray()
    labels.SetName("Label")
    verts = vtkCellArray()
    for i, (label, xyz) in enumerate(named.items()):
        pts.InsertNextPoint(*[float(v) for v in xyz])
        labels.InsertNextValue(label)
        verts.InsertNextCell(1, [i])
    pd.SetPoints(pts)
    pd.SetVerts(verts)
    pd.GetPointData().AddArray(labels)
    return pd


def points_of(data):
    return vtk_to_numpy(data.GetPoints().GetData()).astype(float)


def triangles_of(data):
    """(M, 3) triangle indices of a triangulated vtkPolyData."""
    conn = vtk_to_numpy(data.GetPolys().GetConnectivityArray())
    offs = vtk_to_numpy(data.GetPolys().GetOffsetsArray())
    check(np.all(np.diff(offs) == 3), "mesh is not all triangles")
    return conn.reshape(-1, 3)


def cylinder(cx, r, h, nt, nz, phase=0.0):
    """Closed cylinder along z through (cx, 0), as numpy points and triangles."""
    t = phase + 2 * np.pi * np.arange(nt) / nt
    z = h * np.arange(nz + 1) / nz
    pts = [(cx + r * np.cos(a), r * np.sin(a), zz) for zz in z for a in t]
    tris = []
    for k in range(nz):
        for i in range(nt):
            a, b = k * nt + i, k * nt + (i + 1) % nt
            tris += [(a, b, b + nt), (a, b + nt, a + nt)]
    bottom, top = len(pts), len(pts) + 1
    pts += [(cx, 0, 0), (cx, 0, h)]
    for i in range(nt):
        tris += [(bottom, (i + 1) % nt, i), (top, nz * nt + i, nz * nt + (i + 1) % nt)]
    return np.array(pts), np.array(tris)


def read_bone(relpath, scale=1.0, subdivisions=0):
    """A real bone mesh of Data/bones, triangulated and merged, scaled to mm and optionally refined by
    Loop subdivision (only for the closed, manifold ones). Returns a vtkPolyData."""
    from paraview import simple
    from paraview import servermanager as sm
    path = os.path.join(BONE_DATA, relpath)
    check(os.path.exists(path), "bone mesh missing: %s (Data/bones of the project)" % path)
    src = simple.OpenDataFile(path)
    mesh = simple.ExtractSurface(Input=src)
    mesh = simple.Triangulate(Input=mesh)
    mesh = simple.Clean(Input=mesh, Tolerance=0.0)
    if scale != 1.0:
        mesh = simple.Transform(Input=mesh)
        mesh.Transform.Scale = [scale, scale, scale]
    if subdivisions:
        mesh = simple.LoopSubdivision(Input=mesh, NumberofSubdivisions=subdivisions)
    mesh.UpdatePipeline()
    out = vtkPolyData()
    out.DeepCopy(sm.Fetch(mesh))
    out.GetPointData().Initialize()
    out.GetCellData().Initialize()
    return out


def facing_landmarks(bone_a, bone_b, fractions, prefix_a="A", prefix_b="B", axis=None):
    """Landmarks on the borders of two roughly parallel bones that face each other: for each
    fraction of bone A's length along its principal axis (or `axis`), the vertex of A (in a
    2 mm slab) closest to B's vertices, and the vertex of B closest to that one."""
    pa, pb = points_of(bone_a), points_of(bone_b)
    c = pa.mean(axis=0)
    if axis is None:
        w, v = np.linalg.eigh(np.cov((pa - c).T))
        axis = v[:, -1]
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    s = (pa - c) @ axis
    lo, hi = s.min(), s.max()
    out = {}
    for name, f in fractions.items():
        target = lo + f * (hi - lo)
        half = 2.0  # widened for coarse meshes until the slab holds a few vertices
        slab = np.where(np.abs(s - target) < half)[0]
        while len(slab) < 3 and half < 0.5 * (hi - lo):
            half *= 2
            slab = np.where(np.abs(s - target) < half)[0]
        check(len(slab) > 0, "no vertices of bone A near fraction %g" % f)
        d = np.linalg.norm(pa[slab][:, None, :] - pb[None, :, :], axis=2)
        ia, ib = np.unravel_index(np.argmin(d), d.shape)
        out[prefix_a + name] = pa[slab[ia]]
        out[prefix_b + name] = pb[ib]
    return out, axis


def run_tool(main, argv):
    """A command-line tool's main(argv) in this process, its output captured (and echoed);
    returns (exit status, stdout + stderr text)."""
    import contextlib
    import io
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf):
        try:
            rc = main(argv)
        except SystemExit as e:
            rc = e.code
    text = buf.getvalue()
    sys.stdout.write(text)
    return rc, text


def read_mesh(path):
    """(points V x 3 float, triangles F x 3) of a triangle .vtp file."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    pd = r.GetOutput()
    check(pd.GetNumberOfPoints() > 0, "%s reads back empty" % path)
    pts = vtk_to_numpy(pd.GetPoints().GetData()).astype(float)
    tris = vtk_to_numpy(pd.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    return pts, tris


def surface_distance(points, triangles, p):
    """Distance (mm) from point p to the triangle surface (points, triangles): VTK's cell
    locator, exact point-to-triangle distance."""
    from vtkmodules.vtkCommonDataModel import vtkCellLocator
    import vtkmodules.vtkCommonCore as cc
    pd = polydata(points, triangles)
    loc = vtkCellLocator()
    loc.SetDataSet(pd)
    loc.BuildLocator()
    closest = [0.0, 0.0, 0.0]
    cell, sub, d2 = cc.reference(0), cc.reference(0), cc.reference(0.0)
    loc.FindClosestPoint([float(x) for x in p], closest, cell, sub, d2)
    return math.sqrt(float(d2))


def read_xml(path):
    """Read back a .vtp / .vtu written by the tools: inline binary (never appended), not empty."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLUnstructuredGridReader
    with open(path, "rb") as f:
        head = f.read(400000)
    check(b"<AppendedData" not in head, "%s is in appended mode" % path)
    check(b'format="binary"' in head, "%s is not inline binary" % path)
    r = vtkXMLPolyDataReader() if path.endswith(".vtp") else vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    out = r.GetOutput()
    check(out.GetNumberOfPoints() > 0, "%s reads back empty" % path)
    return out


def run_main(fn):
    """Run a test function; print a clear failure and exit non-zero on any error."""
    try:
        fn()
    except Exception as e:  # noqa: BLE001 - the test harness reports every failure
        import traceback
        traceback.print_exc()
        print("FAILED: %s" % e)
        sys.exit(1)
    print("PASSED")  # normal end: pvbatch under MPI must finalize, so no sys.exit here


def tet_quality(grid):
    """(signed volumes, radius-edge ratios) of the VTK_TETRA cells of an unstructured grid,
    computed here independently of the filter's own statistics."""
    pts = points_of(grid)
    conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4)
    p = pts[conn]
    a, b, c = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]
    det = np.einsum("ij,ij->i", a, np.cross(b, c))
    num = (np.einsum("ij,ij->i", a, a)[:, None] * np.cross(b, c)
           + np.einsum("ij,ij->i", b, b)[:, None] * np.cross(c, a)
           + np.einsum("ij,ij->i", c, c)[:, None] * np.cross(a, b))
    radius = np.linalg.norm(num, axis=1) / (2 * np.abs(det))
    edges = [p[:, i] - p[:, j] for i, j in ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))]
    shortest = np.min([np.linalg.norm(e, axis=1) for e in edges], axis=0)
    return det / 6.0, radius / shortest


def separate_chain(simple, bone_a, bone_b, landmarks, lig):
    """One ligament of a definition through the separate filters, as IOM Ligaments chains
    them: Ligament Sheet (the definition's properties) -> Extrude Ligament with the sheet's
    refined bones -> Tetrahedralize Ligament. Returns the (sheet, solid, tets) proxies; the next
    ligament takes OutputPort(solid, 1) and OutputPort(solid, 2) as its bones."""
    sheet = simple.LigamentSheet(BoneA=bone_a, BoneB=bone_b, Landmarks=landmarks,
                                 **lig.sheet_properties())
    solid = simple.ExtrudeLigament(Input=sheet, BoneA=simple.OutputPort(sheet, 1),
                                   BoneB=simple.OutputPort(sheet, 2), Thickness=lig.thickness)
    return sheet, solid, simple.TetrahedralizeLigament(Input=solid)
