"""Benchmark (not a CTest test): registration that follows length (issue 13).

Cases: each of the four real geometries (realbones.SOURCES: arm_r, r, lv, openforge), radius
and ulna, the IOM landmarks placed on the undeformed crest (PlaceLandmarksByPercentage), targets
= the same bone deformed by ligament_modeling.deformation with the length scaled by 0.9 and
1.1 about the distal end (bows, torsion, pronation, cross-section scaling and bumps drawn from
deformation.sample, seeds below), `SEEDS` draws per length; truth = the landmarks carried
through the same map. The reference (model) is the undeformed bone with its landmarks:
TransferLandmarks with a plain reference surface + ModelLandmarks (default: EstimateScale
Automatic = on), and RegisterShapeModel (default: EstimatePose, EstimateScale on); "before" =
EstimateScale off (TransferLandmarks) and EstimatePose/EstimateScale off (RegisterShapeModel),
the behaviour before issue 13. Landmark error = |transferred landmark - truth| (mm); best
possible = truth to the nearest target vertex. Goal: mean <= 1 mm, 95th percentile <= 2.5 mm.

Run: cmake --build <build> --target bench_registration_length
     (or pvpython this file [draws per length, default 2]).
Prints a Markdown section for Testing/Benchmarks/RESULTS.md."""

import sys
import time

import numpy as np

import ligament_modeling as lm

lm.load_plugin()
from bench_common import machine  # noqa: E402
from ligament_modeling import realbones  # noqa: E402
from ligament_modeling import registration_cases as rc  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

SEEDS = int(sys.argv[1]) if len(sys.argv) > 1 else 2
SCALES = (0.9, 1.1)
METHODS = [
    ("TransferLandmarks (default: scale estimated)", "TransferLandmarks", {}),
    ("TransferLandmarks, EstimateScale off (before)", "TransferLandmarks", {"EstimateScale": 0}),
    ("RegisterShapeModel (default: pose + scale)", "RegisterShapeModel", {}),
    ("RegisterShapeModel, no pose/scale (before)", "RegisterShapeModel",
     {"EstimatePose": 0, "EstimateScale": 0}),
]


def main():
    print("machine: " + machine())
    t_start = time.time()
    cases = []
    for k, name in enumerate(realbones.SOURCES):
        ref = rc.reference_pair(name)
        for bone in ("radius", "ulna"):
            for j, scale in enumerate(SCALES):
                for s in range(SEEDS):
                    cases.append(rc.deformed_case(ref, bone, scale, seed=1000 + 100 * k + 10 * j + s))
    results = {m[0]: [] for m in METHODS}
    rows = []
    for c in cases:
        row = [c["pair"], c["bone"], "%.1f" % c["length_scale"], str(c["seed"]),
               "%.3f" % np.mean(np.linalg.norm(
                   c["target_points"] - vtk_to_numpy(c["reference"].GetPoints().GetData()), axis=1))]
        for what, method, props in METHODS:
            r = rc.register(c, method, **props)
            results[what].append(r)
            row.append("%.2f / %.2f (s %.3f, %.2f s)" % (np.mean(r["errors"]), np.max(r["errors"]),
                                                       r["scale"], r["seconds"]))
        row.insert(5, "%.2f" % np.mean(results[METHODS[0][0]][-1]["best"]))
        rows.append(row)
        print(" | ".join(row), flush=True)
    total = time.time() - t_start
    print()
    print("### Run %s (%d cases, %d landmarks each method; %.0f s in all; %s)" % (
        time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), len(cases),
        rc.summary(results[METHODS[0][0]])["n"], total, machine()))
    print()
    print("| Method | mean [mm] | p95 [mm] | max [mm] | goal | time per case [s] (median) |")
    print("|---|---|---|---|---|---|")
    b = rc.summary(results[METHODS[0][0]], "best")
    print("| best possible (truth to the nearest target vertex) | %.3f | %.3f | %.3f | | |" % (
        b["mean"], b["p95"], b["max"]))
    for what, method, _ in METHODS:
        s = rc.summary(results[what])
        ok = s["mean"] <= 1.0 and s["p95"] <= 2.5
        print("| %s | %.3f | %.3f | %.3f | %s | %.2f |" % (
            what, s["mean"], s["p95"], s["max"], "met" if ok else "not met",
            float(np.median([r["seconds"] for r in results[what]]))))
        if method == "TransferLandmarks" and "default" in what:
            f = rc.summary(results[what], "fitted_errors")
            print("| %s, fitted position before the snap to a vertex | %.3f | %.3f | %.3f | | |" % (
                what.split(" (")[0], f["mean"], f["p95"], f["max"]))
    print()
    print("Per case (pair, bone, length, seed, mean vertex displacement [mm], best possible "
          "mean [mm], then per method: mean / max landmark error [mm] (fitted scale, time)):")
    print()
    print("| pair | bone | length | seed | displacement | best | " +
          " | ".join(m[0] for m in METHODS) + " |")
    print("|" + "---|" * (6 + len(METHODS)))
    for row in rows:
        print("| " + " | ".join(row) + " |")


main()
