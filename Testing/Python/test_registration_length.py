"""Registration that follows length (issue 13): a real bone registered onto copies of itself
made 10 % shorter or longer (ligament_modeling.deformation: length about the distal end, with
bows, torsion, pronation, cross-section scaling and bumps drawn from the documented family),
the IOM landmarks placed on the undeformed crest (PlaceLandmarksByPercentage) carried through
the same map as the truth. The reference is the undeformed bone with its landmarks:
TransferLandmarks with a plain reference surface + ModelLandmarks (a Gaussian process on it),
and RegisterShapeModel. Goal (asserted): landmark error mean <= 1 mm, 95th percentile <= 2.5 mm
with the scale estimated (the defaults); without it (EstimateScale off, the behaviour before)
the landmarks slide along the shaft. More cases and timings: Testing/Benchmarks/
bench_registration_length.py (RESULTS.md).

Run by CTest under pvpython (LIGAMENT_PLUGIN, PYTHONPATH set)."""

import numpy as np

from ligament_testing import check, run_main, setup

from ligament_modeling import registration_cases as rc

simple = setup()

PAIRS = ("arm_r", "openforge")
SCALES = (0.9, 1.1)


def line(what, s):
    return "%-44s mean %.3f mm, p95 %.3f mm, max %.3f mm (%d landmarks)" % (
        what, s["mean"], s["p95"], s["max"], s["n"])


def main():
    cases = []
    for k, name in enumerate(PAIRS):
        ref = rc.reference_pair(name)
        for bone in ("radius", "ulna"):
            for j, scale in enumerate(SCALES):
                cases.append(rc.deformed_case(ref, bone, scale, seed=100 + 10 * k + j))
    runs = {
        "TransferLandmarks (scale estimated)": ("TransferLandmarks", {}),
        "TransferLandmarks, EstimateScale off": ("TransferLandmarks", {"EstimateScale": 0}),
        "RegisterShapeModel (pose + scale)": ("RegisterShapeModel", {}),
        "RegisterShapeModel, no pose/scale": ("RegisterShapeModel", {"EstimatePose": 0,
                                                                     "EstimateScale": 0}),
    }
    results = {k: [] for k in runs}
    for c in cases:
        for what, (method, props) in runs.items():
            r = rc.register(c, method, **props)
            results[what].append(r)
        a = results["TransferLandmarks (scale estimated)"][-1]
        b = results["TransferLandmarks, EstimateScale off"][-1]
        print("%-9s %-6s x%.1f: TransferLandmarks scale %.4f, mean %.3f mm (fitted %.3f, best "
              "%.3f); without scale mean %.3f mm, max %.3f mm; RegisterShapeModel scale %.4f "
              "mean %.3f mm" % (
                  c["pair"], c["bone"], c["length_scale"], a["scale"], np.mean(a["errors"]),
                  np.mean(a["fitted_errors"]), np.mean(a["best"]), np.mean(b["errors"]),
                  np.max(b["errors"]), results["RegisterShapeModel (pose + scale)"][-1]["scale"],
                  np.mean(results["RegisterShapeModel (pose + scale)"][-1]["errors"])))
    best = rc.summary(results["TransferLandmarks (scale estimated)"], "best")
    print(line("best possible (nearest target vertex)", best))
    for what in runs:
        print(line(what, rc.summary(results[what])))
    for what in ("TransferLandmarks (scale estimated)", "RegisterShapeModel (pose + scale)"):
        s = rc.summary(results[what])
        check(s["mean"] <= 1.0 and s["p95"] <= 2.5,
              "%s: landmark error mean %.3f mm (goal <= 1), p95 %.3f mm (goal <= 2.5)"
              % (what, s["mean"], s["p95"]))
    # The scale follows the length (the target is 0.9 or 1.1 times as long; its cross-section
    # is scaled by its own factor, so the best uniform scale lies between the two).
    for what in ("TransferLandmarks (scale estimated)", "RegisterShapeModel (pose + scale)"):
        for r, c in zip(results[what], cases):
            part = (r["scale"] - 1.0) / (c["length_scale"] - 1.0)
            check(0.5 < part < 1.2, "%s, %s %s x%.1f: Scale %.4f" % (
                what, c["pair"], c["bone"], c["length_scale"], r["scale"]))
    # Without the scale the landmarks slide along the shaft.
    for what in ("TransferLandmarks, EstimateScale off", "RegisterShapeModel, no pose/scale"):
        s = rc.summary(results[what])
        check(s["p95"] > 2.5, "%s: p95 %.3f mm (the scale-free fit was expected to slide)"
              % (what, s["p95"]))


run_main(main)
