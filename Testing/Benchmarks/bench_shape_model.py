"""Benchmark of the shape-model filters (not a CTest test):

1. RegisterShapeModel, rank 100, reference = a real radius (manske ControlSample1) decimated
   to ~3k vertices, target = the same bone deformed by a random smooth field (goal: < 2 s);
2. BuildShapeModel from 18 such synthetic bones (random smooth deformations and small rigid
   motions of the one bone, ~3k vertices each; goal: < 60 s).

Run: cmake --build <build> --target bench_shape_model   (or pvpython this file [repeats]).
Prints a Markdown section for Testing/Benchmarks/RESULTS.md."""

import os
import sys
import time

import numpy as np

import ligament_modeling as lm

lm.load_plugin()
from bench_common import machine, smooth_field, update_times, with_points  # noqa: E402
from ligament_testing import producer  # noqa: E402
from paraview import simple  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet, vtkPolyData  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader  # noqa: E402
from vtkmodules.vtkFiltersCore import (vtkCleanPolyData, vtkQuadricClustering,  # noqa: E402
                                       vtkTriangleFilter)

REPEATS = int(sys.argv[1]) if len(sys.argv) > 1 else 3
DATA = os.path.join(os.environ.get("LIGAMENT_BONE_DATA",
                                   os.path.join(lm.project_root(), "Data", "bones")), "manske")


def bone_3k():
    r = vtkXMLPolyDataReader()
    r.SetFileName(os.path.join(DATA, "ControlSample1_R_Radius_Mesh.vtp"))
    r.Update()
    t = vtkTriangleFilter()
    t.SetInputData(r.GetOutput())
    t.Update()
    q = vtkQuadricClustering()
    q.AutoAdjustNumberOfDivisionsOff()
    q.SetNumberOfDivisions(30, 30, 30)
    q.SetInputData(t.GetOutput())
    q.Update()
    c = vtkCleanPolyData()
    c.SetInputData(q.GetOutput())
    c.Update()
    out = vtkPolyData()
    out.DeepCopy(c.GetOutput())
    out.GetPointData().Initialize()
    out.GetCellData().Initialize()
    return out


def rotation(rng, max_angle):
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    a = rng.uniform(-max_angle, max_angle)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(a) * k + (1 - np.cos(a)) * k @ k




def field(data, name):
    return vtk_to_numpy(data.GetFieldData().GetArray(name)).astype(float)




def load():
    return " ".join("%.2f" % x for x in os.getloadavg())


def main():
    rng = np.random.default_rng(2026)
    bone = bone_3k()
    pts = vtk_to_numpy(bone.GetPoints().GetData()).astype(float)
    n = len(pts)
    print("bone: %d vertices, %d triangles" % (n, bone.GetNumberOfCells()))
    load_before = load()

    # 1. registration, rank 100
    target = with_points(bone, pts + smooth_field(pts, rng))
    reg = simple.RegisterShapeModel(Reference=producer(bone), Target=producer(target), Rank=100)
    algo = reg.GetClientSideObject()
    runs = update_times(algo, REPEATS)
    out = algo.GetOutput()
    reg_row = (min(runs), float(np.median(runs)), field(out, "LowRankSeconds")[0],
               field(out, "FittingSeconds")[0], field(out, "MeanDistance")[0],
               field(out, "RMSDistance")[0], int(field(out, "Evaluations")[0]))
    lm.update(reg, "RegisterShapeModel")
    print("register: min %.3f s (median %.3f): low-rank %.3f s + fitting %.3f s; mean %.4f mm, "
          "RMS %.4f mm, %d evaluations" % reg_row)

    # 2. building from 18 synthetic bones
    mb = vtkMultiBlockDataSet()
    for i in range(18):
        p = pts + smooth_field(pts, rng) if i else pts.copy()
        if i:
            c = p.mean(axis=0)
            p = (p - c) @ rotation(rng, 0.1).T + c + rng.normal(0, 2.0, 3)
        mb.SetBlock(i, with_points(bone, p))
    build = simple.BuildShapeModel(Shapes=producer(mb), Rank=100)
    balgo = build.GetClientSideObject()
    t0 = time.perf_counter()
    balgo.Update()
    build_time = time.perf_counter() - t0
    model = balgo.GetOutput()
    lm.update(build, "BuildShapeModel")
    regd = field(model, "RegistrationMeanDistance")
    var = field(model, "Variance")
    print("build: %.2f s; %d modes; registration mean distance: mean %.4f, max %.4f mm" % (
        build_time, len(var), regd[1:].mean(), regd.max()))
    load_after = load()

    print()
    print("### Run %s UTC (load average before %s, after %s)" % (
        time.strftime("%Y-%m-%d %H:%M", time.gmtime()), load_before, load_after))
    print()
    print("| Case | Vertices | Time [s] | Goal | Details |")
    print("|---|---|---|---|---|")
    print("| RegisterShapeModel, rank 100, min of %d (median) | %d | %.3f (%.3f) | < 2 s | "
          "low-rank %.3f s + fitting %.3f s; mean distance %.4f mm, RMS %.4f mm; %d evaluations |"
          % ((REPEATS, n) + reg_row))
    print("| BuildShapeModel, 18 bones, rank 100, 1 run | %d each | %.2f | < 60 s | %d modes; "
          "registration mean distance mean %.4f mm, max %.4f mm |" % (
              n, build_time, len(var), regd[1:].mean(), regd.max()))
    print()
    print("Machine: %s." % machine())


main()
