"""A cohort of patients: the patients folder, each subject's run (in this process, or a
child process of its own), the subjects dealt out over MPI ranks, the cohort tables
(ligament_model_patient.py --patients; see ligament_modeling.pipeline)."""

import csv
import io
import json
import os
import re
import shutil
import signal
import time

from . import (Interrupted, LigamentError, install_signal_handlers, local_pipelines,
               project_root, restore_signal_handlers)
from .atlas import atlas_of
from .files import write_text
from .ligaments import (FE_MODELS, InputError, MESH_EXTENSIONS, fe_model_value, fmt,
                        select_ligaments)
from .outputs import _complete
from .patient import bone_side_field, model_patient
from .pipeline_base import (_default_progress, _definition, _mpi, _threads_per_rank,
                            normalise_side)


def scan_patients(patients_dir, bone_names, side=None):
    """[{"subject", "side", "bones": {bone: path}, "problem"}] of a patients folder, sorted by
    subject. Accepted layouts (bone = a name of the definition's bones, ext a mesh extension):
        <subject>_<side>_<bone>.<ext>   or   <subject>_<bone>.<ext>          (flat)
        <subject>/<side>_<bone>.<ext>   or   <subject>/<bone>.<ext>          (one folder each)
    The side comes from the name, else from `side`, else from the bones' field data Side
    (when the files carry one and agree; model_patient checks them); a subject without a
    side, with a bone missing, or with two files for a bone gets a "problem" (reported, not
    fatal)."""
    if not os.path.isdir(patients_dir):
        raise InputError("patients folder not found: %s" % patients_dir)
    bones = "|".join(re.escape(b) for b in bone_names)
    exts = "|".join(re.escape(e) for e in MESH_EXTENSIONS)
    flat_side = re.compile(r"^(?P<subject>.+)_(?P<side>left|right|l|r)_(?P<bone>%s)(?:%s)$"
                           % (bones, exts), re.I)
    flat = re.compile(r"^(?P<subject>.+)_(?P<bone>%s)(?:%s)$" % (bones, exts), re.I)
    inner_side = re.compile(r"^(?P<side>left|right|l|r)_(?P<bone>%s)(?:%s)$" % (bones, exts),
                            re.I)
    inner = re.compile(r"^(?P<bone>%s)(?:%s)$" % (bones, exts), re.I)
    subjects = {}

    def add(subject, bone, path, s):
        e = subjects.setdefault(subject, {"subject": subject, "sides": set(), "bones": {},
                                          "problem": ""})
        bone = bone.lower()
        if bone in e["bones"]:
            e["problem"] = "two files for the %s: %s and %s" % (bone, e["bones"][bone], path)
        e["bones"][bone] = path
        if s:
            e["sides"].add(normalise_side(s))

    for name in sorted(os.listdir(patients_dir)):
        path = os.path.join(patients_dir, name)
        if name.startswith("."):
            continue
        if os.path.isdir(path):
            for inner_name in sorted(os.listdir(path)):
                m = inner_side.match(inner_name) or inner.match(inner_name)
                if m:
                    add(name, m.group("bone"), os.path.join(path, inner_name),
                        m.groupdict().get("side"))
            continue
        m = flat_side.match(name) or flat.match(name)
        if m:
            add(m.group("subject"), m.group("bone"), path, m.groupdict().get("side"))
    out = []
    for subject in sorted(subjects):
        e = subjects[subject]
        sides = sorted(e.pop("sides"))
        if len(sides) > 1:
            e["problem"] = e["problem"] or "both sides in the file names (%s)" % ", ".join(sides)
        s = sides[0] if sides else (normalise_side(side) if side else None)
        if s is None:  # the bones' field data Side (saved PrepareBone outputs), if one
            fields = {bone_side_field(p) for p in e["bones"].values()} - {None}
            s = fields.pop() if len(fields) == 1 else None
        if s is None and not e["problem"]:
            e["problem"] = ("no side: name the files <subject>_<left|right>_<bone>.<ext>, "
                            "give --side, or give bone files with the field data Side")
        missing = [b for b in bone_names if b not in e["bones"]]
        if missing and not e["problem"]:
            e["problem"] = "no %s mesh in %s" % (" or ".join(missing), patients_dir)
        e["side"] = s
        out.append(e)
    if not out:
        raise InputError("patients folder %s holds no meshes named <subject>_[<side>_]<bone>.<ext>"
                         " or <subject>/[<side>_]<bone>.<ext> (bones %s, ext %s)"
                         % (patients_dir, ", ".join(bone_names), ", ".join(MESH_EXTENSIONS)))
    return out


def child_environment():
    """The environment for a child process started from pvpython / pvbatch: without the MPI
    launcher's and MPI singleton's variables (OMPI_*, PMIX_*, ...; pvpython initialises MPI as a
    singleton and leaves them), so that the child, or an mpirun started by it, starts afresh.
    OMPI_ALLOW_RUN_AS_ROOT* are kept."""
    drop = ("OMPI_", "PMIX_", "PMI_", "OPAL_", "PRTE_", "HYDRA_", "MPI_LOCALRANKID")
    return {k: v for k, v in os.environ.items()
            if not k.startswith(drop) or k.startswith("OMPI_ALLOW_RUN_AS_ROOT")}


def _tool_path():
    return os.path.join(project_root(), "Python", "ligament_model_patient.py")


def _die_with_parent():
    """In the child (Linux): its own session (so that a kill of the rank's process group does
    not SIGKILL it too), and SIGTERM when the parent dies (e.g. an MPI rank killed by mpirun),
    so that the child removes its partial output instead of running on orphaned."""
    try:
        os.setsid()
    except OSError:
        pass
    try:
        import ctypes
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _run_child(cmd, log, prefix):
    """Run a per-subject child, relaying its output; returns (exit status, last error)."""
    import subprocess
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            env=child_environment(), text=True, bufsize=1,
                            preexec_fn=_die_with_parent)
    message = ""
    try:
        for line in proc.stdout:
            line = line.rstrip("\n")
            if line.startswith("[cohort] "):
                line = line[len("[cohort] "):]
            if "error:" in line:
                message = line.split("error:", 1)[1].strip()
            log("%s%s" % (prefix, line))
        rc = proc.wait()
    except BaseException:
        proc.terminate()
        try:
            proc.wait(timeout=30)
        except Exception:  # noqa: BLE001
            proc.kill()
        raise
    return rc, message


def _cohort_tables(output_dir, rows, atlas):
    cols = ("subject", "side", "status", "seconds", "output", "message")
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for r in rows:
        w.writerow([fmt(r.get(c), 2) for c in cols])
    write_text(os.path.join(output_dir, "cohort.csv"), buf.getvalue())
    n = {s: sum(1 for r in rows if r["status"] == s) for s in ("ok", "skipped", "failed",
                                                             "bad input")}
    md = ["# Cohort: %s" % output_dir, "",
          "Atlas `%s`; %d subjects: %d built, %d skipped (already complete), %d failed, "
          "%d bad input." % (atlas.folder, len(rows), n["ok"], n["skipped"], n["failed"],
                             n["bad input"]), "",
          "| subject | side | status | seconds | message |", "|---|---|---|---|---|"]
    for r in rows:
        md.append("| %s | %s | %s | %s | %s |" % (r["subject"], r.get("side") or "", r["status"],
                                                  fmt(r.get("seconds"), 1),
                                                  (r.get("message") or "").replace("|", "/")))
    write_text(os.path.join(output_dir, "cohort.md"), "\n".join(md) + "\n")


def _cohort_subject(s, atlas, out, prefix, log, force, isolate, bone_names, definition,
                    definition_obj, ligaments, tetrahedralize, fe_formats, options,
                    fe_model=None):
    """Run one subject of a cohort; returns its row of cohort.csv."""
    t0 = time.time()
    folder = os.path.join(out, s["subject"])
    row = {"subject": s["subject"], "side": s["side"], "output": folder, "message": ""}
    if s["problem"]:
        row.update(status="bad input", message=s["problem"])
        log("%s%s: bad input: %s" % (prefix, s["subject"], s["problem"]))
    elif not force and _complete(folder):
        row.update(status="skipped", message="already complete (run.json status ok)")
        log("%s%s: skipped, already complete" % (prefix, s["subject"]))
    elif isolate:
        cmd = [_pvpython(), _tool_path(), "--atlas", atlas.folder, "--side", s["side"],
               "--output", folder, "--subject", s["subject"]]
        for b in bone_names:
            cmd += ["--bone", "%s=%s" % (b, s["bones"][b])]
        cmd += _child_common_args(definition, definition_obj, ligaments, tetrahedralize,
                                  fe_formats, options, fe_model)
        log("%s%s: in a child process (%s)" % (prefix, s["subject"], os.path.basename(cmd[0])))
        rc, message = _run_child(cmd, log, "%s%s: " % (prefix, s["subject"]))
        if rc in (130, 143, -signal.SIGTERM, -signal.SIGINT):
            raise Interrupted("%s: interrupted (child exit status %d)" % (s["subject"], rc))
        row.update(status={0: "ok", 2: "bad input"}.get(rc, "failed"),
                   message=message if rc else "")
    else:
        try:
            model_patient(atlas, s["bones"], s["side"], folder, definition=definition,
                          ligaments=ligaments, tetrahedralize=tetrahedralize,
                          fe_formats=fe_formats, subject=s["subject"], fe_model=fe_model,
                          progress=lambda m, p="%s%s: " % (prefix, s["subject"]): log(p + m),
                          **options)
            row["status"] = "ok"
        except Interrupted:
            raise
        except InputError as e:
            row.update(status="bad input", message=str(e))
            log("%s%s: bad input: %s" % (prefix, s["subject"], e))
        except LigamentError as e:
            row.update(status="failed", message=str(e))
            log("%s%s: FAILED: %s" % (prefix, s["subject"], e))
    row["seconds"] = round(time.time() - t0, 2)
    return row


def _child_common_args(definition, definition_obj, ligaments, tetrahedralize, fe_formats,
                       options, fe_model=None):
    cmd = []
    if definition:
        cmd += ["--definition", definition_obj.path]
    if ligaments:
        cmd += ["--ligaments", ",".join(ligaments) if not isinstance(ligaments, str)
                else ligaments]
    if not tetrahedralize:
        cmd += ["--no-tets"]
    return cmd + ["--fe-formats", ",".join(fe_formats or ()) or "none",
                  "--fe-model", FE_MODELS[fe_model_value(fe_model)],
                  "--options-json", json.dumps(options)]


def _pvpython():
    return os.environ.get("LIGAMENT_PVPYTHON") or shutil.which("pvpython") or "pvpython"


def model_cohort(atlas, patients_dir, output_dir, side=None, definition=None, ligaments=None,
                 tetrahedralize=True, fe_formats=("feb", "inp"), progress=None, force=False,
                 isolate=False, only=None, fe_model=None, **options):
    """model_patient for every subject of patients_dir (see scan_patients) into
    output_dir/<subject>/, then cohort.csv and cohort.md (status and message per subject).

    Under `mpirun -np N pvbatch --symmetric`, subject i (sorted by name) runs on rank i % N;
    each rank runs its subjects one after the other in its own process, with its pipelines
    local to the rank (local_pipelines(): piece 0 of 1, no collective data-information
    gathers, so ranks never wait for each other until the tables at the end).
    isolate=True runs every subject in a child process of its own (on one rank too; a crash
    then only loses that subject). only: subject names to run (the others are left out).
    A failed subject does not stop the others. Subjects whose folder is complete (run.json with
    status ok) are skipped unless force. Returns {"subjects": [rows], "failed": n, ...} on
    every rank (rank 0 writes the tables)."""
    log = progress or _default_progress("cohort")
    atlas = atlas_of(atlas)
    definition_obj = _definition(definition or atlas.definition)
    select_ligaments(definition_obj, ligaments)        # unknown names: InputError up front
    if side:
        side = normalise_side(side, "--side")
    controller, rank, size = _mpi()
    isolate = bool(isolate)
    bone_names = [definition_obj.bones["BoneA"].lower(), definition_obj.bones["BoneB"].lower()]
    subjects = scan_patients(patients_dir, bone_names, side)
    if only:
        wanted = set(only.split(",") if isinstance(only, str) else only)
        subjects = [s for s in subjects if s["subject"] in wanted]
    out = os.path.abspath(output_dir)
    if rank == 0:
        try:
            os.makedirs(out, exist_ok=True)
        except OSError as e:
            raise InputError("output folder %s cannot be written: %s" % (out, e.strerror))
        if not os.access(out, os.W_OK | os.X_OK):
            raise InputError("output folder %s cannot be written (no permission)" % out)
    if controller is not None:
        controller.Barrier()
    mine = [s for i, s in enumerate(subjects) if i % size == rank]
    if size > 1:
        options = _threads_per_rank(options, size)
    prefix = "rank %d: " % rank if size > 1 else ""
    log("%s%d subjects in %s, %d on this rank%s" % (prefix, len(subjects), patients_dir,
                                                    len(mine), " of %d" % size if size > 1 else ""))
    rows = []
    old_handlers = install_signal_handlers()   # SIGTERM: remove partials, stop
    try:
        with local_pipelines():
            for s in mine:
                rows.append(_cohort_subject(s, atlas, out, prefix, log, force, isolate,
                                            bone_names, definition, definition_obj, ligaments,
                                            tetrahedralize, fe_formats, options, fe_model))
    finally:
        restore_signal_handlers(old_handlers)

    if controller is not None:
        write_text(os.path.join(out, ".cohort-rank-%d.json" % rank), json.dumps(rows))
        controller.Barrier()
    if rank == 0:
        if controller is not None:
            rows = []
            for r in range(size):
                p = os.path.join(out, ".cohort-rank-%d.json" % r)
                with open(p, "r", encoding="utf-8") as f:
                    rows += json.load(f)
                os.remove(p)
        order = {s["subject"]: i for i, s in enumerate(subjects)}
        rows.sort(key=lambda r: order[r["subject"]])
        _cohort_tables(out, rows, atlas)
    nfail = sum(1 for r in rows if r["status"] in ("failed", "bad input"))
    if controller is not None:
        import array
        buf = array.array("i", [nfail])
        controller.Broadcast(buf, 1, 0)
        nfail = buf[0]
        controller.Barrier()
    summary = {"subjects": rows, "failed": nfail, "output": out,
               "ok": sum(1 for r in rows if r["status"] == "ok"),
               "skipped": sum(1 for r in rows if r["status"] == "skipped")}
    if rank == 0:
        log("cohort: %d subjects, %d built, %d skipped, %d failed -> %s"
            % (len(rows), summary["ok"], summary["skipped"], nfail,
               os.path.join(out, "cohort.md")))
    return summary
