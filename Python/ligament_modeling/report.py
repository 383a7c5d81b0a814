"""Evaluation report: ParaView renders, matplotlib plots, report.md / report.html.

    from ligament_modeling import report
    report.make_report("eval", "report", loo_csv="loo/loo_landmarks.csv")

Input: an evaluation folder written by ligament_evaluate.py / evaluation.write_tables
(results.json, the tables, distances/*_distance.vtp). Output (every file atomically):

* `<subject>[_<condition>]_render.png`: the subject's bones (grey), the generated landmarks
  (red spheres, labelled) and the truth landmarks (green), and the generated ligaments
  coloured by their distance to the truth (MeshSimilarity's per-vertex Distance; one colour
  range over the whole report, [0, the largest distance], shown by a colour bar), and the
  fibre direction of the generated tetrahedral meshes (`<LIG>_tets.vtu`, cell array
  FiberDirection) as magenta arrows. Rendered with
  ParaView (pvbatch; an X display is needed: ligament_report.py runs itself under a private Xvfb, ligament_modeling.xvfb
  when DISPLAY is not set).
* `distances_boxplot.png`: per ligament and condition, box plots of the per-vertex distances
  of the generated meshes to the truth; `landmark_errors.png`: histogram of the landmark
  errors (held-out subjects, and the leave-one-out errors when given). matplotlib, Agg.
* `report.md` and `report.html`: the images, the FE-mesh table (per subject and ligament from
  its metrics.csv: tetrahedra, share above the radius-edge bound, minimum dihedral angle,
  fibre length), the tables of evaluation.md (ours beside the paper's values) and the notes
  (the data is SYNTHETIC when it comes from the demo cohort).
"""

import csv
import html
import json
import math
import os

import numpy as np

from .files import save_atomic, write_text
from .ligaments import InputError

__all__ = ["ReportError", "render_subject", "distance_boxplot", "error_histogram",
           "make_report", "read_png"]

BONE_COLOUR = [0.86, 0.84, 0.78]
GENERATED_COLOUR = [0.85, 0.1, 0.1]
TRUTH_COLOUR = [0.1, 0.65, 0.2]


class ReportError(InputError):
    """Missing or unusable report inputs (exit status 2 of the tool)."""


def _save_atomic(path, save):
    """Call save(tmp) with a temporary name in path's folder, then rename to path."""
    return save_atomic(path, save, ReportError)


def read_png(path):
    """(height, width, components) uint8 array of a PNG file (VTK's reader)."""
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    r = vtkPNGReader()
    if not r.CanReadFile(path):
        raise ReportError("%s is not a PNG image" % path)
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    arr = vtk_to_numpy(img.GetPointData().GetScalars())
    return arr.reshape(h, w, -1)


# --------------------------------------------------------------------------------------
# renders (ParaView)

def _points_polydata(points):
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    pd = vtkPolyData()
    pts = vtkPoints()
    verts = vtkCellArray()
    for i, p in enumerate(points):
        pts.InsertNextPoint(*[float(v) for v in p])
        verts.InsertNextCell(1)
        verts.InsertCellPoint(i)
    pd.SetPoints(pts)
    pd.SetVerts(verts)
    return pd


def distance_range(distance_files):
    """(0, largest Distance) over the given distance meshes."""
    hi = 0.0
    for p in distance_files:
        d = _distances(p)
        hi = max(hi, float(d.max()) if len(d) else 0.0)
    return 0.0, hi


def view_direction(sheets, centroids=()):
    """The direction the camera looks along to see ligaments between two bones face on:
    perpendicular to the length axis z and to the direction the ligaments span from bone to
    bone, which is their largest spread across z (`sheets`: one point array per ligament; the
    principal direction of its points projected along z, sign-aligned, weighted by that
    spread), pointing along +y (the camera on the anterior, -y, side). A narrow oblique band
    is thinner across its fibres than through its thickness, so its own plane normal would
    not do. Without ligaments: across the line joining the first and last bone centroids
    (`centroids`); else +y (from anterior)."""
    import numpy as np
    span = np.zeros(2)
    for pts in sheets:
        q = np.asarray(pts, float).reshape(-1, 3)[:, :2]
        if len(q) < 2:
            continue
        _, sv, vt = np.linalg.svd(q - q.mean(axis=0), full_matrices=False)
        e = vt[0] * sv[0]
        span += e if e @ span >= 0 else -e
    c = np.asarray(centroids, float).reshape(-1, 3)
    if np.linalg.norm(span) < 1e-9 and len(c) >= 2:
        span = (c[-1] - c[0])[:2]
    d = np.array([0.0, 1.0, 0.0])
    if np.linalg.norm(span) > 1e-9:
        d = np.array([-span[1], span[0], 0.0]) / np.linalg.norm(span)
    return d if d[1] >= 0 else -d


def _mesh_points(path):
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    pts = r.GetOutput().GetPoints()
    return vtk_to_numpy(pts.GetData()).astype(float) if pts is not None else []


def render_subject(path, bones, distance_files, landmarks=None, truth_landmarks=None,
                   size=(1200, 900), value_range=None, title="", fibre_files=None, shown=None):
    """Render one subject into the PNG `path`; returns the colour range used for Distance.
    bones: {name: .vtp path}; distance_files: {ligament: .vtp with a Distance array};
    landmarks / truth_landmarks: {label: xyz}; fibre_files: {ligament: tetrahedral .vtu}
    whose cell array FiberDirection is drawn as arrows (files without it are skipped; the
    ligaments drawn are appended to the list `shown`). The camera looks at the membrane face
    on (view_direction: across z and across the direction the ligaments span from bone to
    bone, from the anterior side), length axis (z) up."""
    from . import load_plugin
    load_plugin()
    from paraview import simple
    from paraview.servermanager import Fetch  # noqa: F401  (servermanager loaded)
    made = []
    view = simple.CreateView("RenderView")
    try:
        view.ViewSize = [int(size[0]), int(size[1])]
        view.OrientationAxesVisibility = 1
        if "UseColorPaletteForBackground" in view.ListProperties():
            view.UseColorPaletteForBackground = 0
        view.Background = [1.0, 1.0, 1.0]
        centroids = []
        for name, p in bones.items():
            if not os.path.isfile(p):
                raise ReportError("bone mesh not found: %s" % p)
            r = simple.XMLPolyDataReader(FileName=[p])
            made.append(r)
            b = r.GetDataInformation().GetBounds()
            centroids.append([0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])])
            d = simple.Show(r, view)
            d.ColorArrayName = ["POINTS", ""]
            d.AmbientColor = d.DiffuseColor = BONE_COLOUR
            d.Opacity = 0.55
        look = view_direction([_mesh_points(f) for f in distance_files.values()], centroids)
        lo, hi = value_range if value_range is not None else distance_range(
            distance_files.values())
        hi = max(hi, lo + 1e-6)
        lut = simple.GetColorTransferFunction("Distance")
        lut.ApplyPreset("Viridis (matplotlib)", True)
        lut.AutomaticRescaleRangeMode = "Never"
        lut.RescaleTransferFunction(float(lo), float(hi))
        for name, p in distance_files.items():
            r = simple.XMLPolyDataReader(FileName=[p])
            made.append(r)
            d = simple.Show(r, view)
            simple.ColorBy(d, ("POINTS", "Distance"))
            d.LookupTable = lut
            d.SetScalarBarVisibility(view, True)
        from .display import show_fibres
        from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
        for name, p in (fibre_files or {}).items():
            if not os.path.isfile(p):
                continue
            probe = vtkXMLUnstructuredGridReader()
            probe.SetFileName(p)
            probe.Update()
            if probe.GetOutput().GetCellData().GetArray("FiberDirection") is None:
                continue
            r = simple.XMLUnstructuredGridReader(FileName=[p])
            made.append(r)
            made += show_fibres(simple, view, r)
            if shown is not None:
                shown.append(name)
        # ColorBy rescales the shared colour map to each mesh's own range: set it last
        lut.RescaleTransferFunction(float(lo), float(hi))
        simple.GetOpacityTransferFunction("Distance").RescaleTransferFunction(float(lo),
                                                                             float(hi))
        bar = simple.GetScalarBar(lut, view)
        bar.AutomaticLabelFormat = 0
        bar.LabelFormat = "%-#.2f"
        bar.RangeLabelFormat = "%-#.2f"
        bar.Title = "distance to truth (mm)"
        bar.ComponentTitle = ""
        bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
        bar.Visibility = 1
        for pts, colour, labelled in ((landmarks, GENERATED_COLOUR, True),
                                      (truth_landmarks, TRUTH_COLOUR, False)):
            if not pts:
                continue
            from .ligaments import producer
            prod = producer(simple, _points_polydata(list(pts.values())))
            made.append(prod)
            g = simple.Glyph(Input=prod, GlyphType="Sphere")
            g.ScaleArray = ["POINTS", "No scale array"]
            g.ScaleFactor = 3.0
            g.GlyphMode = "All Points"
            made.append(g)
            d = simple.Show(g, view)
            d.ColorArrayName = ["POINTS", ""]
            d.AmbientColor = d.DiffuseColor = colour
            if labelled:
                for label, p in pts.items():
                    t = simple.a3DText(Text=label)
                    tr = simple.Transform(Input=t)
                    # facing the camera: beside the point (3 mm to the right on screen, 4 mm
                    # towards the viewer), in the plane normal to the view direction
                    tr.Transform.Translate = [float(p[0]) + 3.0 * look[1] - 4.0 * look[0],
                                              float(p[1]) - 3.0 * look[0] - 4.0 * look[1],
                                              float(p[2])]
                    tr.Transform.Rotate = [90.0, 0.0,
                                           math.degrees(math.atan2(-look[0], look[1]))]
                    tr.Transform.Scale = [3.0, 3.0, 3.0]
                    made += [t, tr]
                    d = simple.Show(tr, view)
                    d.ColorArrayName = ["POINTS", ""]
                    d.AmbientColor = d.DiffuseColor = [0.1, 0.1, 0.1]
        if title:
            txt = simple.Text(Text=title)
            made.append(txt)
            d = simple.Show(txt, view)
            d.Color = [0.0, 0.0, 0.0]
            d.FontSize = 14
            d.WindowLocation = "Upper Left Corner"
        view.CameraFocalPoint = [0.0, 0.0, 0.0]
        view.CameraPosition = [float(-c) for c in look]
        view.CameraViewUp = [0.0, 0.0, 1.0]
        view.ResetCamera(False)
        view.CameraParallelProjection = 1
        simple.Render(view)
        used = lut.RGBPoints[0], lut.RGBPoints[-4]
        if abs(used[0] - lo) > 1e-9 or abs(used[1] - hi) > 1e-9:
            raise ReportError("the colour map range %s is not the requested %s" % (used, (lo, hi)))
        _save_atomic(path, lambda tmp: simple.SaveScreenshot(
            tmp, view, ImageResolution=[int(size[0]), int(size[1])]))
        return float(used[0]), float(used[1])
    finally:
        for p in reversed(made):
            simple.Delete(p)
        simple.Delete(view)


# --------------------------------------------------------------------------------------
# plots (matplotlib, Agg)

def _figure(size):
    """(pyplot, figure, axes) of size (width, height) pixels at 100 dpi, Agg backend."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(size[0] / 100.0, size[1] / 100.0), dpi=100)
    return plt, fig, fig.add_subplot(111)


def _save_figure(plt, fig, path):
    fig.tight_layout()
    _save_atomic(path, lambda tmp: fig.savefig(tmp, format="png", dpi=100))
    plt.close(fig)
    return path


def distance_boxplot(path, groups, size=(1000, 600), title="Distance of the generated "
                     "ligament vertices to the truth"):
    """groups: ordered list of (label, 1-D array of distances). One box per group."""
    plt, fig, ax = _figure(size)
    labels = [g[0] for g in groups]
    data = [np.asarray(g[1], float) for g in groups]
    ax.boxplot(data, labels=labels, showfliers=True)
    ax.set_ylabel("distance to truth (mm)")
    ax.set_title(title)
    ax.grid(axis="y", alpha=0.3)
    for tick in ax.get_xticklabels():
        tick.set_rotation(30)
        tick.set_ha("right")
    return _save_figure(plt, fig, path)


def error_histogram(path, series, size=(1000, 600), reference=None,
                    title="Landmark errors"):
    """series: list of (label, errors); reference: (label, value) drawn as a vertical line."""
    plt, fig, ax = _figure(size)
    allv = np.concatenate([np.asarray(s[1], float) for s in series if len(s[1])] or [[0.0]])
    bins = np.linspace(0.0, max(float(allv.max()), 1e-3) * 1.05, 21)
    for label, values in series:
        if len(values):
            ax.hist(np.asarray(values, float), bins=bins, alpha=0.6,
                    label="%s (n = %d, mean %.2f mm)" % (label, len(values), np.mean(values)))
    if reference:
        ax.axvline(reference[1], color="k", linestyle="--", label=reference[0])
    ax.set_xlabel("landmark error (mm)")
    ax.set_ylabel("landmarks")
    ax.set_title(title)
    ax.legend()
    return _save_figure(plt, fig, path)


# --------------------------------------------------------------------------------------
# the report

def _read_csv(path):
    with open(path, encoding="utf-8") as f:
        return list(csv.DictReader(f))


def _distances(path):
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    arr = r.GetOutput().GetPointData().GetArray("Distance")
    if arr is None:
        raise ReportError("%s has no Distance point array (not a MeshSimilarity output)" % path)
    return vtk_to_numpy(arr).astype(float)


def _md_to_html(md):
    """A small Markdown subset (headings, tables, images, paragraphs) to HTML."""
    out, table = [], []

    def flush():
        if table:
            rows = [r.strip().strip("|").split("|") for r in table
                    if not set(r.strip()) <= set("|-: ")]
            out.append("<table>")
            for i, r in enumerate(rows):
                tag = "th" if i == 0 else "td"
                out.append("<tr>" + "".join("<%s>%s</%s>" % (tag, html.escape(c.strip()), tag)
                                            for c in r) + "</tr>")
            out.append("</table>")
            table.clear()

    for line in md.splitlines():
        if line.startswith("|"):
            table.append(line)
            continue
        flush()
        if line.startswith("#"):
            n = len(line) - len(line.lstrip("#"))
            out.append("<h%d>%s</h%d>" % (n, html.escape(line[n:].strip()), n))
        elif line.startswith("![") and "](" in line:
            alt = line[2:line.index("](")]
            src = line[line.index("](") + 2:line.rindex(")")]
            out.append('<p><img src="%s" alt="%s" style="max-width:100%%"></p>'
                       % (html.escape(src), html.escape(alt)))
        elif line.strip():
            out.append("<p>%s</p>" % html.escape(line))
    flush()
    return ("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Report</title>"
            "<style>body{font-family:sans-serif;max-width:1200px;margin:auto}"
            "table{border-collapse:collapse}td,th{border:1px solid #999;padding:2px 6px}"
            "</style></head><body>\n" + "\n".join(out) + "\n</body></html>\n")


def fe_section(results):
    """Markdown lines of the FE-mesh table: per subject, condition and ligament the tetrahedra,
    the share above the radius-edge bound, the minimum dihedral angle and the fibre length,
    from the generated folder's metrics.csv (the columns LigamentBuilder writes); [] when no
    folder has them."""
    rows = []
    for r in results:
        path = os.path.join(r.get("generated") or "", "metrics.csv")
        if not r.get("generated") or not os.path.isfile(path):
            continue
        for m in _read_csv(path):
            if m.get("tetrahedra") and m.get("share_above_bound_pct") not in (None, ""):
                rows.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
                    r["subject"], r["condition"], m["ligament"], m["tetrahedra"],
                    m["share_above_bound_pct"], m.get("max_radius_edge_ratio", ""),
                    m.get("min_dihedral_deg", ""), m.get("fiber_length_mm", "")))
    if not rows:
        return []
    return ["## FE meshes", "",
            "Tetrahedral meshes of the generated ligaments (TetrahedralizeLigament, radius-edge "
            "bound 1.5 unless set otherwise; the fibres drawn in the renders are their "
            "FiberDirection).", "",
            "| subject | condition | ligament | tetrahedra | above the bound (%) | max "
            "radius-edge | min dihedral (deg) | fibre length (mm) |",
            "|---|---|---|---|---|---|---|---|"] + rows + [""]


def make_report(evaluation_dir, output, loo_csv=None, title="Ligament modelling report",
                notes=(), size=(1200, 900), render=True, extra_sections=(), progress=None):
    """Write the report of an evaluation folder into `output`; returns a dict with the
    written files and the colour range of the renders."""
    say = progress or (lambda m: None)
    rpath = os.path.join(evaluation_dir, "results.json")
    if not os.path.isfile(rpath):
        raise ReportError("%s: no results.json (run ligament_evaluate.py first)" % evaluation_dir)
    with open(rpath, encoding="utf-8") as f:
        info = json.load(f)
    results = info["results"]
    os.makedirs(output, exist_ok=True)
    written = {}
    # one colour range over the whole report
    dfiles = [x["distance_file"] for r in results for x in r["ligaments"]
              if x.get("distance_file")]
    missing = [p for p in dfiles if not os.path.isfile(p)]
    if missing or not dfiles:
        raise ReportError("distance meshes missing: %s" % (", ".join(missing) or
                                                          "none listed in results.json"))
    crange = distance_range(dfiles)
    images = []
    fibre_renders = {}
    if render:
        from .evaluation import read_generated_landmarks
        for r in results:
            if not r.get("bones"):
                say("%s: no bone meshes recorded, no render" % r["subject"])
                continue
            gen_lms = os.path.join(r["generated"], "landmarks.csv")
            lms = read_generated_landmarks(gen_lms)[0] if os.path.isfile(gen_lms) else None
            truth = {}
            for p in r.get("truth_landmark_files") or []:
                truth.update(read_generated_landmarks(p)[0])
            name = "%s%s_render.png" % (r["subject"], "_" + r["condition"] if r["condition"]
                                        else "")
            path = os.path.join(output, name)
            fibres = {x["ligament"]: os.path.join(r["generated"], "%s_tets.vtu" % x["ligament"])
                      for x in r["ligaments"]} if r.get("generated") else {}
            drawn = []
            used = render_subject(path, r["bones"], {x["ligament"]: x["distance_file"]
                                              for x in r["ligaments"]},
                           lms, truth, size, crange,
                           title="%s %s: ligaments coloured by distance to truth%s"
                           % (r["subject"], r["condition"],
                              ", fibres magenta" if any(os.path.isfile(f)
                                                        for f in fibres.values()) else ""),
                           fibre_files=fibres, shown=drawn)
            fibre_renders[name] = drawn
            if abs(used[0] - crange[0]) > 1e-9 or abs(used[1] - crange[1]) > 1e-9:
                raise ReportError("render %s: colour range %s, distances %s" % (name, used, crange))
            images.append((r["subject"], r["condition"], name))
            written[name] = path
            say("rendered %s" % path)
    groups = []
    conds = list(dict.fromkeys(r["condition"] for r in results))
    ligs = list(dict.fromkeys(x["ligament"] for r in results for x in r["ligaments"]))
    for lig in ligs:
        for c in conds:
            vals = [_distances(x["distance_file"]) for r in results if r["condition"] == c
                    for x in r["ligaments"] if x["ligament"] == lig]
            if vals:
                groups.append(("%s %s" % (lig, c) if c else lig, np.concatenate(vals)))
    written["distances_boxplot.png"] = distance_boxplot(
        os.path.join(output, "distances_boxplot.png"), groups)
    series = []
    lm_csv = os.path.join(evaluation_dir, "landmarks.csv")
    if os.path.isfile(lm_csv):
        rows = _read_csv(lm_csv)
        for c in dict.fromkeys(r["condition"] for r in rows):
            series.append(("held-out %s" % c if c else "held-out",
                           [float(r["error_mm"]) for r in rows if r["condition"] == c]))
    if loo_csv:
        series.append(("leave-one-out", [float(r["error_mm"]) for r in _read_csv(loo_csv)]))
    if series:
        from .evaluation import PAPER
        written["landmark_errors.png"] = error_histogram(
            os.path.join(output, "landmark_errors.png"), series,
            reference=("paper: LOO mean %.0f mm" % PAPER["loo_landmark_error_mm"],
                       PAPER["loo_landmark_error_mm"]))
    say("plots: %s" % ", ".join(n for n in written if not n.endswith("_render.png")))
    md = ["# %s" % title, ""] + list(notes) + [""]
    for section in extra_sections:
        md += list(section) + [""]
    md += ["## Renders", "",
           "Bones grey, generated landmarks red (labelled), truth landmarks green, generated "
           "ligaments coloured by the distance of their vertices to the truth ligament "
           "(0 to %.2f mm, one range for every render)." % crange[1], ""]
    for subject, cond, name in images:
        md += ["![%s %s](%s)" % (subject, cond, name), ""]
    md += fe_section(results)
    md += ["## Distributions", "", "![distances](distances_boxplot.png)", ""]
    if "landmark_errors.png" in written:
        md += ["![landmark errors](landmark_errors.png)", ""]
    ev_md = os.path.join(evaluation_dir, "evaluation.md")
    if os.path.isfile(ev_md):
        with open(ev_md, encoding="utf-8") as f:
            body = f.read().splitlines()
        md += ["## Tables", ""] + ["#" + l if l.startswith("#") else l for l in body[1:]]
    text = "\n".join(md) + "\n"
    written["report.md"] = write_text(os.path.join(output, "report.md"), text)
    written["report.html"] = write_text(os.path.join(output, "report.html"), _md_to_html(text))
    written["report.json"] = os.path.join(output, "report.json")
    write_text(written["report.json"], json.dumps(
        {"color_range": list(crange), "distance_files": dfiles, "size": list(size),
         "images": [n for _, _, n in images], "fibres": fibre_renders,
         "files": sorted(os.path.basename(p) for p in written.values())}, indent=1) + "\n")
    return {"files": written, "color_range": crange}
