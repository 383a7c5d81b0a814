"""Benchmark: LigamentSheet + ExtrudeLigament + TetrahedralizeLigament for one central band
(CB, 10 x 12 samples, 1.3 mm, radius-edge ratio 1.5), the time a user waits per ligament.
Goal: under 0.5 s on this machine.

Cases: two analytic cylinders (19k vertices a bone), the openforge radius/ulna (x50, Loop
subdivision x3, about 20k vertices) and, when present, the project's demo bones (Data/demo).
Each case is timed as the bare vtkAlgorithm updates (the three filters in one pipeline,
Modified() on the sheet so all three run), minimum and median of the repeats; bone loading
and preparation are outside the timing.

Run:  cmake --build <build> --target bench_ligament_chain
or:   LIGAMENT_PLUGIN=<build>/lib/paraview-5.11/plugins/LigamentModeling/LigamentModeling.so \\
      LIGAMENT_BONE_DATA=<src>/Data/bones PYTHONPATH=<src>/Python:<src>/Testing/Python \\
      pvpython --force-offscreen-rendering Testing/Benchmarks/bench_ligament_chain.py [repeats]
"""

import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import ligament_modeling as lm  # noqa: E402
from ligament_testing import (cylinder, facing_landmarks, landmarks, polydata,  # noqa: E402
                              producer, read_bone, setup)

REPEATS = int(sys.argv[1]) if len(sys.argv) > 1 else 7


def time_chain(simple, name, bone_a, bone_b, lms, labels):
    pa, pb, pl = producer(bone_a), producer(bone_b), producer(landmarks(lms))
    sheet = simple.LigamentSheet(BoneA=pa, BoneB=pb, Landmarks=pl, LigamentName="CB",
                                 BoneALandmark1=labels[0], BoneALandmark2=labels[1],
                                 BoneBLandmark1=labels[2], BoneBLandmark2=labels[3])
    solid = simple.ExtrudeLigament(Input=sheet, Thickness=1.3)
    tets = simple.TetrahedralizeLigament(Input=solid, MaxRadiusEdgeRatio=1.5)
    lm.update(tets)  # warm-up and error check
    algos = [p.GetClientSideObject() for p in (sheet, solid, tets)]
    times = {"total": []}
    for _ in range(REPEATS):
        algos[0].Modified()
        t0 = time.perf_counter()
        algos[2].Update()
        times["total"].append(time.perf_counter() - t0)
    # Per filter: each re-run alone (its inputs are up to date).
    for label, algo in zip(("sheet", "extrude", "tetgen"), algos):
        times[label] = []
        for _ in range(REPEATS):
            algo.Modified()
            t0 = time.perf_counter()
            algo.Update()
            times[label].append(time.perf_counter() - t0)
    out = algos[2].GetOutputDataObject(0)
    row = "| %s | %d / %d | %s | %d | %s |" % (
        name, bone_a.GetNumberOfPoints(), bone_b.GetNumberOfPoints(),
        " | ".join("%.4f (%.4f)" % (min(times[k]), float(np.median(times[k])))
                   for k in ("sheet", "extrude", "tetgen", "total")),
        out.GetNumberOfCells(), "yes" if min(times["total"]) < 0.5 else "NO")
    print(row, flush=True)
    return min(times["total"])


def main():
    simple = setup()
    print("| case | bone vertices A / B | LigamentSheet [s] | ExtrudeLigament [s] | "
          "TetrahedralizeLigament [s] | chain [s] | tets | under 0.5 s |")
    print("|---|---|---|---|---|---|---|---|")
    worst = 0.0
    a = polydata(*cylinder(0, 8.0, 100, 96, 200))
    b = polydata(*cylinder(30, 7.0, 100, 96, 200, np.pi))
    lms = {"P_R": (8, 0, 55), "D_R": (8, 0, 45), "P_U": (23, 0, 55), "D_U": (23, 0, 45)}
    worst = max(worst, time_chain(simple, "two cylinders", a, b, lms, ("P_R", "D_R", "P_U", "D_U")))
    if os.path.isdir(os.environ.get("LIGAMENT_BONE_DATA", "")):
        ra = read_bone("openforge/left_radius.stl", 50, 3)
        ul = read_bone("openforge/left_ulna.stl", 50, 3)
        lms, _ = facing_landmarks(ra, ul, {"P": 0.55, "D": 0.45}, "R_", "U_")
        worst = max(worst, time_chain(simple, "openforge x50, Loop x3", ra, ul, lms,
                                      ("R_P", "R_D", "U_P", "U_D")))
    demo = os.path.join(lm.project_root(), "Data", "demo")
    if os.path.isdir(demo):
        from paraview import servermanager as sm
        read = lambda n: sm.Fetch(simple.XMLPolyDataReader(FileName=[os.path.join(demo, n)]))
        ra, ul, pts = read("demo01_radius.vtp"), read("demo01_ulna.vtp"), read("demo01_landmarks.vtp")
        labels = pts.GetPointData().GetAbstractArray("Label")
        lms = {labels.GetValue(i): pts.GetPoint(i) for i in range(pts.GetNumberOfPoints())}
        worst = max(worst, time_chain(simple, "demo01 (synthetic), CB", ra, ul, lms,
                                      ("CBP_R", "CBD_R", "CBP_U", "CBD_U")))
    print("\nslowest chain %.4f s (goal < 0.5 s): %s" % (worst, "met" if worst < 0.5 else "NOT met"))


main()
