"""Clear errors of the patient pipeline tools (issue 4 "must show"): unknown ligament or landmark
names, a side mismatch (also against the bones' field data Side, which is used when --side is
not given), bones swapped, metre-scaled input, landmark files with missing or
duplicate labels, too few shapes, mixed units, an output folder that cannot be written, an
interrupted run. Each: the exit status (2 bad input, 130 interrupted), the message text, and no
output or partial file left. The tools' main() runs in this process (their exit status and
stderr captured); SYNTHETIC bones from ligament_modeling.demo_bones. Run by CTest (pvpython)."""

import contextlib
import io
import json
import os
import shutil
import sys
import tempfile

import numpy as np

import ligament_modeling as lm
from ligament_modeling import demo_bones
from ligament_testing import check, run_main, setup
from pipeline_testing import (DEFINITION, FAST_ATLAS, TOOLS, anterior_bump, bone_geometry,
                              leftovers, write_mesh, write_patient, write_training)

sys.path.insert(0, TOOLS)
import ligament_build_atlas  # noqa: E402
import ligament_model_patient  # noqa: E402


def with_side(path, side, folder):
    """A copy of the mesh file in folder with the field data Side (as PrepareBone writes it)."""
    from vtkmodules.vtkCommonCore import vtkStringArray
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLPolyDataWriter
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    a = vtkStringArray()
    a.SetName("Side")
    a.InsertNextValue(side)
    r.GetOutput().GetFieldData().AddArray(a)
    os.makedirs(folder, exist_ok=True)
    out = os.path.join(folder, os.path.basename(path))
    w = vtkXMLPolyDataWriter()
    w.SetFileName(out)
    w.SetInputData(r.GetOutput())
    w.SetDataModeToBinary()
    check(w.Write() == 1, "could not write %s" % out)
    return out


def run(tool, argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = tool.main(argv)
    sys.stdout.write(out.getvalue()[-2000:] + err.getvalue())
    return rc, out.getvalue(), err.getvalue()


def expect(tool, argv, status, words, what, nothing_at=None):
    rc, out, err = run(tool, argv)
    check(rc == status, "%s: exit status %s, expected %s (%s)" % (what, rc, status, err))
    for w in words:
        check(w in err, "%s: message lacks %r: %s" % (what, w, err))
    if nothing_at:
        check(not os.path.exists(nothing_at), "%s: %s was created" % (what, nothing_at))
        parent = os.path.dirname(nothing_at)
        if os.path.isdir(parent):
            check(leftovers(parent) == [], "%s: partial files %s" % (what, leftovers(parent)))
    print("ok   %s: %s" % (what, err.strip().splitlines()[-1] if err.strip() else ""))


def signal_inside_vtk_observer():
    """A SIGTERM that Python handles inside a VTK observer (a warning callback while a filter
    runs) is not dropped by VTK: it is deferred and raised once VTK returns (the MPI cohort saw
    rank 1 run on after mpiexec's SIGTERM arrived in such a callback)."""
    import signal
    from vtkmodules.vtkCommonCore import vtkObject, vtkCommand
    old = lm.install_signal_handlers()
    try:
        obj, seen = vtkObject(), []

        @lm.observer
        def on_event(caller, event):
            os.kill(os.getpid(), signal.SIGTERM)   # handled at the next bytecode: in here
            seen.append("after the signal")
        obj.AddObserver(vtkCommand.UserEvent, on_event)
        obj.InvokeEvent(vtkCommand.UserEvent)
        check(seen == ["after the signal"], "the observer ran to its end: %s" % seen)
        raised = None
        try:
            lm.raise_if_interrupted()
        except lm.Interrupted as e:
            raised = str(e)
        check(raised == "interrupted by signal %d" % signal.SIGTERM,
              "the deferred signal raised after VTK returned: %r" % raised)
        lm.raise_if_interrupted()   # once only
        raised = None
        try:
            os.kill(os.getpid(), signal.SIGTERM)
            for _ in range(1000):
                pass
        except lm.Interrupted as e:
            raised = str(e)
        check(raised is not None, "outside an observer the signal raises at once")
    finally:
        lm.restore_signal_handlers(old)


def main():
    setup()
    signal_inside_vtk_observer()
    tmp = tempfile.mkdtemp(prefix="pipeline_errors_")
    cohort = demo_bones.make_cohort(5, seed=5)
    # The bones carry an anterior bump (pipeline_testing.anterior_bump) so that left and right
    # differ enough for the side check.
    training = write_training(os.path.join(tmp, "training"), cohort[:4], left_bones=(),
                              feature=anterior_bump)
    atlas = os.path.join(tmp, "atlas")
    rc, out, err = run(ligament_build_atlas, ["--training", training, "--output", atlas] + FAST_ATLAS)
    check(rc == 0, "atlas: %s" % err)
    held = cohort[4]
    good = write_patient(os.path.join(tmp, "patient"), held, "p", feature=anterior_bump)
    args = lambda bones, out: ["--atlas", atlas, "--bone", "radius=" + bones["radius"],  # noqa: E731
                               "--bone", "ulna=" + bones["ulna"], "--output", out]
    outputs = os.path.join(tmp, "outputs")
    os.makedirs(outputs)
    o = lambda name: os.path.join(outputs, name)  # noqa: E731

    # --- the patient tool -------------------------------------------------------------------
    expect(ligament_model_patient, args(good, o("a")) + ["--side", "right", "--ligaments", "CB,XYZ"],
           2, ["XYZ", "CB, AB, DOAC, DOB, POC"], "unknown ligament", o("a"))
    expect(ligament_model_patient, args(good, o("a")) + ["--side", "middle"], 2,
           ["left or right"], "bad side", o("a"))
    # a definition whose landmark is not in the atlas models
    with open(DEFINITION.path) as f:
        text = f.read().replace('"CBP_R"', '"CBX_R"')
    other_def = os.path.join(tmp, "renamed.json")
    with open(other_def, "w") as f:
        f.write(text)
    expect(ligament_model_patient, args(good, o("b")) + ["--side", "right", "--definition", other_def],
           2, ["CBX_R", "not in the atlas", "radius_right.h5"], "definition landmark not in the atlas",
           o("b"))
    # side mismatch: right bones declared left (the right models mirrored fit them worse)
    expect(ligament_model_patient, args(good, o("c")) + ["--side", "left"], 2,
           ["look like right bones, not left", "--side right"], "side mismatch", o("c"))
    # the bones' field data Side (PrepareBone): checked against --side, used without it
    sided = {b: with_side(p, "right", os.path.join(tmp, "sided")) for b, p in good.items()}
    expect(ligament_model_patient, args(sided, o("s1")) + ["--side", "left"], 2,
           ["--side left contradicts the bones' field data Side", "has Side right",
            "use --side right"], "side contradicts the bones' field data", o("s1"))
    mixed = dict(sided, ulna=with_side(good["ulna"], "left", os.path.join(tmp, "sided_left")))
    expect(ligament_model_patient, args(mixed, o("s2")), 2,
           ["the bones' field data Side disagree", "has Side left", "has Side right"],
           "bones of both sides by their field data", o("s2"))
    expect(ligament_model_patient, args(good, o("s3")), 2,
           ["the patient's side is not known", "--side left|right"], "no side at all", o("s3"))
    rc, out, err = run(ligament_model_patient, args(sided, o("s4")) + [
        "--no-tets", "--ligaments", "CB", "--fe-formats", "none"])
    check(rc == 0, "side from the bones' field data: %s" % err)
    with open(os.path.join(o("s4"), "run.json")) as f:
        r = json.load(f)
    check(r["side"] == "right" and r["side_source"] == "bones' field data Side",
          "run.json side %s (%s)" % (r["side"], r["side_source"]))
    check("side: right, from the bones' field data Side" in out, "progress line")
    print("ok   side from the bones' field data: right")
    # a cohort folder: a subject without a side in its names takes its bones' Side
    cohort_dir = os.path.join(tmp, "cohort_sides")
    os.makedirs(cohort_dir)
    for b in ("radius", "ulna"):
        shutil.copy(sided[b], os.path.join(cohort_dir, "q_%s.vtp" % b))
        shutil.copy(good[b], os.path.join(cohort_dir, "n_%s.vtp" % b))
    rows = {r["subject"]: r for r in lm.pipeline.scan_patients(cohort_dir, ["radius", "ulna"])}
    check(rows["q"]["side"] == "right" and not rows["q"]["problem"], "cohort side %s" % rows["q"])
    check(rows["n"]["side"] is None and "no side" in rows["n"]["problem"], "no side %s" % rows["n"])
    print("ok   cohort subject side from the bones' field data")
    # bones swapped
    swapped = {"radius": good["ulna"], "ulna": good["radius"]}
    expect(ligament_model_patient, args(swapped, o("d")) + ["--side", "right"], 2,
           ["swapped", os.path.basename(good["radius"]), os.path.basename(good["ulna"])],
           "bones swapped", o("d"))
    # metre-scaled bones
    metres = write_patient(os.path.join(tmp, "metres"), held, "m", transform=lambda p: p / 1000.0)
    expect(ligament_model_patient, args(metres, o("e")) + ["--side", "right"], 2,
           ["x1000", "m_radius.vtp"], "metre-scaled patient", o("e"))
    # an output folder that cannot be written: its parent is a file; the output is a file
    blocker = os.path.join(tmp, "a_file")
    with open(blocker, "w") as f:
        f.write("x")
    expect(ligament_model_patient, args(good, os.path.join(blocker, "out")) + ["--side", "right"],
           2, ["cannot be written"], "output under a file")
    expect(ligament_model_patient, args(good, blocker) + ["--side", "right"], 2,
           ["not a folder"], "output is a file")
    check(open(blocker).read() == "x", "the blocking file was touched")
    # missing arguments
    expect(ligament_model_patient, ["--atlas", atlas, "--output", o("f")], 2, ["--bone"],
           "no bones", o("f"))
    expect(ligament_model_patient, ["--atlas", os.path.join(tmp, "nope"), "--output", o("f"),
                                    "--bone", "radius=x", "--bone", "ulna=y", "--side", "right"],
           2, ["atlas.json not found"], "no atlas", o("f"))

    # an interrupted run (SIGTERM after two ligaments): nothing under the output name, no
    # partial folder; then an existing result is not destroyed by an interrupted re-run
    os.environ["LIGAMENT_TEST_INTERRUPT_AFTER"] = "2"
    try:
        expect(ligament_model_patient, args(good, o("g")) + ["--side", "right", "--no-tets"], 130,
               ["interrupted"], "interrupted run", o("g"))
    finally:
        del os.environ["LIGAMENT_TEST_INTERRUPT_AFTER"]
    lm.pipeline._BUILT[0] = 0
    rc, out, err = run(ligament_model_patient, args(good, o("g")) + ["--side", "right", "--no-tets",
                                                                     "--ligaments", "CB"])
    check(rc == 0 and sorted(os.listdir(o("g"))) == sorted(
        ["CB_sheet.vtp", "CB_solid.vtp", "landmarks.csv", "landmarks.mrk.json", "metrics.csv",
         "metrics.md", "radius_refined.vtp", "ulna_refined.vtp", "run.json"]),
          "complete run after the interrupted one: %s %s" % (sorted(os.listdir(o("g"))), err))
    before = sorted(os.listdir(o("g")))
    os.environ["LIGAMENT_TEST_INTERRUPT_AFTER"] = "1"
    try:
        rc, _, _ = run(ligament_model_patient, args(good, o("g")) + ["--side", "right", "--no-tets"])
    finally:
        del os.environ["LIGAMENT_TEST_INTERRUPT_AFTER"]
    check(rc == 130 and sorted(os.listdir(o("g"))) == before and leftovers(outputs) == [],
          "an interrupted re-run keeps the previous result")
    with open(os.path.join(o("g"), "run.json")) as f:
        check(json.load(f)["status"] == "ok", "previous run.json kept")

    # --- the atlas tool ---------------------------------------------------------------------
    def training_variant(name, edit):
        folder = os.path.join(tmp, name)
        shutil.copytree(training, folder)
        edit(folder)
        return folder

    fa = cohort[0]

    def single_left(folder):
        pts, tris = bone_geometry(fa, "radius", mirror=True)
        write_mesh(os.path.join(folder, "x_left_radius.vtp"), pts, tris)
        shutil.copy(os.path.join(folder, "%s_right_radius_landmarks.csv" % fa.subject),
                    os.path.join(folder, "x_left_radius_landmarks.csv"))
    expect(ligament_build_atlas, ["--training", training_variant("t1", single_left),
                                  "--output", o("atlas1")] + FAST_ATLAS, 2,
           ["only 1 left radius", "at least 2 shapes", "mirrored"], "single shape in a group",
           os.path.join(o("atlas1"), "atlas.json"))

    def scaled(factor):
        def edit(folder):
            pts, tris = bone_geometry(fa, "ulna")
            write_mesh(os.path.join(folder, "%s_right_ulna.vtp" % fa.subject), pts * factor, tris)
        return edit
    expect(ligament_build_atlas, ["--training", training_variant("t2", scaled(0.001)),
                                  "--output", o("atlas2")] + FAST_ATLAS, 2,
           ["x1000", "%s_right_ulna.vtp" % fa.subject], "metre-scaled training mesh",
           os.path.join(o("atlas2"), "atlas.json"))
    expect(ligament_build_atlas, ["--training", training_variant("t3", scaled(0.1)),
                                  "--output", o("atlas3")] + FAST_ATLAS, 2,
           ["mixed units", "%s_right_ulna.vtp" % fa.subject], "mixed units (cm and mm)",
           os.path.join(o("atlas3"), "atlas.json"))

    def lmk_edit(fn):
        def edit(folder):
            path = os.path.join(folder, "%s_right_ulna_landmarks.csv" % fa.subject)
            with open(path) as f:
                lines = f.read().splitlines()
            with open(path, "w") as f:
                f.write("\n".join(fn(lines)) + "\n")
        return edit
    expect(ligament_build_atlas, ["--training", training_variant(
        "t4", lmk_edit(lambda ls: [l for l in ls if not l.startswith("CBP_U,")])),
        "--output", o("atlas4")] + FAST_ATLAS, 2,
        ["lacks CBP_U", "%s_right_ulna_landmarks.csv" % fa.subject], "missing label",
        os.path.join(o("atlas4"), "atlas.json"))
    expect(ligament_build_atlas, ["--training", training_variant(
        "t5", lmk_edit(lambda ls: ls + [ls[1]])), "--output", o("atlas5")] + FAST_ATLAS, 2,
        ["more than once", "%s_right_ulna_landmarks.csv" % fa.subject], "duplicate label",
        os.path.join(o("atlas5"), "atlas.json"))
    expect(ligament_build_atlas, ["--training", training_variant(
        "t6", lambda f: os.remove(os.path.join(f, "%s_right_ulna_landmarks.csv" % fa.subject))),
        "--output", o("atlas6")] + FAST_ATLAS, 2, ["has no landmark file"], "no landmark file",
        os.path.join(o("atlas6"), "atlas.json"))
    expect(ligament_build_atlas, ["--training", training, "--output", o("atlas7"), "--bones",
                                  "femur"] + FAST_ATLAS, 2, ["femur", "found radius, ulna"],
           "unknown bone", os.path.join(o("atlas7"), "atlas.json"))
    for name in ("atlas1", "atlas2", "atlas3", "atlas4", "atlas5", "atlas6"):
        left = os.listdir(o(name)) if os.path.isdir(o(name)) else []
        check(left == [], "%s: files left after the failure: %s" % (name, left))
    shutil.rmtree(tmp)


run_main(main)
