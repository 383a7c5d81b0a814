"""The paper's evaluation protocol on a cohort (used by the main job, Python/ligament_demo.py).

* Leave-one-out landmark error of the shape models over the training subjects:
  - loo_full() (the main job's default, the paper's protocol without leaks): see below;
  - loo_fast() (an option, labelled as such in every table): per (bone, side) group of the training folder, the plugin's
    CrossValidateShapeModel (each shape registered once; for every shape i, a PCA model of
    the others is fitted to shape i, no landmark terms; error of the fitted landmarks against
    shape i's labelled ones). The left-out shape is rigidly pre-aligned to the reference as in
    BuildShapeModel, with its own true landmarks when it has >= 3: it uses the answer for the
    pose, so it measures the model's landmark prediction only, and is easier than a patient.
  - loo_full(): for every training subject i an atlas without subject i (pipeline.build_atlas
    on the other subjects of the same side) and pipeline.model_patient on subject i's bones
    (TransferLandmarks: rigid alignment from scratch, model fit, nearest vertex): the whole
    patient path, the left-out subject modelled from its bone alone; about 12 times the cost
    of one atlas.
* known_site_ligaments(): the ligaments built from the true landmarks (the paper's "known
  insertion sites"), written as a patient folder (<LIG>_sheet.vtp, <LIG>_solid.vtp, ...).

Every function takes a progress function of one string.
"""

import os
import shutil

import numpy as np

from . import LigamentError, fetch
from . import landmarks as lmio
from .ligaments import (LigamentBuilder, landmark_polydata, producer, read_polydata,
                        write_metrics, MESH_EXTENSIONS)

__all__ = ["loo_fast", "loo_full", "known_site_ligaments", "loo_summary", "loo_markdown",
           "LOO_COLUMNS"]

LOO_COLUMNS = ["subject", "side", "bone", "label", "error_mm"]


def _multiblock(items):
    from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
    mb = vtkMultiBlockDataSet()
    for i, d in enumerate(items):
        mb.SetBlock(i, d)
    return mb


def loo_fast(training_dir, definition, model_options=None, progress=print):
    """Leave-one-out landmark errors with CrossValidateShapeModel, one run per (bone, side)
    group. Returns rows {subject, side, bone, label, error_mm}."""
    from paraview import simple
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from .pipeline import DEFAULT_MODEL_OPTIONS, scan_training
    opts = dict(DEFAULT_MODEL_OPTIONS)
    opts.update(model_options or {})
    rows = []
    for (bone, side), items in sorted(scan_training(training_dir).items()):
        if len(items) < 3:
            raise LigamentError("leave-one-out needs at least 3 %s %s bones in %s (found %d)"
                                % (side, bone, training_dir, len(items)))
        wanted = [lab for lab, b, _ in definition.landmark_specs() if b == bone]
        shapes, marks, made = [], [], []
        for it in items:
            proxy, data = read_polydata(simple, it["mesh"], "%s %s" % (it["subject"], bone),
                                        MESH_EXTENSIONS)
            made.append(proxy)
            shapes.append(data)
            pts = lmio.read_landmarks(it["landmarks"])
            missing = [l for l in wanted if l not in pts]
            if missing:
                raise LigamentError("%s lacks the landmarks %s" % (it["landmarks"],
                                                                  ", ".join(missing)))
            marks.append(landmark_polydata(wanted, [pts[l] for l in wanted]))
        progress("leave-one-out %s %s: %d shapes, %d landmarks (CrossValidateShapeModel, %s)"
                 % (side, bone, len(items), len(wanted),
                    ", ".join("%s=%s" % kv for kv in sorted(opts.items()))))
        src_s = producer(simple, _multiblock(shapes))
        src_l = producer(simple, _multiblock(marks))
        cv = simple.CrossValidateShapeModel(Shapes=src_s, Landmarks=src_l, **opts)
        try:
            table = fetch(cv, "CrossValidateShapeModel %s %s" % (side, bone))
            for label in wanted:
                col = table.GetColumnByName("LandmarkError_" + label)
                if col is None:
                    raise LigamentError("CrossValidateShapeModel gave no error for %s" % label)
                errs = vtk_to_numpy(col)
                for it, e in zip(items, errs):
                    rows.append({"subject": it["subject"], "side": side, "bone": bone,
                                 "label": label, "error_mm": float(e)})
            mine = [r["error_mm"] for r in rows if r["bone"] == bone and r["side"] == side]
            progress("leave-one-out %s %s: landmark error mean %.2f mm, max %.2f mm"
                     % (side, bone, float(np.mean(mine)), float(np.max(mine))))
        finally:
            for p in [cv, src_l, src_s] + made:
                simple.Delete(p)
    return rows


def loo_full(training_dir, work_dir, definition, model_options=None, progress=print,
             fit_options=None):
    """Leave-one-out over the training subjects with the whole patient path: an atlas of the
    other subjects of the same side, then model_patient (no tetrahedra) on subject i. The
    work folders stay in work_dir. Returns rows {subject, side, bone, label, error_mm}."""
    from . import pipeline
    groups = pipeline.scan_training(training_dir)
    subjects = {}
    for (bone, side), items in groups.items():
        for it in items:
            subjects.setdefault((it["subject"], side), {})[bone] = it
    rows = []
    for n, ((subject, side), bones) in enumerate(sorted(subjects.items())):
        fold = os.path.join(work_dir, subject)
        train = os.path.join(fold, "training")
        if os.path.isdir(fold):
            shutil.rmtree(fold)
        os.makedirs(train)
        for (s, sd), other in subjects.items():
            if sd != side or s == subject:
                continue
            for it in other.values():
                for key in ("mesh", "landmarks"):
                    os.symlink(os.path.abspath(it[key]),
                               os.path.join(train, os.path.basename(it[key])))
        progress("leave-one-out %d/%d: %s (%s), atlas of the other %s subjects"
                 % (n + 1, len(subjects), subject, side, side))
        quiet = (lambda m: None)
        atlas = pipeline.build_atlas(train, os.path.join(fold, "atlas"), definition,
                                     progress=quiet, **(model_options or {}))
        try:
            result = pipeline.model_patient(atlas, {b: it["mesh"] for b, it in bones.items()},
                                            side, os.path.join(fold, "patient"), definition,
                                            ligaments=[definition.ligaments[0].name],
                                            tetrahedralize=False, progress=quiet,
                                            subject=subject, **(fit_options or {}))
        except LigamentError as e:
            result = getattr(e, "result", None)  # the landmarks were transferred
            if result is None:
                raise
        from .evaluation import read_generated_landmarks
        got = read_generated_landmarks(os.path.join(result["output"], "landmarks.csv"))[0]
        for bone, it in sorted(bones.items()):
            truth = lmio.read_landmarks(it["landmarks"])
            for label, p in truth.items():
                if label in got:
                    rows.append({"subject": subject, "side": side, "bone": bone, "label": label,
                                 "error_mm": float(np.linalg.norm(np.subtract(got[label], p)))})
        mine = [r["error_mm"] for r in rows if r["subject"] == subject]
        progress("leave-one-out %s: landmark error mean %.2f mm" % (subject, float(np.mean(mine))))
    return rows


def known_site_ligaments(simple, bone_paths, truth_landmarks, definition, out, ligaments=None,
                         progress=print, tetrahedralize=False, fe_model=None):
    """Build the ligaments from the true landmarks ({label: xyz}) between the bones
    ({"radius": path, "ulna": path}, the definition's bone names) into `out` (created), with
    the true landmarks as landmarks.csv. Returns (metrics rows, failed names)."""
    from .files import write_text
    os.makedirs(out, exist_ok=True)
    roles = definition.bones
    proxies = {}
    for role, name in roles.items():
        proxies[role] = read_polydata(simple, bone_paths[name], name, MESH_EXTENSIONS)[0]
    labels = list(truth_landmarks)
    lms = producer(simple, landmark_polydata(labels, [truth_landmarks[l] for l in labels]))
    ligs = [l for l in definition.ligaments if ligaments is None or l.name in ligaments]
    builder = LigamentBuilder(simple, proxies, lms, definition, out,
                              tetrahedralize=tetrahedralize, log=progress, fe_model=fe_model)
    rows, failed = builder.build_all(ligs)
    write_metrics(out, rows, definition, "Ligament metrics: known insertion sites",
                  ["Ligaments built from the true landmarks (the paper's known insertion "
                   "sites)."])
    bone_of = {l.label: roles[l.bone] for lig in definition.ligaments for l in lig.landmarks}
    write_text(os.path.join(out, "landmarks.csv"), "label,x,y,z,bone,sd_mm\n" + "".join(
        "%s,%r,%r,%r,%s,\n" % (l, *[float(v) for v in truth_landmarks[l]], bone_of.get(l, ""))
        for l in labels))
    for p in [lms] + list(proxies.values()):
        simple.Delete(p)
    return rows, failed


def loo_summary(rows):
    """{label: {n, mean, sd, max}} and the overall statistics ("all")."""
    out = {}
    for label in list(dict.fromkeys(r["label"] for r in rows)) + ["all"]:
        v = np.array([r["error_mm"] for r in rows if label == "all" or r["label"] == label])
        out[label] = {"n": int(len(v)), "mean": float(v.mean()),
                      "sd": float(v.std(ddof=1)) if len(v) > 1 else 0.0,
                      "median": float(np.median(v)), "max": float(v.max())}
    return out


def loo_markdown(rows, method, paper_mean):
    s = loo_summary(rows)
    lines = ["| landmark | n | mean (mm) | SD | median | max |", "|---|---|---|---|---|---|"]
    for label, st in s.items():
        lines.append("| %s | %d | %.2f | %.2f | %.2f | %.2f |"
                     % ("**all**" if label == "all" else label, st["n"], st["mean"], st["sd"],
                        st["median"], st["max"]))
    return ["Leave-one-out landmark error over the training subjects (%s): mean %.2f mm "
            "(paper: %.0f mm mean)." % (method, s["all"]["mean"], paper_mean), ""] + lines
