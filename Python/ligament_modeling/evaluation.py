"""Evaluation of generated ligaments and landmarks against a ground truth, in the paper's terms.

    from ligament_modeling import evaluation as ev
    res = ev.evaluate_subject("out/subj018", truth_ligaments={"CB": "truth/x_CB_solid.vtp"},
                              truth_landmarks={"CBP_R": (x, y, z), ...})
    ev.write_tables("eval", [res])      # similarity.csv/.md, landmarks.csv/.md, widths.csv/.md

Metrics (all in mm):

* Ligament meshes: the plugin's MeshSimilarity filter, Mesh = generated solid `<LIG>_solid.vtp`,
  Reference = the truth solid, point to point (the method's nearest-vertex distances):
  Hausdorff, mean Euclidean (vertices of the generated mesh to the nearest truth vertex, mm),
  mean squared distance (the same distances squared, mm^2), average symmetric surface distance
  (ASSD) and RMS symmetric surface distance; the per-vertex distances of the generated mesh (its
  `Distance` array) are kept for the plots. The paper's "d_ME" is put beside our mean squared
  distance, the quantity it most plausibly is (PAPER["d_ME_note"]), not beside the mean
  Euclidean distance.
* Landmarks: the distance of every generated landmark to its truth, and the paper's
  *mid-point error* of each ligament end: the distance between the generated and the true
  mid-point of the ligament's insertion on that bone (the mid-point of the two end
  landmarks of a four-landmark ligament, the mid-point landmark itself otherwise).
* Widths: the realised insertion widths of the sheets (field data WidthA / WidthB of
  `<LIG>_sheet.vtp`) beside the definition's widths (the paper's defaults) and, when given,
  the subject's true widths (the width errors, as the paper's table of modelled against
  measured widths).

The paper's values (the automatic-ligament-modelling paper this project implements, as
summarised in the project's reference notes, iom-anatomy.md) are in PAPER and are written
beside ours.

Errors raise EvaluationError (a LigamentError) naming the file or label and what to do.
"""

import csv
import io
import math
import os

import numpy as np

from .files import write_text
from .ligaments import InputError

__all__ = ["EvaluationError", "PAPER", "METRICS", "similarity", "landmark_errors",
           "midpoint_errors", "read_generated_landmarks", "evaluate_subject", "summarise",
           "write_tables", "write_results", "strip_arrays", "find_truth_ligaments"]


class EvaluationError(InputError):
    """Missing or inconsistent evaluation inputs (exit status 2 of the tools)."""


# metric key, MeshSimilarity field data, title (with the unit)
METRICS = (("hausdorff_mm", "HausdorffDistance", "Hausdorff (mm)"),
           ("mean_euclidean_mm", "MeanEuclideanDistance", "mean Euclidean distance M to GT (mm)"),
           ("mean_squared_mm2", "MeanSquaredDistance", "mean squared distance M to GT (mm^2)"),
           ("assd_mm", "AverageSymmetricSurfaceDistance", "average symmetric surface (mm)"),
           ("rmssd_mm", "RMSSymmetricSurfaceDistance", "RMS symmetric (mm)"))

# The paper's published numbers. Similarity: averages over 15 ligaments in 5 specimens;
# landmark errors: leave-one-out mean of the shape model, mid-point errors per ligament.
PAPER = {
    "source": "the automatic ligament-modelling paper (IOM), values as listed in the "
              "project's reference notes (iom-anatomy.md)",
    "similarity": {
        "transferred": {"hausdorff_mm": 30.60, "mean_squared_mm2": 408.82, "assd_mm": 14.00,
                        "rmssd_mm": 15.44},
        "known": {"hausdorff_mm": 6.97, "mean_squared_mm2": 0.59, "assd_mm": 1.25,
                  "rmssd_mm": 1.69},
    },
    "d_ME_note": "the paper's d_ME (called a mean Euclidean distance in its table, a mean "
                 "square error in its abstract) exceeds its Hausdorff distance in four rows "
                 "(e.g. 3067 vs 95.98), which no mean of distances can: it is set beside our "
                 "mean squared distance (mm^2), not beside our mean Euclidean distance (mm), "
                 "for which the paper gives no value",
    "similarity_note": "d_ME 408.82 with shape-model landmarks: the paper's value, caused by "
                       "outliers",
    "loo_landmark_error_mm": 3.0,
    "midpoint_error_mm": {"CB": "2.5-12", "DOAC": "2.5-12", "DOB": "2.5-12", "AB": "about 30"},
    "widths_mm": {"CB": 9.7, "DOAC": 3.2, "DOB": 4.4, "AB": 7.0},
    "measured_cb_width_mm": 35.0,
    "conditions": {"known": "with known insertion sites", "transferred":
                   "with shape-model landmarks"},
}


# --------------------------------------------------------------------------------------
# small helpers

def fmt(v, digits=2):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, (float, np.floating)):
        return "%.*f" % (digits, float(v))
    return str(v)


def _field(data, name):
    arr = data.GetFieldData().GetAbstractArray(name)
    if arr is None or arr.GetNumberOfTuples() == 0:
        return None
    if arr.IsA("vtkStringArray"):
        return arr.GetValue(0)
    return float(arr.GetComponent(0, 0))


def _reader(simple, path, what):
    if not os.path.isfile(path):
        raise EvaluationError("%s not found: %s" % (what, path))
    ext = os.path.splitext(path)[1].lower()
    if ext == ".vtp":
        return simple.XMLPolyDataReader(FileName=[path])
    if ext == ".vtu":
        return simple.XMLUnstructuredGridReader(FileName=[path])
    raise EvaluationError("%s must be a .vtp or .vtu file: %s" % (what, path))


# --------------------------------------------------------------------------------------
# ligament meshes

def similarity(mesh, reference, method="point", threads=2, save=None):
    """MeshSimilarity of `mesh` (generated) against `reference` (truth): file paths or proxies.
    Returns a dict with the four metrics (METRICS keys), hausdorff95_mm, the directed values,
    `distances` (numpy, the Distance array: every mesh vertex to the reference) and
    `mesh_vertices` / `reference_vertices`. save: a .vtp path to write the generated mesh
    with its Distance array (atomically)."""
    from . import fetch, load_plugin
    load_plugin()
    from paraview import simple
    from vtkmodules.util.numpy_support import vtk_to_numpy
    made = []
    try:
        if isinstance(mesh, str):
            mesh = _reader(simple, mesh, "generated mesh")
            made.append(mesh)
        if isinstance(reference, str):
            reference = _reader(simple, reference, "truth mesh")
            made.append(reference)
        sim = simple.MeshSimilarity(Mesh=mesh, Reference=reference)
        made.append(sim)
        sim.TargetDistanceMethod = {"point": 0, "surface": 1}[method]
        sim.NumberOfThreads = max(0, int(threads))
        data = fetch(sim, "MeshSimilarity")
        out = {key: _field(data, name) for key, name, _ in METRICS}
        out["hausdorff95_mm"] = _field(data, "Hausdorff95")
        for d in ("MeshToReference", "ReferenceToMesh"):
            out["mean_%s_mm" % d] = _field(data, "MeanDistance" + d)
            out["max_%s_mm" % d] = _field(data, "MaxDistance" + d)
        if save:
            from .files import save_data
            save_data(simple, save, sim)
            out["distance_file"] = save
        arr = data.GetPointData().GetArray("Distance")
        out["distances"] = vtk_to_numpy(arr).astype(float).copy()
        out["mesh_vertices"] = int(data.GetNumberOfPoints())
        ref = fetch(reference)
        out["reference_vertices"] = int(ref.GetNumberOfPoints())
        return out
    finally:
        for p in reversed(made):
            simple.Delete(p)


def sheet_widths(path):
    """Realised widths (WidthA, WidthB) and Length of a sheet file, or None if missing."""
    if not os.path.isfile(path):
        return None
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    pd = r.GetOutput()
    return {"width_a_mm": _field(pd, "WidthA"), "width_b_mm": _field(pd, "WidthB"),
            "length_mm": _field(pd, "Length")}


# --------------------------------------------------------------------------------------
# landmarks

def read_generated_landmarks(path):
    """{label: (x, y, z)} and {label: sd_mm or None} of a generated landmarks file: the
    pipeline's landmarks.csv (label,x,y,z[,bone,sd_mm...]) or any landmark file format."""
    if not os.path.isfile(path):
        raise EvaluationError("landmarks not found: %s" % path)
    if not path.lower().endswith(".csv"):
        from .landmarks import read_landmarks
        return read_landmarks(path), {}
    with open(path, encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    if not rows or not {"label", "x", "y", "z"} <= set(rows[0]):
        raise EvaluationError("%s: expected a CSV with the header label,x,y,z[,...]" % path)
    pts, sds = {}, {}
    for i, r in enumerate(rows):
        label = r["label"]
        if label in pts:
            raise EvaluationError("%s line %d: duplicate label %s" % (path, i + 2, label))
        try:
            pts[label] = tuple(float(r[k]) for k in "xyz")
        except (TypeError, ValueError):
            raise EvaluationError("%s line %d: coordinates of %s are not numbers"
                                  % (path, i + 2, label))
        sd = r.get("sd_mm")
        sds[label] = float(sd) if sd not in (None, "") else None
    return pts, sds


def landmark_errors(generated, truth, labels=None):
    """{label: distance (mm)} between generated and truth landmarks ({label: xyz}). `labels`
    (default: every truth label) must all be present in both; otherwise EvaluationError
    lists what is missing."""
    labels = list(truth) if labels is None else list(labels)
    miss_g = [l for l in labels if l not in generated]
    miss_t = [l for l in labels if l not in truth]
    if miss_g or miss_t:
        parts = []
        if miss_g:
            parts.append("the generated landmarks lack %s (they have %s)"
                         % (", ".join(miss_g), ", ".join(generated) or "none"))
        if miss_t:
            parts.append("the truth lacks %s (it has %s)" % (", ".join(miss_t),
                                                             ", ".join(truth) or "none"))
        raise EvaluationError("landmark labels do not match: " + "; ".join(parts))
    return {l: float(np.linalg.norm(np.asarray(generated[l], float) - np.asarray(truth[l], float)))
            for l in labels}


def _end_midpoint(lig, points, bone):
    if lig.mode == "four_landmarks":
        a = np.asarray(points[lig.landmark(bone + "1").label], float)
        b = np.asarray(points[lig.landmark(bone + "2").label], float)
        return 0.5 * (a + b)
    return np.asarray(points[lig.landmark(bone + "Mid").label], float)


def midpoint_errors(definition, generated, truth, ligaments=None):
    """Rows {ligament, bone, error_mm}: the distance between the generated and the true
    mid-point of every ligament end (the paper's landmark mid-point error)."""
    rows = []
    for lig in definition.ligaments:
        if ligaments is not None and lig.name not in ligaments:
            continue
        landmark_errors(generated, truth, lig.labels())  # label check with a clear error
        for role in ("BoneA", "BoneB"):
            e = np.linalg.norm(_end_midpoint(lig, generated, role) - _end_midpoint(lig, truth, role))
            rows.append({"ligament": lig.name, "bone": definition.bones[role],
                         "error_mm": float(e)})
    return rows


# --------------------------------------------------------------------------------------
# one subject

def find_truth_ligaments(folder, names, subject=None):
    """{ligament: path} of truth solids in `folder`: `<subject>_truth_<LIG>_solid.vtp`,
    `truth_<LIG>_solid.vtp` or `<LIG>_solid.vtp` (first found)."""
    out = {}
    for name in names:
        cands = ([os.path.join(folder, "%s_truth_%s_solid.vtp" % (subject, name))] if subject
                 else []) + [os.path.join(folder, "truth_%s_solid.vtp" % name),
                             os.path.join(folder, "%s_solid.vtp" % name)]
        for c in cands:
            if os.path.isfile(c):
                out[name] = c
                break
    return out


def evaluate_subject(generated_dir, truth_ligaments, truth_landmarks=None, definition=None,
                     ligaments=None, subject=None, condition="", threads=2, progress=None,
                     distance_dir=None, true_widths=None):
    """Evaluate one generated subject folder (`<LIG>_solid.vtp`, `<LIG>_sheet.vtp`,
    `landmarks.csv`) against truth_ligaments {LIG: path} and truth_landmarks {label: xyz}
    (None: no landmark evaluation). distance_dir: write every generated solid with its
    Distance array there as `<subject>[_<condition>]_<LIG>_distance.vtp`. true_widths:
    {LIG: (width on bone A, on bone B)} the subject's true widths (mm) for the width errors.
    Returns a dict: subject, condition, ligaments (rows with the metrics and distances),
    widths, landmarks, midpoints."""
    from .definition import load_definition
    definition = load_definition(definition) if definition is None or isinstance(definition, str) \
        else definition
    if not os.path.isdir(generated_dir):
        raise EvaluationError("generated folder not found: %s" % generated_dir)
    names = definition.names() if ligaments is None else list(ligaments)
    unknown = [n for n in names if n not in definition.names()]
    if unknown:
        raise EvaluationError("unknown ligament %s (the definition has %s)"
                              % (", ".join(unknown), ", ".join(definition.names())))
    missing = [n for n in names if n not in truth_ligaments]
    if missing:
        raise EvaluationError("no truth mesh for %s (given: %s)"
                              % (", ".join(missing), ", ".join(truth_ligaments) or "none"))
    subject = subject or os.path.basename(os.path.normpath(generated_dir))
    say = progress or (lambda m: None)
    # every input is checked before anything is computed or written
    solids = {}
    for name in names:
        gen = os.path.join(generated_dir, "%s_solid.vtp" % name)
        if not os.path.isfile(gen):
            raise EvaluationError("%s: the generated solid %s is missing (was the ligament "
                                  "built? see the folder's metrics.md)" % (subject, gen))
        if not os.path.isfile(truth_ligaments[name]):
            raise EvaluationError("%s: truth mesh not found: %s" % (subject, truth_ligaments[name]))
        solids[name] = gen
    errs = None
    if truth_landmarks is not None:
        path = os.path.join(generated_dir, "landmarks.csv")
        gen_lms, sds = read_generated_landmarks(path)
        labels = list(dict.fromkeys(l for n in names for l in definition.ligament(n).labels()))
        try:
            errs = landmark_errors(gen_lms, truth_landmarks, labels)
        except EvaluationError as e:
            raise EvaluationError("%s (%s): %s" % (subject, path, e))
    rows, widths = [], []
    for name in names:
        save = None
        if distance_dir:
            os.makedirs(distance_dir, exist_ok=True)
            save = os.path.join(distance_dir, "%s%s_%s_distance.vtp"
                                % (subject, "_" + condition if condition else "", name))
        s = similarity(solids[name], truth_ligaments[name], threads=threads, save=save)
        s.update(subject=subject, condition=condition, ligament=name, file=solids[name],
                 truth=truth_ligaments[name])
        rows.append(s)
        say("%s %s%s: Hausdorff %.2f, mean %.2f, ASSD %.2f, RMS %.2f mm"
            % (subject, name, " (%s)" % condition if condition else "", s["hausdorff_mm"],
               s["mean_euclidean_mm"], s["assd_mm"], s["rmssd_mm"]))
        lig = definition.ligament(name)
        w = sheet_widths(os.path.join(generated_dir, "%s_sheet.vtp" % name)) or {}
        widths.append({"subject": subject, "condition": condition, "ligament": name,
                       "mode": lig.mode, "width_a_mm": w.get("width_a_mm"),
                       "width_b_mm": w.get("width_b_mm"), "length_mm": w.get("length_mm"),
                       "definition_width_a_mm": lig.width_a,
                       "definition_width_b_mm": lig.width_b,
                       "true_width_a_mm": (true_widths or {}).get(name, (None, None))[0],
                       "true_width_b_mm": (true_widths or {}).get(name, (None, None))[1],
                       "paper_width_mm": PAPER["widths_mm"].get(name)})
    result = {"subject": subject, "condition": condition, "ligaments": rows, "widths": widths,
              "landmarks": [], "midpoints": []}
    if errs is not None:
        bone_of = {l.label: definition.bones[l.bone] for lig in definition.ligaments
                   for l in lig.landmarks}
        result["landmarks"] = [{"subject": subject, "condition": condition, "label": l,
                                "bone": bone_of.get(l, ""), "error_mm": e, "sd_mm": sds.get(l)}
                               for l, e in errs.items()]
        for r in midpoint_errors(definition, gen_lms, truth_landmarks, names):
            r.update(subject=subject, condition=condition)
            result["midpoints"].append(r)
        say("%s: landmark error mean %.2f mm, max %.2f mm (%d landmarks)"
            % (subject, float(np.mean(list(errs.values()))), float(max(errs.values())),
               len(errs)))
    return result


# --------------------------------------------------------------------------------------
# tables

def _stats(values):
    v = np.asarray([x for x in values if x is not None], float)
    if len(v) == 0:
        return {"n": 0, "mean": None, "sd": None, "median": None, "max": None}
    return {"n": int(len(v)), "mean": float(v.mean()),
            "sd": float(v.std(ddof=1)) if len(v) > 1 else 0.0,
            "median": float(np.median(v)), "max": float(v.max())}


def summarise(results):
    """Dataset averages: {condition: {metric: stats over every ligament of every subject}},
    per-ligament averages {condition: {ligament: {metric: mean}}}, landmark and mid-point
    statistics."""
    out = {"similarity": {}, "per_ligament": {}, "landmarks": {}, "midpoints": {}}
    for cond in dict.fromkeys(r["condition"] for r in results):
        rows = [x for r in results if r["condition"] == cond for x in r["ligaments"]]
        out["similarity"][cond] = {k: _stats([x[k] for x in rows]) for k, _, _ in METRICS}
        per = {}
        for name in dict.fromkeys(x["ligament"] for x in rows):
            sel = [x for x in rows if x["ligament"] == name]
            per[name] = {k: _stats([x[k] for x in sel]) for k, _, _ in METRICS}
        out["per_ligament"][cond] = per
        lms = [x for r in results if r["condition"] == cond for x in r["landmarks"]]
        if lms:
            out["landmarks"][cond] = _stats([x["error_mm"] for x in lms])
        mids = [x for r in results if r["condition"] == cond for x in r["midpoints"]]
        if mids:
            out["midpoints"][cond] = {
                name: _stats([x["error_mm"] for x in mids if x["ligament"] == name])
                for name in dict.fromkeys(x["ligament"] for x in mids)}
    return out


def _csv(rows, columns):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for r in rows:
        w.writerow([fmt(r.get(c), 4) if isinstance(r.get(c), float) else
                    ("" if r.get(c) is None else r.get(c)) for c in columns])
    return buf.getvalue()


def _md_table(head, rows):
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        lines.append("| " + " | ".join(str(c).replace("|", "/") for c in r) + " |")
    return lines


def condition_title(cond):
    return PAPER["conditions"].get(cond, cond or "generated")


def similarity_markdown(summary):
    """The paper's table (averages over every ligament and subject), ours beside theirs."""
    conds = list(summary["similarity"])
    head = ["metric"]
    for c in conds:
        head += ["ours: %s (mean +/- SD, n)" % condition_title(c)]
        if c in PAPER["similarity"]:
            head += ["paper: %s" % condition_title(c)]
    rows = []
    for key, _, title in METRICS:
        row = [title]
        for c in conds:
            s = summary["similarity"][c][key]
            row.append("%s +/- %s (%d)" % (fmt(s["mean"]), fmt(s["sd"]), s["n"]))
            if c in PAPER["similarity"]:
                row.append(fmt(PAPER["similarity"][c].get(key)) or "(none)")
        rows.append(row)
    return _md_table(head, rows)


def per_ligament_markdown(summary):
    """One row per ligament, every metric for each condition side by side (known insertion
    sites | shape-model landmarks), the paper's layout of its per-ligament table."""
    conds = list(summary["per_ligament"])
    names = list(dict.fromkeys(n for c in conds for n in summary["per_ligament"][c]))
    head = ["ligament"]
    for _, _, title in METRICS:
        head += ["%s: %s" % (title, condition_title(c).replace("with ", "")) for c in conds]
    rows = []
    for name in names:
        row = [name]
        for key, _, _ in METRICS:
            for c in conds:
                st = summary["per_ligament"][c].get(name)
                row.append(fmt(st[key]["mean"]) if st else "")
        rows.append(row)
    return _md_table(head, rows)


def width_error_markdown(w_rows):
    """The paper's table of widths: per ligament and condition, the modelled width (the
    realised width of the sheet, mean over subjects and both bones) against the measured
    (true) one, and the mean absolute error."""
    rows = []
    for cond in dict.fromkeys(x["condition"] for x in w_rows):
        for name in dict.fromkeys(x["ligament"] for x in w_rows if x["condition"] == cond):
            sel = [x for x in w_rows if x["condition"] == cond and x["ligament"] == name]
            got = [v for x in sel for v in (x["width_a_mm"], x["width_b_mm"]) if v is not None]
            true = [v for x in sel for v in (x.get("true_width_a_mm"), x.get("true_width_b_mm"))
                    if v is not None]
            err = [abs(g - t) for x in sel for g, t in ((x["width_a_mm"], x.get("true_width_a_mm")),
                                                          (x["width_b_mm"], x.get("true_width_b_mm")))
                   if g is not None and t is not None]
            rows.append([condition_title(cond), name, len(sel),
                         fmt(float(np.mean(got))) if got else "",
                         fmt(float(np.mean(true))) if true else "",
                         fmt(float(np.mean(err))) if err else "",
                         fmt(float(np.max(err))) if err else ""])
    return _md_table(["condition", "ligament", "subjects", "modelled width (mean, mm)",
                      "measured (true) width (mean, mm)", "mean abs. error (mm)",
                      "max abs. error (mm)"], rows)


def write_tables(output, results, title="Evaluation", notes=()):
    """Write similarity.csv, landmarks.csv, midpoints.csv, widths.csv and evaluation.md (every
    table, ours beside the paper's) into `output`. Returns {name: path}."""
    os.makedirs(output, exist_ok=True)
    summary = summarise(results)
    files = {}
    sim_cols = ["subject", "condition", "ligament"] + [k for k, _, _ in METRICS] + \
        ["hausdorff95_mm", "mesh_vertices", "reference_vertices"]
    sim_rows = [x for r in results for x in r["ligaments"]]
    files["similarity.csv"] = _csv(sim_rows, sim_cols)
    lm_rows = [x for r in results for x in r["landmarks"]]
    files["landmarks.csv"] = _csv(lm_rows, ["subject", "condition", "label", "bone", "error_mm",
                                            "sd_mm"])
    mid_rows = [x for r in results for x in r["midpoints"]]
    files["midpoints.csv"] = _csv(mid_rows, ["subject", "condition", "ligament", "bone",
                                             "error_mm"])
    w_rows = [x for r in results for x in r["widths"]]
    w_cols = ["subject", "condition", "ligament", "mode", "width_a_mm", "width_b_mm",
              "length_mm", "definition_width_a_mm", "definition_width_b_mm", "true_width_a_mm",
              "true_width_b_mm", "paper_width_mm"]
    files["widths.csv"] = _csv(w_rows, w_cols)

    md = ["# %s" % title, ""]
    md += list(notes)
    if notes:
        md.append("")
    md += ["## Similarity of the ligament meshes to the truth (averages)", "",
           "MeshSimilarity, generated solid (M) against the truth solid (GT), point to point "
           "(nearest vertex). Paper: averages over 15 ligaments in 5 specimens (%s)."
           % PAPER["source"], ""]
    md += similarity_markdown(summary)
    md += ["", "Paper notes: %s; %s." % (PAPER["similarity_note"], PAPER["d_ME_note"]), ""]
    md += ["## Per ligament, both arms (the paper's layout)", ""]
    md += per_ligament_markdown(summary)
    md += [""]
    md += ["## Per ligament (mean over subjects)", ""]
    head = ["condition", "ligament", "n"] + [t for _, _, t in METRICS]
    rows = []
    for c, per in summary["per_ligament"].items():
        for name, st in per.items():
            rows.append([condition_title(c), name, st["hausdorff_mm"]["n"]] +
                        [fmt(st[k]["mean"]) for k, _, _ in METRICS])
    md += _md_table(head, rows)
    md += ["", "## Per subject and ligament", ""]
    md += _md_table(["subject", "condition", "ligament"] + [t for _, _, t in METRICS],
                    [[x["subject"], condition_title(x["condition"]), x["ligament"]] +
                     [fmt(x[k]) for k, _, _ in METRICS] for x in sim_rows])
    if lm_rows:
        md += ["", "## Landmark errors", ""]
        for c, st in summary["landmarks"].items():
            md.append("%s: mean %s mm (SD %s, median %s, max %s, n = %d)."
                      % (condition_title(c), fmt(st["mean"]), fmt(st["sd"]), fmt(st["median"]),
                         fmt(st["max"]), st["n"]))
        md.append("")
        md += _md_table(["subject", "condition", "label", "bone", "error (mm)", "model SD (mm)"],
                        [[x["subject"], condition_title(x["condition"]), x["label"], x["bone"],
                          fmt(x["error_mm"]), fmt(x["sd_mm"])] for x in lm_rows])
    if mid_rows:
        md += ["", "## Landmark mid-point errors per ligament (mm)", ""]
        rows = []
        for c, per in summary["midpoints"].items():
            for name, st in per.items():
                rows.append([condition_title(c), name, st["n"], fmt(st["mean"]), fmt(st["max"]),
                             PAPER["midpoint_error_mm"].get(name, "")])
        md += _md_table(["condition", "ligament", "n (ends)", "ours mean", "ours max",
                         "paper (shape-model landmarks)"], rows)
    if w_rows:
        if any(x.get("true_width_a_mm") is not None for x in w_rows):
            md += ["", "## Width errors: modelled against measured (true) widths", "",
                   "The paper's table: its CB modelled at the population width 9.7 mm against "
                   "about %.0f mm measured. Widths along the bones: the realised widths of the "
                   "sheets (distance of the end contact points) against the subject's true "
                   "widths (CB: the distance of its true end sites)." % PAPER["measured_cb_width_mm"], ""]
            md += width_error_markdown(w_rows)
        md += ["", "## Realised widths (field data WidthA / WidthB of the sheets, mm)", ""]
        md += _md_table(["subject", "condition", "ligament", "mode", "radius (A)", "ulna (B)",
                         "true A / B", "definition A / B", "paper default"],
                        [[x["subject"], condition_title(x["condition"]), x["ligament"],
                          x["mode"], fmt(x["width_a_mm"]), fmt(x["width_b_mm"]),
                          "%s / %s" % (fmt(x.get("true_width_a_mm")), fmt(x.get("true_width_b_mm")))
                          if x.get("true_width_a_mm") is not None else "",
                          "%s / %s" % (fmt(x["definition_width_a_mm"], 1),
                                       fmt(x["definition_width_b_mm"], 1)),
                          fmt(x["paper_width_mm"], 1)] for x in w_rows])
        md += ["", "Four-landmark ligaments (CB) take their widths from the landmarks, not "
               "from the definition's width; the widths of mid-point ligaments are the "
               "definition's (shape-model landmarks: the population widths) or the subject's "
               "(known insertion sites), realised between inserted contact points."]
    files["evaluation.md"] = "\n".join(md) + "\n"
    paths = {}
    for name, text in files.items():
        path = os.path.join(output, name)
        write_text(path, text)
        paths[name] = path
    return paths


def strip_arrays(results):
    """results without the numpy distance arrays (for results.json)."""
    clean = []
    for r in results:
        c = dict(r)
        c["ligaments"] = [{k: v for k, v in x.items() if k != "distances"} for x in r["ligaments"]]
        clean.append(c)
    return clean


def write_results(output, results, options=None, notes=(), title="Evaluation against the "
                  "ground truth"):
    """write_tables() plus results.json (the paper's values, the summary, every row without
    the distance arrays, the options): what ligament_report.py reads."""
    import json
    paths = write_tables(output, results, title, notes)
    info = {"paper": PAPER, "summary": summarise(results), "results": strip_arrays(results),
            "options": options or {}}
    paths["results.json"] = write_text(os.path.join(output, "results.json"),
                                       json.dumps(info, indent=1) + "\n")
    return paths
