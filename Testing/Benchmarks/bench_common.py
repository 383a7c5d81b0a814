"""Helpers shared by the benchmark scripts: the real manske meshes, clustering to a target
resolution, and a one-line description of the machine for RESULTS.md."""

import os
import platform
import subprocess

from vtkmodules.vtkFiltersCore import vtkQuadricClustering, vtkTriangleFilter
from vtkmodules.vtkIOLegacy import vtkPolyDataReader

MANSKE = os.path.join(os.environ.get("LIGAMENT_SHARED_DATA", ""), "forearm", "manske")


def read_manske(name):
    """A manske CT bone (legacy .vtk, mm), triangulated."""
    r = vtkPolyDataReader()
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
