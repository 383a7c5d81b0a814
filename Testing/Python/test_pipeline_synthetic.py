"""The patient pipeline end to end on SYNTHETIC bones (ligament_modeling.demo_bones): a training
folder of 5 right forearms plus 5 mirrored (left) radii, an atlas built with
ligament_build_atlas.py (radius left/right, ulna right, ulna left served mirrored), then a
held-out subject modelled with ligament_model_patient.py (rigidly moved) and through the API
(mirrored: a left arm). Asserts the transferred landmarks against the generator's known crest
points, every output file read back, tetrahedra and FE files for all five IOM ligaments, the
exit codes. Run by CTest under pvpython."""

import contextlib
import csv
import io
import json
import os
import sys
import tempfile

import numpy as np

from ligament_modeling import demo_bones, pipeline
from ligament_modeling import landmarks as lmio
from ligament_testing import check, read_xml as read, run_main, setup
from pipeline_testing import (DEFINITION, FAST_ATLAS, TOOLS, leftovers, read_csv_landmarks,
                              run_tool, truth_landmarks, write_patient, write_training)

sys.path.insert(0, TOOLS)
import ligament_build_atlas  # noqa: E402
import ligament_model_patient  # noqa: E402

# Landmark error bound (mm). A transferred landmark is moved to the nearest patient vertex,
# while the truth is the exact crest point, which lies on an edge of the crest vertex column:
# with ~2 mm edges along the bone even a perfect fit is up to ~1 mm off (measured: max 0.91,
# mean 0.35 mm). The bound allows that vertex offset plus 0.5 mm of fitting error; the mean
# bound is twice the measured mean.
MAX_ERROR_MM = 1.5
MEAN_ERROR_MM = 0.75


def rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def landmark_errors(folder, truth):
    got = read_csv_landmarks(os.path.join(folder, "landmarks.csv"))
    check(sorted(got) == sorted(truth), "landmarks %s vs %s" % (sorted(got), sorted(truth)))
    err = {k: float(np.linalg.norm(got[k][0] - truth[k])) for k in truth}
    print("landmark errors (mm): %s; mean %.2f, max %.2f" % (
        {k: round(v, 2) for k, v in err.items()}, np.mean(list(err.values())), max(err.values())))
    check(max(err.values()) < MAX_ERROR_MM and np.mean(list(err.values())) < MEAN_ERROR_MM,
          "landmark errors %s" % err)
    check(all(0 < got[k][2] < 5 for k in got), "posterior sd in (0, 5) mm: %s"
          % {k: got[k][2] for k in got})
    check(all(got[k][1] == ("radius" if k.endswith("_R") else "ulna") for k in got), "bones")
    mrk = lmio.read_landmarks(os.path.join(folder, "landmarks.mrk.json"))
    check(all(np.allclose(mrk[k], got[k][0], atol=1e-5) for k in got), "mrk.json = csv")
    return err


def check_outputs(folder, ligaments, tets=True):
    names = set(os.listdir(folder))
    for f in ("landmarks.csv", "landmarks.mrk.json", "metrics.csv", "metrics.md", "run.json"):
        check(f in names, "%s missing in %s" % (f, folder))
    run = json.load(open(os.path.join(folder, "run.json")))
    check(run["status"] == "ok" and not run["failed"], "run.json status %s" % run["status"])
    check(sorted(run["ligaments"]) == sorted(ligaments), "run.json ligaments")
    for t in ("read", "checks", "transfer", "ligaments", "total"):
        check(t in run["timings_s"], "timing %s" % t)
    for lig in ligaments:
        sheet = read(os.path.join(folder, "%s_sheet.vtp" % lig))
        solid = read(os.path.join(folder, "%s_solid.vtp" % lig))
        check(solid.GetNumberOfPoints() == 2 * sheet.GetNumberOfPoints(), "%s solid" % lig)
        if tets:
            grid = read(os.path.join(folder, "%s_tets.vtu" % lig))
            check(grid.GetNumberOfCells() > 0, "%s: no tetrahedra" % lig)
            for ext, word in ((".feb", "febio_spec"), (".inp", "*NODE")):
                text = open(os.path.join(folder, lig + ext)).read()
                check(word in text, "%s%s lacks %s" % (lig, ext, word))
        else:
            check("%s_tets.vtu" % lig not in names, "tets written with tetrahedralize off")
    check(not [n for n in names if n.startswith(".")], "hidden files left: %s" % names)


def main():
    setup()
    tmp = tempfile.mkdtemp(prefix="pipeline_synth_")
    cohort = demo_bones.make_cohort(6, seed=11)
    training = write_training(os.path.join(tmp, "training"), cohort[:5], left_bones=("radius",))
    held = cohort[5]
    atlas_dir = os.path.join(tmp, "atlas")

    for tool, words in ((ligament_build_atlas, ("--training", "Exit status")),
                        (ligament_model_patient, ("--patients", "--bone", "Exit status"))):
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            rc = tool.main(["--help"])
        check(rc == 0 and all(w in buf.getvalue() for w in words), "%s --help" % tool.__name__)

    rc, out, err = run_tool("ligament_build_atlas.py",
                            ["--training", training, "--output", atlas_dir] + FAST_ATLAS)
    check(rc == 0 and "[atlas] finished" in out, "build_atlas failed: %s" % err)
    check("right radius: 5 shapes" in out, "progress lines")
    atlas = pipeline.load_atlas(atlas_dir)
    check(atlas.bones == ["radius", "ulna"], "atlas bones %s" % atlas.bones)
    for bone, side, mirror in (("radius", "left", False), ("radius", "right", False),
                               ("ulna", "right", False), ("ulna", "left", True)):
        path, m = atlas.model_path(bone, side)
        check(m == mirror and os.path.isfile(path), "%s %s model %s mirror %s" % (side, bone, path, m))
        check(sorted(atlas.labels(bone, side)) == sorted(
            l for l, b, _ in DEFINITION.landmark_specs() if b == bone), "%s labels" % bone)
    man = atlas.manifest
    check(man["units"] == "mm" and man["models"]["radius"]["right"]["subjects"] ==
          [fa.subject for fa in cohort[:5]], "atlas.json subjects")
    check(man["models"]["ulna"]["left"]["mirror_of"] == "right", "atlas.json mirror_of")
    check(man["models"]["radius"]["right"]["modes"] == 4, "5 shapes -> 4 modes")
    check(os.path.isfile(atlas.definition), "definition copied")

    # A held-out right forearm, rigidly moved, through the command line.
    R, t = rotation((0.3, 1.0, -0.4), 0.9), np.array([30.0, -50.0, 120.0])
    move = lambda p: p @ R.T + t  # noqa: E731
    bones = write_patient(os.path.join(tmp, "patients"), held, "p01", transform=move)
    out_dir = os.path.join(tmp, "out", "p01")
    rc, out, err = run_tool("ligament_model_patient.py",
                            ["--atlas", atlas_dir, "--bone", "radius=" + bones["radius"],
                             "--bone", "ulna=" + bones["ulna"], "--side", "right",
                             "--output", out_dir])
    check(rc == 0 and "[patient] finished" in out, "model_patient failed (%d): %s" % (rc, err))
    check("side check radius" in out and "CB: sheet" in out, "progress lines")
    check_outputs(out_dir, DEFINITION.names())
    truth = {}
    for bone in ("radius", "ulna"):
        truth.update(truth_landmarks(held, bone, transform=move))
    landmark_errors(out_dir, truth)
    check(leftovers(os.path.join(tmp, "out")) == [], "partial files left")

    # The cohort runner in this process (one rank): the subject just modelled is complete and
    # skipped; cohort.csv / cohort.md say so.
    summary = pipeline.model_cohort(atlas, os.path.join(tmp, "patients"), os.path.join(tmp, "out"),
                                    side="right")
    check(summary["skipped"] == 1 and summary["failed"] == 0 and summary["ok"] == 0,
          "cohort summary %s" % summary)
    with open(os.path.join(tmp, "out", "cohort.csv")) as f:
        rows = list(csv.DictReader(f))
    check([(r["subject"], r["status"]) for r in rows] == [("p01", "skipped")], "cohort.csv %s" % rows)

    # The same subject as a left arm (mirrored), through the API: the left radius model and
    # the right ulna model mirrored.
    left = write_patient(os.path.join(tmp, "patients_left"), held, "p01", mirror=True)
    res = pipeline.model_patient(atlas, left, "left", os.path.join(tmp, "out", "p01_left"),
                                 ligaments=["CB", "DOB"], tetrahedralize=False)
    check(res["status"] == "ok" and res["fits"]["ulna"]["mirror"] and
          not res["fits"]["radius"]["mirror"], "left run: %s" % res["fits"])
    check_outputs(res["output"], ["CB", "DOB"], tets=False)
    truth = {}
    for bone in ("radius", "ulna"):
        truth.update(truth_landmarks(held, bone, mirror=True))
    landmark_errors(res["output"], truth)


run_main(main)
