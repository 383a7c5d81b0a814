"""Helpers shared by the benchmark scripts: the real manske meshes, clustering to a target
resolution, and a one-line description of the machine for RESULTS.md."""

import os
import platform
import subprocess

import numpy as np

from vtkmodules.vtkFiltersCore import vtkQuadricClustering, vtkTriangleFilter
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

from ligament_testing import affine, rotation, with_points  # noqa: F401 (used by the benchmarks)

MANSKE = os.path.join(os.environ.get("LIGAMENT_BONE_DATA", ""), "manske")


def read_manske(name):
    """A manske CT bone (Data/bones/manske, .vtp, mm), triangulated."""
    r = vtkXMLPolyDataReader()
    r.SetFileName(os.path.join(MANSKE, name))
    r.Update()
    t = vtkTriangleFilter()
    t.SetInputData(r.GetOutput())
    t.Update()
    return t.GetOutput()


def decimated(data, divisions):
    """vtkQuadricClustering with divisions^3 bins (30 gives about 3k vertices on a radius)."""
    q = vtkQuadricClustering()
    q.AutoAdjustNumberOfDivisionsOff()
    q.SetNumberOfDivisions(divisions, divisions, divisions)
    q.SetInputData(data)
    q.Update()
    return q.GetOutput()


CPU = []   # user + system CPU seconds of each command timed by timed() (children included)


def timed(cmd, env=None, ok=(0,)):
    """Wall time and stdout of a command run as a child process (the environment without
    pvpython's MPI singleton variables, plus env); its CPU time (user + system) is appended to
    CPU: on a machine loaded by other work the CPU time is what the run itself costs. An exit
    status not in `ok` stops the benchmark with the command's output."""
    import resource
    import sys
    import time
    from ligament_modeling.pipeline import child_environment
    full = child_environment()
    full.update(env or {})
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, env=full)
    dt = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    CPU.append((r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime))
    if p.returncode not in ok:
        sys.stdout.write(p.stdout + p.stderr)
        raise SystemExit("benchmark command failed (%d): %s" % (p.returncode, " ".join(cmd)))
    return dt, p.stdout


def machine():
    """CPU model, logical CPUs, OS, Python, ParaView and the load average."""
    from paraview import simple
    cpu = platform.processor() or "?"
    try:
        for line in subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines():
            if line.startswith("Model name:"):
                cpu = line.split(":", 1)[1].strip()
    except OSError:
        pass
    v = simple.GetParaViewVersion()
    return "%s, %d logical CPUs, %s %s, Python %s, ParaView %d.%d, load average %s" % (
        cpu, os.cpu_count(), platform.system(), platform.release(), platform.python_version(),
        v.major, v.minor, " ".join("%.2f" % x for x in os.getloadavg()))


# --- numpy <-> VTK and small geometry helpers shared by the benchmark scripts ---------------

def pts(data):
    """The points of a vtkPolyData as an (N, 3) float64 array."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    return vtk_to_numpy(data.GetPoints().GetData()).astype(np.float64)


def tris(data):
    """The triangles of an all-triangle vtkPolyData as an (M, 3) int array."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    return vtk_to_numpy(data.GetPolys().GetConnectivityArray()).reshape(-1, 3).astype(np.int64)


def fast_polydata(points, triangles):
    """vtkPolyData from numpy points and triangles without a Python loop (1M-vertex meshes)."""
    from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    pd = vtkPolyData()
    p = vtkPoints()
    p.SetData(numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float64), deep=True))
    pd.SetPoints(p)
    t = np.ascontiguousarray(triangles, dtype=np.int64)
    cells = vtkCellArray()
    cells.SetData(numpy_to_vtkIdTypeArray(np.arange(0, 3 * len(t) + 1, 3, dtype=np.int64), deep=True),
                  numpy_to_vtkIdTypeArray(t.ravel(), deep=True))
    pd.SetPolys(cells)
    return pd


def transformed(data, A):
    """`data` moved by the 4x4 affine A."""
    return with_points(data, pts(data) @ A[:3, :3].T + A[:3, 3])


def smooth_field(points, rng, centres=12, sigma=30.0, amplitude=2.0):
    """Sum of Gaussian bumps with random 3D weights: a smooth displacement field (mm)."""
    c = points[rng.choice(len(points), centres, replace=False)]
    w = rng.normal(0.0, amplitude, (centres, 3))
    out = np.zeros_like(points)
    for k in range(centres):  # one bump at a time: no (N, centres, 3) temporary at 1M vertices
        out += np.exp(-((points - c[k]) ** 2).sum(axis=1) / sigma ** 2)[:, None] * w[k]
    return out


def subdivided(data, max_edge):
    """vtkAdaptiveSubdivisionFilter to a maximum edge length (mm): a finer copy of the surface."""
    from vtkmodules.vtkFiltersModeling import vtkAdaptiveSubdivisionFilter
    a = vtkAdaptiveSubdivisionFilter()
    a.SetMaximumEdgeLength(max_edge)
    a.SetMaximumNumberOfPasses(20)
    a.SetInputData(data)
    a.Update()
    return a.GetOutput()


def write_ply(data, path):
    """Binary little-endian PLY with double coordinates (exact) and int triangles, for the C++
    benchmark executable (CGAL reads it as a polygon soup)."""
    p, t = pts(data), tris(data)
    faces = np.zeros(len(t), dtype=[("n", "u1"), ("i", "<i4", (3,))])
    faces["n"] = 3
    faces["i"] = t
    with open(path, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty double x\n"
                 "property double y\nproperty double z\nelement face %d\n"
                 "property list uchar int vertex_indices\nend_header\n" % (len(p), len(t))).encode())
        f.write(np.ascontiguousarray(p, dtype="<f8").tobytes())
        f.write(faces.tobytes())


def rerun(algorithm):
    """A function that runs the vtkAlgorithm itself again (Modified(); Update()): how the
    benchmarks time each method, ours (a proxy's client-side object) and the VTK peers alike."""
    def run():
        algorithm.Modified()
        algorithm.Update()
    return run


def update_times(algorithm, repeats):
    """Wall times (s) of `repeats` updates of the vtkAlgorithm, each after Modified() (outside
    the timing)."""
    import time
    times = []
    for _ in range(repeats):
        algorithm.Modified()
        t0 = time.perf_counter()
        algorithm.Update()
        times.append(time.perf_counter() - t0)
    return times


def vtk_hausdorff(a, b, point_to_cell=False):
    """VTK's vtkHausdorffDistancePointSetFilter on the meshes a and b: point to point, or
    point to cell (vtkCellLocator)."""
    from vtkmodules.vtkFiltersModeling import vtkHausdorffDistancePointSetFilter
    h = vtkHausdorffDistancePointSetFilter()
    h.SetInputData(0, a)
    h.SetInputData(1, b)
    h.SetTargetDistanceMethod(1 if point_to_cell else 0)
    return h


def vtk_icp(source, target):
    """VTK's vtkIterativeClosestPointTransform set up as in ../shared/reference/platform-notes.md:
    rigid body, 100 iterations, 3000 landmarks, StartByMatchingCentroids on, mean-distance check
    off (so always 100 iterations), RMS mean distance."""
    from vtkmodules.vtkCommonDataModel import vtkIterativeClosestPointTransform
    icp = vtkIterativeClosestPointTransform()
    icp.SetSource(source)
    icp.SetTarget(target)
    icp.GetLandmarkTransform().SetModeToRigidBody()
    icp.SetMaximumNumberOfIterations(100)
    icp.SetMaximumNumberOfLandmarks(3000)
    icp.StartByMatchingCentroidsOn()
    icp.CheckMeanDistanceOff()
    icp.SetMeanDistanceModeToRMS()
    return icp
