"""`ligament_model_patient.py --prepare` on a raw real pair: the OpenSim lv radius and ulna of
Data/bones (.vtp in metres, in the OpenSim model's frame, coarse and not manifold), with an
atlas built here by ligament_build_atlas.py from the left subjects of the demo cohort
(Data/demo/cohort/training, real bones deformed, in the cohort's anatomical frame; the lv pair
is one of the cohort's four source pairs, so its deformed copies are among the training
shapes: this test checks the raw-bone path end to end, not how the atlas generalises).

Checked:
- exit status 0 or 1 (1: some ligament failed, which the tool reports), never 2;
- OUTPUT/prepared/radius.vtp and ulna.vtp: inline binary VTK XML, PrepareBone's field data
  (BoneType radius / ulna, Side left from --side, Units m x1000, LengthAxis), closed, the same
  vertices as the PrepareBone filter on the raw file directly (BoneType, Side left);
- run.json names the raw files as inputs, the prepared ones, the PrepareBone options and a
  prepare time; landmarks.csv holds every landmark of the definition, on the prepared bones
  (in mm: within 1 mm of their surface);
- the ligaments: every one with status ok has its sheet, solid, tetrahedra, .feb and .inp,
  every failed one a message in run.json; the number built is printed (not fixed here), at
  least one; the refined bones are written;
- the cohort runner with --prepare (a folder of raw files, --no-tets, one ligament) writes
  <subject>/prepared/<bone>.vtp too;
- bad input, exit 2 with the message: --prepare without a side (raw files carry no field data
  Side), a --prepare-* option without --prepare;
- no partial or temporary file left. Run by CTest under pvpython."""

import glob
import json
import os
import shutil
import tempfile

import numpy as np

import ligament_modeling as lm
from ligament_modeling.definition import load_definition
from ligament_testing import (BONE_DATA, check, points_of, read_xml, run_main, setup,
                              surface_distance, triangles_of)
from pipeline_testing import FAST_ATLAS, leftovers, read_csv_landmarks, run_tool

COHORT = os.path.join(lm.project_root(), "Data", "demo", "cohort", "training")
RAW = {"radius": os.path.join(BONE_DATA, "opensim", "radius_lv.vtp"),
       "ulna": os.path.join(BONE_DATA, "opensim", "ulna_lv.vtp")}
TYPES = {"radius": 0, "ulna": 1}


def field(data, name):
    a = data.GetFieldData().GetAbstractArray(name)
    check(a is not None, "field data %s missing" % name)
    return a.GetValue(0) if a.IsA("vtkStringArray") else a.GetTuple(0)


def left_training(folder):
    """The left subjects of the demo cohort's training set (links): 8 radii, 8 ulnae."""
    os.makedirs(folder)
    names = sorted(n for n in os.listdir(COHORT) if "_L_" in n)
    check(len(names) == 32, "demo cohort: %d left training files" % len(names))
    for n in names:
        os.symlink(os.path.join(COHORT, n), os.path.join(folder, n))
    return folder


def main():
    simple = setup()
    definition = load_definition()
    tmp = tempfile.mkdtemp(prefix="patient_prepare_")
    atlas = os.path.join(tmp, "atlas")
    rc, _, err = run_tool("ligament_build_atlas.py", ["--training",
                                                      left_training(os.path.join(tmp, "train")),
                                                      "--output", atlas] + FAST_ATLAS)
    check(rc == 0, "atlas: exit %s\n%s" % (rc, err))

    # Bad input first (cheap): no side for raw bones; a --prepare-* option alone.
    bones = ["--bone", "radius=" + RAW["radius"], "--bone", "ulna=" + RAW["ulna"]]
    rc, _, err = run_tool("ligament_model_patient.py", ["--atlas", atlas] + bones +
                          ["--prepare", "--output", os.path.join(tmp, "noside")])
    check(rc == 2 and "give --side left|right" in err, "no side: exit %s, %s" % (rc, err))
    rc, _, err = run_tool("ligament_model_patient.py", ["--atlas", atlas] + bones +
                          ["--side", "left", "--prepare-units", "m",
                           "--output", os.path.join(tmp, "noprep")])
    check(rc == 2 and "need --prepare" in err, "--prepare-units alone: exit %s, %s" % (rc, err))
    check(not os.path.exists(os.path.join(tmp, "noside")) and
          not os.path.exists(os.path.join(tmp, "noprep")), "output written after bad input")

    # The whole patient from the raw bones: prepare, transfer, five ligaments, tets, FE files.
    out = os.path.join(tmp, "lv")
    rc, text, err = run_tool("ligament_model_patient.py", ["--atlas", atlas] + bones +
                             ["--side", "left", "--prepare", "--output", out])
    check(rc in (0, 1), "patient --prepare: exit %s\n%s" % (rc, err))
    check("radius:   units: m, x1000" in text and "ulna:   units: m, x1000" in text,
          "PrepareBone's report in the progress lines")
    prepared = {}
    for bone in ("radius", "ulna"):
        path = os.path.join(out, "prepared", "%s.vtp" % bone)
        check(os.path.isfile(path), "%s missing" % path)
        d = read_xml(path)
        check(field(d, "BoneType") == bone and field(d, "Side") == "left" and
              field(d, "Units") == "m" and field(d, "UnitScale")[0] == 1000.0,
              "%s: BoneType %s, Side %s, Units %s" % (path, field(d, "BoneType"),
                                                      field(d, "Side"), field(d, "Units")))
        check(field(d, "Closed")[0] == 1 and abs(np.linalg.norm(field(d, "LengthAxis")) - 1) < 1e-9,
              "%s: not closed or no LengthAxis" % path)
        direct = lm.fetch(simple.PrepareBone(Input=simple.XMLPolyDataReader(FileName=[RAW[bone]]),
                                             BoneType=TYPES[bone], Side=1), "PrepareBone %s" % bone)
        check(np.allclose(points_of(direct), points_of(d), rtol=0, atol=1e-9),
              "%s: not the PrepareBone output of %s" % (path, RAW[bone]))
        prepared[bone] = d
        print("%s: %d vertices, length %.1f mm" % (path, d.GetNumberOfPoints(),
                                                   field(d, "BoneLength")[0]))
    with open(os.path.join(out, "run.json")) as f:
        run = json.load(f)
    check(run["inputs"]["bones"] == {b: os.path.abspath(p) for b, p in RAW.items()},
          "run.json inputs: %s" % run["inputs"]["bones"])
    check(run["prepared"] == {"radius": "prepared/radius.vtp", "ulna": "prepared/ulna.vtp"},
          "run.json prepared: %s" % run.get("prepared"))
    check(run["options"]["prepare"] == {} and run["timings_s"]["prepare"] > 0,
          "run.json prepare options / time")
    marks = read_csv_landmarks(os.path.join(out, "landmarks.csv"))
    wanted = {l for l, _, _ in definition.landmark_specs()}
    check(set(marks) == wanted, "landmarks %s" % sorted(marks))
    for label, (p, bone, _) in marks.items():
        dist = surface_distance(points_of(prepared[bone]), triangles_of(prepared[bone]), p)
        check(dist < 1.0, "%s is %.2f mm from the prepared %s" % (label, dist, bone))
    built = [l for l, r in run["ligaments"].items() if r["status"] == "ok"]
    failed = [l for l, r in run["ligaments"].items() if r["status"] != "ok"]
    for lig in built:
        for suffix in ("_sheet.vtp", "_solid.vtp", "_tets.vtu", ".feb", ".inp"):
            check(os.path.getsize(os.path.join(out, lig + suffix)) > 0, lig + suffix)
        read_xml(os.path.join(out, lig + "_tets.vtu"))
    for lig in failed:
        check(run["ligaments"][lig]["note"], "%s failed without a message" % lig)
    check(sorted(run["failed"]) == sorted(failed), "run.json failed list")
    check((rc == 0) == (not failed), "exit %s with %d failed" % (rc, len(failed)))
    for bone in ("radius", "ulna"):
        check(os.path.isfile(os.path.join(out, "%s_refined.vtp" % bone)), "refined %s" % bone)
    print("raw lv pair with --prepare: %d of %d ligaments built (%s)%s; fit RMS radius %.2f mm, "
          "ulna %.2f mm; %.1f s (prepare %.1f s)"
          % (len(built), len(run["ligaments"]), ", ".join(built) or "none",
             "; failed: %s" % ", ".join(failed) if failed else "",
             run["fits"]["radius"]["rms_mm"], run["fits"]["ulna"]["rms_mm"],
             run["timings_s"]["total"], run["timings_s"]["prepare"]))
    check(built, "no ligament built from the prepared raw pair")

    # The cohort runner with raw files.
    patients = os.path.join(tmp, "patients")
    os.makedirs(patients)
    for bone, path in RAW.items():
        os.symlink(path, os.path.join(patients, "lv_left_%s.vtp" % bone))
    cohort = os.path.join(tmp, "cohort")
    rc, _, err = run_tool("ligament_model_patient.py", ["--atlas", atlas, "--patients", patients,
                                                        "--prepare", "--no-tets", "--ligaments",
                                                        built[0], "--output", cohort])
    check(rc == 0, "cohort --prepare: exit %s\n%s" % (rc, err))
    for bone in ("radius", "ulna"):
        p = os.path.join(cohort, "lv", "prepared", "%s.vtp" % bone)
        check(np.allclose(points_of(read_xml(p)), points_of(prepared[bone]), rtol=0, atol=1e-9),
              "cohort: %s is not the same prepared bone" % p)

    check(not leftovers(tmp), "left behind: %s" % leftovers(tmp))
    check(not glob.glob(os.path.join(tmp, ".*")), "hidden files: %s" % glob.glob(os.path.join(tmp, ".*")))
    shutil.rmtree(tmp)


run_main(main)
