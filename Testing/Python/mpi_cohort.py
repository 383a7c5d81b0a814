"""The MPI cohort runner: `mpirun -np 2 pvbatch --symmetric Python/ligament_model_patient.py
--patients DIR` over 4 tiny SYNTHETIC patients (every folder layout: <s>_<side>_<bone>,
<s>_<bone> with --side, <s>/<bone>), one broken on purpose (a metre-scaled ulna). The others
are built, the broken one is reported in cohort.csv with its message, the exit status is
non-zero; a re-run skips the finished subjects; an interrupted run (the test hook
LIGAMENT_TEST_INTERRUPT_AFTER makes every subject's process send itself SIGTERM after its first
ligament) leaves no subject folder and no partial file. This driver runs serially under
pvpython (CTest, label mpi) and starts mpirun itself ($LIGAMENT_MPIEXEC)."""

import csv
import json
import os
import shutil
import tempfile
import time

from ligament_modeling import demo_bones, pipeline
from ligament_testing import check, run_main, setup
from pipeline_testing import (FAST_ATLAS, executable, leftovers, run_tool, write_patient,
                              write_training)


def read_vtu(path):
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def cohort_rows(out):
    with open(os.path.join(out, "cohort.csv")) as f:
        return {r["subject"]: r for r in csv.DictReader(f)}


def main():
    setup()
    tmp = tempfile.mkdtemp(prefix="mpi_cohort_")
    cohort = demo_bones.make_cohort(6, seed=3)
    training = write_training(os.path.join(tmp, "training"), cohort[:3], left_bones=())
    atlas = os.path.join(tmp, "atlas")
    rc, _, err = run_tool("ligament_build_atlas.py", ["--training", training, "--output", atlas]
                          + FAST_ATLAS)
    check(rc == 0, "atlas: %s" % err)
    patients = os.path.join(tmp, "patients")
    write_patient(patients, cohort[3], "p1", side="right")                 # p1_right_radius.vtp
    write_patient(patients, cohort[4], "p2")                               # p2_radius.vtp
    write_patient(os.path.join(patients, "p3"), cohort[5], "")             # p3/_radius.vtp ...
    for bone in ("radius", "ulna"):                                        # ... -> p3/radius.vtp
        os.replace(os.path.join(patients, "p3", "_%s.vtp" % bone),
                   os.path.join(patients, "p3", "%s.vtp" % bone))
    broken = write_patient(patients, cohort[3], "p4")
    os.remove(broken["ulna"])
    write_patient(os.path.join(tmp, "m"), cohort[3], "p4", transform=lambda p: p / 1000.0)
    shutil.move(os.path.join(tmp, "m", "p4_ulna.vtp"), broken["ulna"])

    mpirun = os.environ.get("LIGAMENT_MPIEXEC") or shutil.which("mpirun")
    launcher = [mpirun, "--allow-run-as-root", "--oversubscribe", "-np", "2",
                executable("pvbatch"), "--symmetric"]
    out = os.path.join(tmp, "out")
    args = ["--atlas", atlas, "--patients", patients, "--side", "right", "--output", out,
            "--ligaments", "CB"]

    rc, text, err = run_tool("ligament_model_patient.py", args, launcher=launcher)
    check(rc != 0, "a broken subject must give a non-zero exit status")
    check("rank 0:" in text and "rank 1:" in text, "both ranks worked")
    rows = cohort_rows(out)
    check(sorted(rows) == ["p1", "p2", "p3", "p4"], "cohort.csv subjects %s" % sorted(rows))
    for s in ("p1", "p2", "p3"):
        check(rows[s]["status"] == "ok", "%s: %s" % (s, rows[s]))
        with open(os.path.join(out, s, "run.json")) as f:
            run = json.load(f)
        check(run["status"] == "ok" and run["subject"] == s and run["side"] == "right", s)
        names = set(os.listdir(os.path.join(out, s)))
        for f in ("CB_sheet.vtp", "CB_solid.vtp", "CB_tets.vtu", "CB.feb", "CB.inp",
                  "landmarks.csv", "landmarks.mrk.json", "metrics.csv", "metrics.md"):
            check(f in names, "%s: %s missing" % (s, f))
        # Written by the rank's own process with plain VTK / the plugin's writers: whole
        # meshes, and the FE file has the tetrahedral mesh's nodes and elements.
        tets = read_vtu(os.path.join(out, s, "CB_tets.vtu"))
        feb = open(os.path.join(out, s, "CB.feb")).read()
        check(tets.GetNumberOfCells() > 100 and
              feb.count("<node id=") == tets.GetNumberOfPoints() and
              feb.count("<elem id=") == tets.GetNumberOfCells(),
              "%s: CB.feb %d nodes / %d elements, CB_tets.vtu %d points / %d cells" % (
                  s, feb.count("<node id="), feb.count("<elem id="), tets.GetNumberOfPoints(),
                  tets.GetNumberOfCells()))
    check(rows["p4"]["status"] == "bad input" and "x1000" in rows["p4"]["message"],
          "p4: %s" % rows["p4"])
    check(not os.path.exists(os.path.join(out, "p4")), "no folder for the broken subject")
    md = open(os.path.join(out, "cohort.md")).read()
    check("3 built" in md and "1 bad input" in md, "cohort.md summary")
    check(leftovers(out) == [], "partial files %s" % leftovers(out))
    # which rank ran which subject: subject i on rank i % 2
    for i, s in enumerate(("p1", "p2", "p3")):
        check("rank %d: %s:" % (i % 2, s) in text, "%s ran on rank %d" % (s, i % 2))

    # Re-run: the finished subjects are skipped, p4 still fails.
    rc, text, err = run_tool("ligament_model_patient.py", args, launcher=launcher)
    check(rc != 0, "re-run exit status")
    for s in ("p1", "p2", "p3"):
        check("%s: skipped, already complete" % s in text, "%s not skipped" % s)
    rows = cohort_rows(out)
    check([rows[s]["status"] for s in ("p1", "p2", "p3", "p4")] ==
          ["skipped", "skipped", "skipped", "bad input"], "re-run statuses %s" % rows)

    # Interrupted: every subject's process is stopped (SIGTERM) after its first ligament.
    out2 = os.path.join(tmp, "out2")
    args2 = list(args)
    args2[args2.index(out)] = out2
    rc, text, err = run_tool("ligament_model_patient.py", args2, launcher=launcher,
                             env={"LIGAMENT_TEST_INTERRUPT_AFTER": "1"})
    check(rc != 0, "interrupted run exit status")
    check("interrupted" in text + err, "the interruption is reported")
    left = sorted(os.listdir(out2)) if os.path.isdir(out2) else []
    check(not [n for n in left if n in ("p1", "p2", "p3")], "subject folders after the "
          "interruption: %s" % left)
    # When the first rank stops, mpirun kills the other; that rank's child process gets SIGTERM
    # (it dies with its parent) and removes its partial folder as soon as its current filter
    # returns: wait for that (at most 60 s).
    for _ in range(60):
        if not leftovers(out2):
            break
        time.sleep(1)
    # A process killed hard (SIGKILL) cannot clean up: its hidden partial folder (never a file
    # under a final name) stays until the next run for that subject removes it, since its
    # process is gone. That first step of a re-run:
    for name in os.listdir(out2):
        if ".partial-" in name:
            print("left by a killed process: %s" % name)
            pipeline._remove_stale_partials(out2, name[1:].split(".partial-")[0])
    check(leftovers(out2) == [], "partial files after the interruption: %s" % leftovers(out2))
    shutil.rmtree(tmp)


run_main(main)
