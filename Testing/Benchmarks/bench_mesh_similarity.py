"""Benchmark: MeshSimilarity (point-to-point) against VTK's vtkHausdorffDistancePointSetFilter.

Same pair of real meshes (manske radius ControlSample1_R vs ControlSample2_L, centroids
aligned) at about 3k vertices a side (vtkQuadricClustering 30^3), the original ~35k, and about
100k a side (vtkAdaptiveSubdivisionFilter, maximum edge 0.27 mm); all generated in memory.
For each size: checks that the numbers are identical (per-vertex Distance, HausdorffDistance,
directed maxima RelativeDistanceAtoB/BtoA, directed means) and prints the time ratio.

Run:  cmake --build <build> --target bench_mesh_similarity
or:   LIGAMENT_PLUGIN=<build>/lib/paraview-5.11/plugins/LigamentModeling/LigamentModeling.so \\
      LIGAMENT_BONE_DATA=<src>/Data/bones PYTHONPATH=<src>/Python:<src>/Testing/Python \\
      pvpython --force-offscreen-rendering Testing/Benchmarks/bench_mesh_similarity.py [repeats]
Exit status 1 if a summary number (HausdorffDistance, directed maxima and means) or a
per-vertex Distance differs by more than 1e-9 relative, except at vertices where VTK's
single-precision kd-tree returned a vertex that is not the nearest (then ours must equal a
brute-force search and be smaller than VTK's; those vertices are counted and printed).
"""

import sys
import time

import numpy as np

import ligament_modeling as lm

lm.load_plugin()
from bench_common import (decimated, machine, pts, read_manske, rerun, subdivided,  # noqa: E402
                          vtk_hausdorff, with_points)
from ligament_testing import producer  # noqa: E402
from paraview import simple  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

REPEATS = int(sys.argv[1]) if len(sys.argv) > 1 else 5
RTOL = 1e-9




def timed(run):
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        run()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times))


def rel(a, b):
    return abs(a - b) / max(abs(a), abs(b), 1e-300)




def bench(label, a, b):
    pa, pb = producer(a), producer(b)
    sim = simple.MeshSimilarity(Mesh=pa, Reference=pb)
    sim.TargetDistanceMethod = "Point to Point"
    algo = sim.GetClientSideObject()
    lm.update(sim, "MeshSimilarity " + label)  # first run raises on any filter error

    def run_ours(threads):
        sim.NumberOfThreads = threads
        sim.UpdateVTKObjects()
        return timed(rerun(algo))  # the vtkAlgorithm itself, as for VTK's filter below

    ours2 = run_ours(0)
    ours1 = run_ours(1)
    out = algo.GetOutputDataObject(0)

    h = vtk_hausdorff(a, b)
    vtk_t = timed(rerun(h))

    fa, fb, fo = (h.GetOutput(0).GetFieldData(), h.GetOutput(1).GetFieldData(),
                  out.GetFieldData())
    d_vtk = vtk_to_numpy(h.GetOutput(0).GetPointData().GetArray("Distance"))
    d_vtk_b = vtk_to_numpy(h.GetOutput(1).GetPointData().GetArray("Distance"))
    d_ours = vtk_to_numpy(out.GetPointData().GetArray("Distance"))
    g = lambda fd, n: fd.GetArray(n).GetTuple1(0)  # noqa: E731
    # Per vertex: VTK's vtkKdTreePointLocator searches in single precision, so at a few
    # near-ties it returns a neighbour that is not the nearest in double precision. Those
    # vertices are listed and checked against brute force (ours must be the true nearest).
    differ = np.nonzero(np.abs(d_ours - d_vtk) > RTOL * np.maximum(np.abs(d_vtk), 1e-300))[0]
    pa_np = vtk_to_numpy(a.GetPoints().GetData()).astype(np.float64)
    pb_np = vtk_to_numpy(b.GetPoints().GetData()).astype(np.float64)
    brute = np.array([np.sqrt(((pb_np - pa_np[i]) ** 2).sum(axis=1)).min() for i in differ])
    ties_ok = bool(np.all(np.abs(d_ours[differ] - brute) <= RTOL * brute) and
                   np.all(d_ours[differ] < d_vtk[differ]))
    same = np.setdiff1d(np.arange(len(d_vtk)), differ)
    diffs = {
        "Distance (per vertex, where VTK found the nearest)": float(np.max(
            np.abs(d_ours[same] - d_vtk[same]) / np.maximum(np.abs(d_vtk[same]), 1e-300))),
        "HausdorffDistance": rel(g(fo, "HausdorffDistance"), g(fa, "HausdorffDistance")),
        "max M->R": rel(g(fo, "MaxDistanceMeshToReference"), g(fa, "RelativeDistanceAtoB")),
        "max R->M": rel(g(fo, "MaxDistanceReferenceToMesh"), g(fb, "RelativeDistanceBtoA")),
        "mean M->R": rel(g(fo, "MeanDistanceMeshToReference"), float(np.mean(d_vtk))),
        "mean R->M": rel(g(fo, "MeanDistanceReferenceToMesh"), float(np.mean(d_vtk_b))),
    }
    worst = max(diffs.values())
    if len(differ):
        print("  %s: %d of %d vertices: VTK's float kd-tree returned a non-nearest vertex "
              "(VTK %s mm, ours = brute force %s mm): %s" % (
                  label, len(differ), len(d_vtk), np.array2string(d_vtk[differ], precision=9),
                  np.array2string(d_ours[differ], precision=9),
                  "ours is the true nearest" if ties_ok else "NOT EXPLAINED"))
    row = dict(label=label, na=a.GetNumberOfPoints(), nb=b.GetNumberOfPoints(),
               vtk=vtk_t, ours2=ours2, ours1=ours1, worst=worst, ties=len(differ),
               hd=g(fo, "HausdorffDistance"), ok=worst <= RTOL and ties_ok)
    print("%-22s %7d vs %7d  VTK %.4f s  ours(2 thr) %.4f s  ours(1 thr) %.4f s  "
          "ratio %.1fx (1 thr %.1fx)  HD %.6f mm  max rel diff %.1e %s" % (
              label, row["na"], row["nb"], vtk_t[0], ours2[0], ours1[0],
              vtk_t[0] / ours2[0], vtk_t[0] / ours1[0], row["hd"], worst,
              "identical" if row["ok"] else "DIFFERENT: %s" % diffs))
    for p in (sim, pa, pb):
        simple.Delete(p)
    return row


def bench_surface(label, a, b, vtk_repeats):
    """Point-to-surface: MeshSimilarity (CGAL AABB tree, threads) vs VTK's POINT_TO_CELL
    (vtkCellLocator, one thread). Numbers agree to rounding (different closest-point code)."""
    global REPEATS
    pa, pb = producer(a), producer(b)
    sim = simple.MeshSimilarity(Mesh=pa, Reference=pb)
    sim.TargetDistanceMethod = "Point to Surface"
    algo = sim.GetClientSideObject()
    lm.update(sim, "MeshSimilarity point-to-surface " + label)

    ours = timed(rerun(algo))
    out = algo.GetOutputDataObject(0)
    h = vtk_hausdorff(a, b, point_to_cell=True)
    saved, REPEATS = REPEATS, vtk_repeats
    vtk_t = timed(rerun(h))
    REPEATS = saved
    d_vtk = vtk_to_numpy(h.GetOutput(0).GetPointData().GetArray("Distance"))
    d_ours = vtk_to_numpy(out.GetPointData().GetArray("Distance"))
    worst = float(np.max(np.abs(d_ours - d_vtk) / np.maximum(np.abs(d_vtk), 1e-3)))
    hd_vtk = h.GetOutput(0).GetFieldData().GetArray("HausdorffDistance").GetTuple1(0)
    hd = out.GetFieldData().GetArray("HausdorffDistance").GetTuple1(0)
    worst = max(worst, rel(hd, hd_vtk))
    print("%-22s %7d vs %7d  point-to-surface: VTK point-to-cell %.3f s  ours %.4f s  "
          "ratio %.1fx  HD %.6f mm (VTK %.6f)  max rel diff %.1e" % (
              label, a.GetNumberOfPoints(), b.GetNumberOfPoints(), vtk_t[0], ours[0],
              vtk_t[0] / ours[0], hd, hd_vtk, worst))
    for p in (sim, pa, pb):
        simple.Delete(p)
    return dict(label=label, na=a.GetNumberOfPoints(), nb=b.GetNumberOfPoints(), vtk=vtk_t,
                ours=ours, worst=worst, ok=worst <= 1e-9, vtk_repeats=vtk_repeats)


print("machine:", machine())
print("repeats per timing: %d (min reported, median in parentheses in the table)" % REPEATS)
cs1 = read_manske("ControlSample1_R_Radius_Mesh.vtp")
cs2_raw = read_manske("ControlSample2_L_Radius_Mesh.vtp")
c1 = vtk_to_numpy(cs1.GetPoints().GetData()).astype(np.float64).mean(axis=0)
c2 = vtk_to_numpy(cs2_raw.GetPoints().GetData()).astype(np.float64).mean(axis=0)
cs2 = with_points(cs2_raw, pts(cs2_raw) + (c1 - c2))

small = (decimated(cs1, 30), decimated(cs2, 30))
large = (subdivided(cs1, 0.27), subdivided(cs2, 0.27))
rows = [
    bench("~3k (clustered 30^3)", *small),
    bench("original (~35k)", cs1, cs2),
    bench("~100k (subdivided)", *large),
]
surface_rows = [
    bench_surface("~3k (clustered 30^3)", *small, vtk_repeats=REPEATS),
    bench_surface("original (~35k)", cs1, cs2, vtk_repeats=1),
]

print()
print("| Mesh pair | Vertices M / R | VTK point-to-point [s] | MeshSimilarity 2 threads [s] "
      "| MeshSimilarity 1 thread [s] | Speed-up 2 thr (1 thr) | Max rel. difference "
      "| Vertices where VTK's float kd-tree missed the nearest |")
print("|---|---|---|---|---|---|---|---|")
for r in rows:
    print("| %s | %d / %d | %.4f (%.4f) | %.4f (%.4f) | %.4f (%.4f) | %.1fx (%.1fx) | %.1e | %d |" % (
        r["label"], r["na"], r["nb"], r["vtk"][0], r["vtk"][1], r["ours2"][0], r["ours2"][1],
        r["ours1"][0], r["ours1"][1], r["vtk"][0] / r["ours2"][0], r["vtk"][0] / r["ours1"][0],
        r["worst"], r["ties"]))
print()
print("| Mesh pair (point-to-surface) | Vertices M / R | VTK point-to-cell [s] "
      "| MeshSimilarity point-to-surface [s] | Speed-up | Max rel. difference |")
print("|---|---|---|---|---|---|")
for r in surface_rows:
    print("| %s | %d / %d | %.3f%s | %.4f (%.4f) | %.1fx | %.1e |" % (
        r["label"], r["na"], r["nb"], r["vtk"][0],
        " (%.3f)" % r["vtk"][1] if r["vtk_repeats"] > 1 else " (1 run)",
        r["ours"][0], r["ours"][1], r["vtk"][0] / r["ours"][0], r["worst"]))
sys.exit(0 if all(r["ok"] for r in rows + surface_rows) else 1)
