"""MeshSimilarity on real bone meshes (manske radii, mm) against VTK's
vtkHausdorffDistancePointSetFilter (point-to-point), plus point-to-surface and error cases.

Run by CTest under pvpython (LIGAMENT_PLUGIN, LIGAMENT_BONE_DATA, PYTHONPATH set)."""

import math
import os

import numpy as np

import ligament_modeling as lm
from ligament_testing import SoftChecks, expect_ligament_error, points_of, producer, with_points

lm.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403
from paraview import simple  # noqa: E402
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonCore import vtkPoints  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkCellLocator, vtkGenericCell, vtkPolyData  # noqa: E402
from vtkmodules.vtkFiltersModeling import vtkHausdorffDistancePointSetFilter  # noqa: E402
from vtkmodules.vtkCommonCore import reference as vtk_reference  # noqa: E402

DATA = os.path.join(os.environ["LIGAMENT_BONE_DATA"], "manske")
RTOL = 1e-9
check = SoftChecks()


def close(a, b, what, rtol=RTOL):
    ok = abs(a - b) <= rtol * max(abs(a), abs(b), 1e-300)
    check(ok, "%s: %.15g vs %.15g" % (what, a, b))


def field(data, name):
    arr = data.GetFieldData().GetAbstractArray(name)
    assert arr is not None, "field data %s missing" % name
    return arr.GetValue(0) if arr.IsA("vtkStringArray") else arr.GetTuple1(0)


def read(name):
    r = simple.XMLPolyDataReader(FileName=[os.path.join(DATA, name)])
    return r, lm.fetch(r, name)


def translated_copy(data, offset):
    return with_points(data, points_of(data) + offset)


def compare_with_vtk(mesh_src, mesh, ref_src, ref, label):
    sim = simple.MeshSimilarity(Mesh=mesh_src, Reference=ref_src)
    sim.TargetDistanceMethod = "Point to Point"
    ours = lm.fetch(sim, "MeshSimilarity " + label)

    h = vtkHausdorffDistancePointSetFilter()
    h.SetInputData(0, mesh)
    h.SetInputData(1, ref)
    h.SetTargetDistanceMethodToPointToPoint()
    h.Update()
    a, b = h.GetOutput(0), h.GetOutput(1)
    d_ab = vtk_to_numpy(a.GetPointData().GetArray("Distance"))
    d_ba = vtk_to_numpy(b.GetPointData().GetArray("Distance"))
    d_ours = vtk_to_numpy(ours.GetPointData().GetArray("Distance"))

    check(ours.GetNumberOfPoints() == mesh.GetNumberOfPoints(),
          "%s: output is a copy of Mesh (%d points)" % (label, ours.GetNumberOfPoints()))
    check(ours.GetNumberOfCells() == mesh.GetNumberOfCells(), "%s: cells kept" % label)
    rel = np.max(np.abs(d_ours - d_ab) / np.maximum(np.abs(d_ab), 1e-300))
    check(rel <= RTOL, "%s: per-point Distance equals VTK's (max rel diff %.3g)" % (label, rel))
    close(field(ours, "HausdorffDistance"), field(a, "HausdorffDistance"),
          label + ": HausdorffDistance")
    close(field(ours, "MaxDistanceMeshToReference"), field(a, "RelativeDistanceAtoB"),
          label + ": directed max M->R = RelativeDistanceAtoB")
    close(field(ours, "MaxDistanceReferenceToMesh"), field(b, "RelativeDistanceBtoA"),
          label + ": directed max R->M = RelativeDistanceBtoA")
    close(field(ours, "MeanEuclideanDistance"), float(np.mean(d_ab)),
          label + ": MeanEuclideanDistance = mean of VTK's Distance (A)")
    close(field(ours, "MeanDistanceMeshToReference"), float(np.mean(d_ab)),
          label + ": directed mean M->R")
    close(field(ours, "MeanSquaredDistance"), float(np.mean(d_ab ** 2)),
          label + ": MeanSquaredDistance = mean of VTK's Distance (A) squared")
    close(field(ours, "MeanDistanceReferenceToMesh"), float(np.mean(d_ba)),
          label + ": directed mean R->M = mean of VTK's Distance (B)")
    n = len(d_ab) + len(d_ba)
    close(field(ours, "AverageSymmetricSurfaceDistance"), float((d_ab.sum() + d_ba.sum()) / n),
          label + ": ASSD (pooled)")
    close(field(ours, "RMSSymmetricSurfaceDistance"),
          math.sqrt(float(((d_ab ** 2).sum() + (d_ba ** 2).sum()) / n)), label + ": RMS (pooled)")
    p95 = max(np.percentile(d_ab, 95), np.percentile(d_ba, 95))
    close(field(ours, "Hausdorff95"), float(p95), label + ": Hausdorff95 = max directed P95")
    check(field(ours, "TargetDistanceMethod") == "PointToPoint", label + ": method recorded")
    print("   %s: HD %.4f mm, HD95 %.4f, ASSD %.4f, mean %.4f" % (
        label, field(ours, "HausdorffDistance"), field(ours, "Hausdorff95"),
        field(ours, "AverageSymmetricSurfaceDistance"), field(ours, "MeanEuclideanDistance")))
    return sim, ours


# --- 1. Two different radii (control samples 1 and 2), centroids aligned ---------------------
cs1_src, cs1 = read("ControlSample1_R_Radius_Mesh.vtp")
cs2_raw_src, cs2_raw = read("ControlSample2_L_Radius_Mesh.vtp")
c1 = vtk_to_numpy(cs1.GetPoints().GetData()).astype(np.float64).mean(axis=0)
c2 = vtk_to_numpy(cs2_raw.GetPoints().GetData()).astype(np.float64).mean(axis=0)
cs2 = translated_copy(cs2_raw, c1 - c2)
cs2_src = producer(cs2)
sim_pp, ours_pp = compare_with_vtk(cs1_src, cs1, cs2_src, cs2, "CS1 vs CS2 radius")

# --- 2. A radius against a perturbed copy of itself -----------------------------------------
rng = np.random.default_rng(11)
pert = vtkPolyData()
pert.DeepCopy(cs1)
pp = vtk_to_numpy(cs1.GetPoints().GetData()).astype(np.float64)
pp = pp + rng.normal(0.0, 0.3, pp.shape) + np.array([0.5, -0.25, 0.1])
pts = vtkPoints()
pts.SetData(numpy_to_vtk(np.ascontiguousarray(pp), deep=True))
pert.SetPoints(pts)
compare_with_vtk(cs1_src, cs1, producer(pert), pert, "CS1 radius vs perturbed copy")

# --- 3. Point-to-surface: never farther than point-to-point; equals a cell locator ----------
sim_ps = simple.MeshSimilarity(Mesh=cs1_src, Reference=cs2_src)
sim_ps.TargetDistanceMethod = "Point to Surface"
ours_ps = lm.fetch(sim_ps, "MeshSimilarity point-to-surface")
d_ps = vtk_to_numpy(ours_ps.GetPointData().GetArray("Distance"))
d_pp = vtk_to_numpy(ours_pp.GetPointData().GetArray("Distance"))
check(np.all(d_ps <= d_pp + 1e-12), "point-to-surface distances <= point-to-point")
check(field(ours_ps, "HausdorffDistance") <= field(ours_pp, "HausdorffDistance") + 1e-12,
      "point-to-surface Hausdorff <= point-to-point")
check(field(ours_ps, "TargetDistanceMethod") == "PointToSurface", "method recorded (surface)")
loc = vtkCellLocator()
loc.SetDataSet(cs2)
loc.BuildLocator()
cell, cid, sid, d2 = vtkGenericCell(), vtk_reference(0), vtk_reference(0), vtk_reference(0.0)
closest = [0.0, 0.0, 0.0]
worst = 0.0
for i in range(0, cs1.GetNumberOfPoints(), 97):
    loc.FindClosestPoint(cs1.GetPoint(i), closest, cell, cid, sid, d2)
    worst = max(worst, abs(math.sqrt(float(d2)) - d_ps[i]))
check(worst < 1e-9, "point-to-surface equals vtkCellLocator on every 97th vertex (max diff %.3g mm)"
      % worst)
print("   point-to-surface: HD %.4f mm, ASSD %.4f" % (
    field(ours_ps, "HausdorffDistance"), field(ours_ps, "AverageSymmetricSurfaceDistance")))

# Any vtkPointSet: the same surfaces as unstructured grids give the same numbers.
from vtkmodules.vtkFiltersCore import vtkAppendFilter  # noqa: E402


def as_grid(pd):
    ap = vtkAppendFilter()
    ap.AddInputData(pd)
    ap.Update()
    return ap.GetOutput()


sim_ug = simple.MeshSimilarity(Mesh=producer(as_grid(cs1)), Reference=producer(as_grid(cs2)))
sim_ug.TargetDistanceMethod = "Point to Surface"
ours_ug = lm.fetch(sim_ug, "MeshSimilarity on unstructured grids")
check(ours_ug.IsA("vtkUnstructuredGrid"), "unstructured-grid Mesh gives an unstructured grid")
for name in ("HausdorffDistance", "AverageSymmetricSurfaceDistance", "Hausdorff95"):
    close(field(ours_ug, name), field(ours_ps, name), "unstructured grids, point-to-surface " + name)

# --- 4. Error cases: LigamentError with a clear message ------------------------------------
def expect_error(mesh, ref, method, words, what):
    s = simple.MeshSimilarity(Mesh=mesh, Reference=ref)
    s.TargetDistanceMethod = method
    expect_ligament_error(s, words, what, "MeshSimilarity", check)


empty_src = producer(vtkPolyData())
expect_error(empty_src, cs2_src, "Point to Point", ["Mesh is empty"], "empty Mesh")
expect_error(cs1_src, empty_src, "Point to Point", ["Reference is empty"], "empty Reference")

nan_pd = vtkPolyData()
nan_pd.DeepCopy(cs2)
nan_pts = vtk_to_numpy(nan_pd.GetPoints().GetData()).astype(np.float64)
nan_pts[5, 1] = np.nan
np_pts = vtkPoints()
np_pts.SetData(numpy_to_vtk(np.ascontiguousarray(nan_pts), deep=True))
nan_pd.SetPoints(np_pts)
expect_error(cs1_src, producer(nan_pd), "Point to Point",
             ["Reference", "point 5", "non-finite"], "NaN in Reference")

cloud = vtkPolyData()
cloud.SetPoints(cs2.GetPoints())  # points only, no triangles
cloud_src = producer(cloud)
expect_error(cs1_src, cloud_src, "Point to Surface",
             ["Reference has no triangles", "TargetDistanceMethod = 0"],
             "point-to-surface without triangles")
s = simple.MeshSimilarity(Mesh=cs1_src, Reference=cloud_src)
check(lm.fetch(s).GetNumberOfPoints() == cs1.GetNumberOfPoints(),
      "point-to-point works on a point cloud without triangles")

check.finish("all MeshSimilarity checks passed")
