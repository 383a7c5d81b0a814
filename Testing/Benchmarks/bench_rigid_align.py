"""Benchmark: RigidAlign against VTK's vtkIterativeClosestPointTransform.

Moving: manske radius ControlSample1_R clustered to ~3k vertices (vtkQuadricClustering 30^3).
Fixed: the 35,847-vertex original moved by a known rigid transform A. The true moving -> fixed
transform is therefore A. Pairs:
  "small"  A = 20 degrees about (1, 2, 3) and (8, -5, 12) mm: both methods start close enough;
  "flip"   A = 180 degrees about the bone's main axis, then 30 degrees, (20, 10, -15) mm:
           needs the principal-axis candidates (VTK's ICP only matches centroids).
VTK: rigid body, 100 iterations, 3000 landmarks, StartByMatchingCentroids on, mean distance
check off (as in ../shared/reference/platform-notes.md). RigidAlign: defaults (principal axes,
MaximumIterations 100, Tolerance 1e-6 mm), 2 threads and 1 thread.
Both are timed as the bare vtkAlgorithm / transform update in this process (minimum of the
repeats, median in parentheses). Both results are evaluated the same way: the RMS distance of
the moved Moving vertices to the Fixed surface (vtkCellLocator), and the error against A
(rotation angle, and the largest displacement of a Moving vertex relative to A).

Run:  cmake --build <build> --target bench_rigid_align
or:   LIGAMENT_PLUGIN=<build>/lib/paraview-5.11/plugins/LigamentModeling/LigamentModeling.so \\
      LIGAMENT_BONE_DATA=<src>/Data/bones PYTHONPATH=<src>/Python:<src>/Testing/Python \\
      pvpython --force-offscreen-rendering Testing/Benchmarks/bench_rigid_align.py \\
      [repeats (5)] [VTK repeats (min(repeats, 3))]
Exit status 1 if RigidAlign's result is off A by more than 0.05 mm at any vertex.
"""

import math
import sys
import time

import numpy as np

import ligament_modeling as lm

lm.load_plugin()
from bench_common import (affine, decimated, machine, pts, read_manske, rerun,  # noqa: E402
                          rotation, transformed, vtk_icp)
from ligament_testing import producer  # noqa: E402
from paraview import simple  # noqa: E402
from vtkmodules.vtkCommonCore import reference as vtk_reference  # noqa: E402
from vtkmodules.vtkCommonDataModel import (  # noqa: E402
    vtkCellLocator, vtkGenericCell)

REPEATS = int(sys.argv[1]) if len(sys.argv) > 1 else 5
VTK_REPEATS = int(sys.argv[2]) if len(sys.argv) > 2 else min(REPEATS, 3)






def timed(run, repeats):
    """(min wall, median wall, min CPU time of this process) over the repeats, in seconds. On a
    shared machine the CPU time of a single-threaded run is the load-independent number."""
    times, cpu = [], []
    for _ in range(repeats):
        c0, t0 = time.process_time(), time.perf_counter()
        run()
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return min(times), float(np.median(times)), min(cpu)




def evaluate(T, A, moving, locator):
    """RMS distance of T*moving to the Fixed surface, rotation error (degrees) and the largest
    vertex displacement between T and the true A (mm)."""
    p = pts(moving)
    q = p @ T[:3, :3].T + T[:3, 3]
    cell, cid, sid, d2 = vtkGenericCell(), vtk_reference(0), vtk_reference(0), vtk_reference(0.0)
    closest = [0.0, 0.0, 0.0]
    s = 0.0
    for x in q:
        locator.FindClosestPoint(x.tolist(), closest, cell, cid, sid, d2)
        s += float(d2)
    rms = math.sqrt(s / len(q))
    truth = p @ A[:3, :3].T + A[:3, 3]
    disp = float(np.linalg.norm(q - truth, axis=1).max())
    Rerr = T[:3, :3] @ A[:3, :3].T
    angle = math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(Rerr) - 1) / 2))))
    return rms, angle, disp


def bench(label, moving, original, A):
    fixed = transformed(original, A)
    locator = vtkCellLocator()
    locator.SetDataSet(fixed)
    locator.BuildLocator()

    pm, pf = producer(moving), producer(fixed)
    f = simple.RigidAlign(Moving=pm, Fixed=pf)
    algo = f.GetClientSideObject()
    lm.update(f, "RigidAlign " + label)

    def ours(threads):
        f.NumberOfThreads = threads
        f.UpdateVTKObjects()
        t = timed(rerun(algo), REPEATS)
        out = algo.GetOutputDataObject(0)
        fd = out.GetFieldData()
        T = np.array([fd.GetArray("Transform").GetComponent(0, k) for k in range(16)]).reshape(4, 4)
        return t, T, fd.GetArray("RMSDistance").GetTuple1(0), int(fd.GetArray("Iterations").GetTuple1(0))

    t2, T2, rms_own, iters = ours(0)
    t1, T1, _, _ = ours(1)
    check_same = float(np.abs(T2 - T1).max())

    icp = vtk_icp(moving, fixed)
    tv = timed(rerun(icp), VTK_REPEATS)
    M = icp.GetMatrix()
    TV = np.array([[M.GetElement(i, j) for j in range(4)] for i in range(4)])

    ev_ours = evaluate(T2, A, moving, locator)
    ev_vtk = evaluate(TV, A, moving, locator)
    row = dict(label=label, nm=moving.GetNumberOfPoints(), nf=fixed.GetNumberOfPoints(),
               ours2=t2, ours1=t1, vtk=tv, ev_ours=ev_ours, ev_vtk=ev_vtk, iters=iters,
               rms_own=rms_own, vtk_iters=icp.GetNumberOfIterations(),
               vtk_mean=icp.GetMeanDistance(), threads_diff=check_same,
               ok=ev_ours[2] < 0.05)
    print("%-6s %d -> %d vertices | RigidAlign %.4f s (1 thr %.4f s, CPU %.4f s), RMS %.4f mm (own %.4f), "
          "rot err %.4f deg, max disp %.4f mm, %d it | VTK ICP %.3f s, RMS %.4f mm, rot err %.3f "
          "deg, max disp %.3f mm, %d it (CPU %.3f s) | speed-up %.1fx | 1 vs 2 threads max |dT| %.1e" % (
              label, row["nm"], row["nf"], t2[0], t1[0], t1[2], ev_ours[0], rms_own, ev_ours[1],
              ev_ours[2], iters, tv[0], ev_vtk[0], ev_vtk[1], ev_vtk[2], row["vtk_iters"],
              tv[2], tv[0] / t2[0], check_same))
    for p in (f, pm, pf):
        simple.Delete(p)
    return row


print("machine:", machine())
print("repeats per timing: RigidAlign %d, VTK %d (min reported, median in parentheses)" % (
    REPEATS, VTK_REPEATS))
cs1 = read_manske("ControlSample1_R_Radius_Mesh.vtp")
small = decimated(cs1, 30)
p = pts(cs1)
w, v = np.linalg.eigh(np.cov((p - p.mean(axis=0)).T))
main_axis = v[:, -1]
rows = [
    bench("small", small, cs1, affine(rotation(20, (1, 2, 3)), (8.0, -5.0, 12.0))),
    bench("flip", small, cs1,
          affine(rotation(30, (0, 1, 1)) @ rotation(180, main_axis), (20.0, 10.0, -15.0))),
]
print()
print("| Pair | Vertices Moving / Fixed | RigidAlign 2 threads [s] | RigidAlign 1 thread [s] "
      "(CPU) | RigidAlign RMS [mm] | RigidAlign error: rotation [deg] / max vertex [mm] "
      "| iterations | VTK ICP [s] (CPU) | VTK ICP RMS [mm] | VTK error: rotation [deg] / max "
      "vertex [mm] | Speed-up wall 2 thr (CPU 1 thr) |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print("| %s | %d / %d | %.4f (%.4f) | %.4f (%.4f) (%.4f) | %.4f | %.4f / %.4f | %d "
          "| %.3f (%.3f) (%.3f) | %.4f | %.3f / %.3f | %.0fx (%.0fx) |" % (
              r["label"], r["nm"], r["nf"], r["ours2"][0], r["ours2"][1], r["ours1"][0],
              r["ours1"][1], r["ours1"][2], r["ev_ours"][0], r["ev_ours"][1], r["ev_ours"][2],
              r["iters"], r["vtk"][0], r["vtk"][1], r["vtk"][2], r["ev_vtk"][0], r["ev_vtk"][1],
              r["ev_vtk"][2], r["vtk"][0] / r["ours2"][0], r["vtk"][2] / r["ours1"][2]))
sys.exit(0 if all(r["ok"] for r in rows) else 1)
