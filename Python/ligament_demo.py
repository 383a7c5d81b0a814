"""LigamentModeling main job: build every ligament of a definition between two bones.

    pvbatch Python/ligament_demo.py --output DIR [options]      (or ./setup.sh demo)

By default it runs on the built-in SYNTHETIC demo subject Data/demo/demo01 (radius, ulna and
IOM landmarks made by ligament_modeling.demo_bones; no real data needed) with the IOM
definition Data/iom_definition.json. For each ligament:

    LigamentSheet (bones + landmarks) -> ExtrudeLigament (thickness)
        -> TetrahedralizeLigament (if the plugin has it)

and writes into DIR (every file atomically: a temporary name in DIR, then os.replace):
    <LIG>_sheet.vtp, <LIG>_solid.vtp, <LIG>_tets.vtu      VTK XML, inline binary
    <LIG>.feb, <LIG>.inp                                  if FEBio / Abaqus writers exist
    <LIG>_perturbed_solid.vtp                             the ligament from perturbed landmarks
    metrics.csv, metrics.md                               one row per ligament
    perturbed_landmarks.csv                               the simulated labelling error
    run.json                                              inputs, options, filters found

When the MeshSimilarity filter is available, every landmark is moved by a simulated labelling
error (default 2 mm along the bone surface in a random direction, seeded) and the ligament
made from the moved landmarks is compared with the one from the exact landmarks (solid
surfaces; Mesh = perturbed, Reference = exact; the filter's default point-to-point distance).

Exit status: 0 all ligaments built; 1 a ligament failed (the others are still written, the
metrics table says which and why); 2 bad arguments or unreadable inputs.
"""

import argparse
import csv
import io
import json
import math
import os
import sys
import time
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

import ligament_modeling as lm  # noqa: E402
from ligament_modeling.definition import DefinitionError, load_definition  # noqa: E402
from ligament_modeling import landmarks as lmio  # noqa: E402

ROOT = lm.project_root()

METRIC_COLUMNS = [
    ("ligament", "ligament", ""),
    ("status", "status", ""),
    ("mode", "end points", ""),
    ("samples", "samples (intra x inter)", ""),
    ("width_a_mm", "width on BoneA", "mm"),
    ("width_b_mm", "width on BoneB", "mm"),
    ("length_mm", "length", "mm"),
    ("thickness_mm", "thickness", "mm"),
    ("sheet_area_mm2", "sheet area", "mm^2"),
    ("solid_volume_mm3", "solid volume", "mm^3"),
    ("tetrahedra", "tetrahedra", ""),
    ("min_radius_edge_ratio", "min radius-edge", ""),
    ("max_radius_edge_ratio", "max radius-edge", ""),
    ("hausdorff_mm", "Hausdorff", "mm"),
    ("mean_euclidean_mm", "mean Euclidean", "mm"),
    ("assd_mm", "ASSD", "mm"),
    ("rmssd_mm", "RMS SSD", "mm"),
    ("note", "note", ""),
]


def log(message):
    print("[demo] %s" % message, flush=True)


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="pvbatch Python/ligament_demo.py",
        description="Build the ligaments of a definition (default: the forearm IOM) between two "
                    "bone meshes and write sheets, solids, tetrahedral meshes and a metrics "
                    "table. Default input: the built-in SYNTHETIC demo subject Data/demo/demo01.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--output", required=True, help="folder for the results (created)")
    ap.add_argument("--definition", default=os.path.join(ROOT, "Data", "iom_definition.json"),
                    help="ligament definition JSON")
    ap.add_argument("--data", default=os.path.join(ROOT, "Data", "demo"),
                    help="folder with <subject>_<bone>.vtp and <subject>_landmarks.vtp")
    ap.add_argument("--subject", default="demo01", help="subject name in --data")
    ap.add_argument("--bone-a", help="BoneA mesh (.vtp), overrides --data/--subject")
    ap.add_argument("--bone-b", help="BoneB mesh (.vtp), overrides --data/--subject")
    ap.add_argument("--landmarks",
                    help="landmarks: .vtp with a string point array Label, or a landmark file "
                         "(.mrk.json, .fcsv, .json Scalismo, .pp, .csv label,x,y,z; "
                         "see docs/LandmarkFiles.md)")
    ap.add_argument("--ligaments", help="comma-separated subset, e.g. CB,AB (default all)")
    ap.add_argument("--labelling-error", type=float, default=2.0,
                    help="simulated landmark labelling error in mm for the similarity check "
                         "(0 disables it)")
    ap.add_argument("--seed", type=int, default=2009, help="seed of the labelling error")
    ap.add_argument("--max-radius-edge-ratio", type=float, default=None,
                    help="TetGen quality bound passed to TetrahedralizeLigament; None = the "
                         "filter's own default")
    ap.add_argument("--snap", choices=("on", "off"), default="on",
                    help="LigamentSheet SnapToBoneVertices: contact points on bone vertices "
                         "(on, for FE boundary conditions) or projected onto the bone surface")
    ap.add_argument("--threads", type=int, default=2,
                    help="threads for MeshSimilarity (the filter's NumberOfThreads)")
    return ap.parse_args(argv)


# ----------------------------------------------------------------------------------------
# files

def tmp_name(path):
    folder, name = os.path.split(os.path.abspath(path))
    base, ext = os.path.splitext(name)
    return os.path.join(folder, ".%s.tmp-%d%s" % (base, os.getpid(), ext))


def write_text(path, text):
    tmp = tmp_name(path)
    try:
        with open(tmp, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def save_data(simple, path, proxy, xml=True, **props):
    """Write proxy's output into a temporary name in the same folder, then os.replace.
    XML files in inline binary mode; props are set on the writer where it has them."""
    tmp = tmp_name(path)
    writer = None
    try:
        writer = simple.CreateWriter(tmp, proxy)
        if writer is None:
            raise lm.LigamentError("no ParaView writer for %s" % path)
        names = writer.ListProperties()
        if xml:
            writer.DataMode = "Binary"
        for key, value in props.items():
            if key in names:
                writer.SetPropertyWithName(key, value)
        lm.update(writer, "writing %s" % os.path.basename(path))
        if not os.path.exists(tmp) or os.path.getsize(tmp) == 0:
            raise lm.LigamentError("writing %s failed (no output written)" % path)
        os.replace(tmp, path)
    finally:
        if writer is not None:
            simple.Delete(writer)
        if os.path.exists(tmp):
            os.remove(tmp)
    return path


def writer_for(proxy, path):
    """Does ParaView have a writer for this proxy's data and the extension of path?"""
    import re
    from paraview import servermanager
    factory = servermanager.vtkSMProxyManager.GetProxyManager().GetWriterFactory()
    factory.UpdateAvailableWriters()
    types = factory.GetSupportedFileTypes(proxy.SMProxy, 0) or ""
    ext = os.path.splitext(path)[1].lstrip(".")
    return re.search(r"\*\.%s\b" % re.escape(ext), types, re.I) is not None


# ----------------------------------------------------------------------------------------
# inputs

def read_polydata(simple, path, what):
    if not os.path.isfile(path):
        raise InputError("%s not found: %s" % (what, path))
    if not path.lower().endswith(".vtp"):
        raise InputError("%s must be a .vtp file: %s" % (what, path))
    reader = simple.XMLPolyDataReader(FileName=[path])
    try:
        data = lm.fetch(reader, "reading %s %s" % (what, path))
    except lm.LigamentError as e:
        raise InputError("%s; is it a complete VTK XML PolyData file?" % e)
    if data.GetNumberOfPoints() == 0:
        # the XML reader reports parse errors while the proxy is created, before lm.fetch
        # observes it: they are printed above, this says which input
        raise InputError("%s has no points: %s is empty, truncated or not a VTK XML PolyData "
                         "file (see the reader's errors above); give a complete .vtp file"
                         % (what, path))
    return reader, data


def check_bone(data, what, path):
    """Bad bones are bad input (exit 2, nothing written), found before any ligament is built:
    the checks of the filters' requireBoneSurface (Filters/Core/MeshChecks) that need no
    topology: triangles present, finite coordinates in millimetres."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    if data.GetNumberOfPolys() == 0:
        raise InputError("%s has no triangles (%d points, %d cells of other types): %s; give a "
                         "triangle surface" % (what, data.GetNumberOfPoints(),
                                               data.GetNumberOfCells(), path))
    p = vtk_to_numpy(data.GetPoints().GetData()).astype(float)
    bad = np.nonzero(~np.isfinite(p).all(axis=1))[0]
    if len(bad):
        raise InputError("%s: point %d has a non-finite coordinate (NaN or Inf): %s; fix or "
                         "remove it" % (what, bad[0], path))
    extent = float((p.max(axis=0) - p.min(axis=0)).max())
    if np.abs(p).max() > 1e6:
        raise InputError("%s: coordinates up to %g mm from the origin (limit 1e6 mm): %s is "
                         "not in millimetres of a patient frame" % (what, np.abs(p).max(), path))
    if extent < 10.0:
        raise InputError("%s: the bone is only %g units long in its largest extent: %s looks "
                         "like metres (scale by 1000) or centimetres (scale by 10); scale it "
                         "to millimetres" % (what, extent, path))
    if extent > 3000.0:
        raise InputError("%s: the bone is %g units long, larger than any bone in millimetres: "
                         "%s looks like micrometres (scale by 0.001)" % (what, extent, path))


def landmark_polydata(labels, points):
    from vtkmodules.vtkCommonCore import vtkPoints, vtkStringArray
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    verts = vtkCellArray()
    arr = vtkStringArray()
    arr.SetName("Label")
    for i, (label, p) in enumerate(zip(labels, points)):
        pts.InsertNextPoint(*[float(v) for v in p])
        verts.InsertNextCell(1)
        verts.InsertCellPoint(i)
        arr.InsertNextValue(label)
    pd.SetPoints(pts)
    pd.SetVerts(verts)
    pd.GetPointData().AddArray(arr)
    return pd


def producer(simple, data):
    p = simple.TrivialProducer()
    p.GetClientSideObject().SetOutput(data)
    p.UpdatePipeline()
    return p


def read_landmarks(simple, path):
    """Returns (proxy, {label: (x, y, z)})."""
    if not os.path.isfile(path):
        raise InputError("landmarks not found: %s" % path)
    if not path.lower().endswith(".vtp"):
        # .mrk.json, .fcsv, .json (Scalismo), .pp, .csv: ligament_modeling.landmarks
        try:
            points = lmio.read_landmarks(path)
        except lmio.LandmarkError as e:
            raise InputError(str(e))
        data = landmark_polydata(list(points), list(points.values()))
        return producer(simple, data), points
    reader, data = read_polydata(simple, path, "landmarks")
    arr = data.GetPointData().GetAbstractArray("Label")
    if arr is None or arr.GetClassName() != "vtkStringArray":
        raise InputError("%s: no string point array named Label" % path)
    pts = {arr.GetValue(i): data.GetPoint(i) for i in range(data.GetNumberOfPoints())}
    return reader, pts


class InputError(lm.LigamentError):
    """Bad command line or unreadable input: exit status 2."""


# ----------------------------------------------------------------------------------------
# labelling error

def perturb_landmarks(bones, landmark_points, definition, error_mm, seed):
    """Move each landmark by error_mm along its bone's surface in a random direction (seeded
    per label, so the result does not depend on the order), then back onto the surface.
    Returns {label: (point, actual displacement)}."""
    import numpy as np
    from vtkmodules.vtkCommonCore import reference
    from vtkmodules.vtkCommonDataModel import vtkCellLocator
    from vtkmodules.vtkFiltersCore import vtkTriangleFilter

    locators = {}
    for role, data in bones.items():
        tri = vtkTriangleFilter()
        tri.SetInputData(data)
        tri.Update()
        surf = tri.GetOutput()
        loc = vtkCellLocator()
        loc.SetDataSet(surf)
        loc.BuildLocator()
        locators[role] = (loc, surf)

    def closest(role, p):
        loc, surf = locators[role]
        c = [0.0, 0.0, 0.0]
        cid, sub, d2 = reference(0), reference(0), reference(0.0)
        loc.FindClosestPoint([float(v) for v in p], c, cid, sub, d2)
        cell = surf.GetCell(int(cid))
        a, b, q = (np.array(cell.GetPoints().GetPoint(i)) for i in range(3))
        n = np.cross(b - a, q - a)
        n /= np.linalg.norm(n)
        return np.array(c), n

    bone_of = {lmk.label: lmk.bone for lig in definition.ligaments for lmk in lig.landmarks}
    out = {}
    for label, p in landmark_points.items():
        if label not in bone_of:
            continue
        rng = np.random.default_rng([int(seed), zlib.crc32(label.encode("utf-8"))])
        c, n = closest(bone_of[label], p)
        v = rng.normal(size=3)
        v -= (v @ n) * n                       # tangent to the bone surface
        v /= np.linalg.norm(v)
        q = np.array(p, float)
        step = error_mm / 4.0                  # follow the surface in four steps
        for _ in range(4):
            q, n2 = closest(bone_of[label], q + step * v)
            v -= (v @ n2) * n2
            v /= np.linalg.norm(v)
        out[label] = (tuple(float(x) for x in q), float(np.linalg.norm(q - np.array(p))))
    return out


# ----------------------------------------------------------------------------------------
# metrics helpers

def field(data, name):
    fd = data.GetFieldData()
    arr = fd.GetAbstractArray(name) if fd is not None else None
    if arr is None or arr.GetNumberOfTuples() == 0:
        return None
    if arr.IsA("vtkStringArray"):
        return arr.GetValue(0)
    return float(arr.GetComponent(0, 0))


def radius_edge_ratios(grid):
    """Circumradius / shortest edge of every tetrahedron (numpy), for grids whose field data
    lacks the ratios."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    if grid.GetNumberOfCells() == 0:
        return np.zeros(0)
    pts = vtk_to_numpy(grid.GetPoints().GetData()).astype(float)
    types = vtk_to_numpy(grid.GetCellTypesArray())
    conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray())
    offs = vtk_to_numpy(grid.GetCells().GetOffsetsArray())
    tets = np.array([conn[offs[i]:offs[i] + 4] for i in np.nonzero(types == 10)[0]])
    if len(tets) == 0:
        return np.zeros(0)
    a, b, c, d = (pts[tets[:, i]] for i in range(4))
    ba, ca, da = b - a, c - a, d - a
    num = (np.einsum("ij,ij->i", ba, ba)[:, None] * np.cross(ca, da)
           + np.einsum("ij,ij->i", ca, ca)[:, None] * np.cross(da, ba)
           + np.einsum("ij,ij->i", da, da)[:, None] * np.cross(ba, ca))
    den = 2.0 * np.einsum("ij,ij->i", ba, np.cross(ca, da))
    r = np.linalg.norm(num, axis=1) / np.abs(den)
    edges = [b - a, c - a, d - a, c - b, d - b, d - c]
    emin = np.min([np.linalg.norm(e, axis=1) for e in edges], axis=0)
    return r / emin


def fetch_with_warnings(proxy, what):
    """lm.fetch(), also collecting the filter's own VTK warnings (returned, and so not printed
    as console WARN lines; the job prints them as progress lines and notes)."""
    from vtkmodules.util.vtkConstants import VTK_STRING
    warnings = []

    def on_warning(obj, event, data=None):
        warnings.append(lm._strip_vtk_prefix(str(data)) if data is not None else "warning")

    on_warning.CallDataType = VTK_STRING
    obj = proxy.GetClientSideObject()
    tag = obj.AddObserver("WarningEvent", on_warning)
    try:
        data = lm.fetch(proxy, what)
    finally:
        obj.RemoveObserver(tag)
    return data, warnings


def fmt(v, digits=3):
    if v is None or v == "":
        return ""
    if isinstance(v, float):
        if math.isnan(v):
            return ""
        return ("%%.%dg" % (digits + 3)) % v if abs(v) >= 1000 else ("%%.%df" % digits) % v
    return str(v)


# ----------------------------------------------------------------------------------------
# the job

class Job:
    def __init__(self, args):
        self.args = args
        self.out = os.path.abspath(args.output)

    def setup(self):
        args = self.args
        try:
            self.definition = load_definition(args.definition)
        except DefinitionError as e:
            raise InputError(str(e))
        names = self.definition.names()
        self.ligaments = self.definition.ligaments
        if args.ligaments:
            wanted = [s.strip() for s in args.ligaments.split(",") if s.strip()]
            unknown = [w for w in wanted if w not in names]
            if unknown:
                raise InputError("--ligaments: unknown %s (the definition has %s)"
                                 % (", ".join(unknown), ", ".join(names)))
            self.ligaments = [l for l in self.ligaments if l.name in wanted]
        bones = self.definition.bones
        self.paths = {
            "BoneA": args.bone_a or os.path.join(args.data, "%s_%s.vtp" % (args.subject,
                                                                           bones["BoneA"])),
            "BoneB": args.bone_b or os.path.join(args.data, "%s_%s.vtp" % (args.subject,
                                                                           bones["BoneB"])),
            "Landmarks": args.landmarks or os.path.join(args.data,
                                                        "%s_landmarks.vtp" % args.subject),
        }
        try:
            os.makedirs(self.out, exist_ok=True)
        except OSError as e:
            raise InputError("cannot create the output folder %s: %s" % (self.out, e.strerror))
        if not os.access(self.out, os.W_OK):
            raise InputError("output folder %s is not writable" % self.out)

        lm.load_plugin()
        from paraview import simple
        self.simple = simple
        if not hasattr(simple, "LigamentSheet") or not hasattr(simple, "ExtrudeLigament"):
            raise lm.LigamentError("the LigamentModeling plugin at %s lacks LigamentSheet or "
                                   "ExtrudeLigament: rebuild it from this source tree"
                                   % lm.plugin_path())
        self.has_tets = hasattr(simple, "TetrahedralizeLigament")
        self.has_similarity = hasattr(simple, "MeshSimilarity") and args.labelling_error > 0
        log("plugin %s" % lm.plugin_path())
        log("filters: LigamentSheet, ExtrudeLigament%s%s"
            % (", TetrahedralizeLigament" if self.has_tets else " (no TetrahedralizeLigament: "
               "no tetrahedral meshes)",
               ", MeshSimilarity" if hasattr(simple, "MeshSimilarity")
               else " (no MeshSimilarity: no similarity metrics)"))
        log("definition %s: %s" % (self.definition.path, ", ".join(l.name for l in self.ligaments)))
        self.bone_proxies, self.bone_data = {}, {}
        for role in ("BoneA", "BoneB"):
            proxy, data = read_polydata(simple, self.paths[role],
                                        "%s (%s)" % (role, bones[role]))
            check_bone(data, "%s (%s)" % (role, bones[role]), self.paths[role])
            self.bone_proxies[role], self.bone_data[role] = proxy, data
            log("%s = %s: %s (%d vertices, %d cells)" % (role, bones[role], self.paths[role],
                                                          data.GetNumberOfPoints(),
                                                          data.GetNumberOfCells()))
        self.landmarks, self.landmark_points = read_landmarks(simple, self.paths["Landmarks"])
        needed = [l for lig in self.ligaments for l in lig.labels()]
        missing = [l for l in needed if l not in self.landmark_points]
        if missing:
            raise InputError("%s lacks the landmarks %s needed by the definition"
                             % (self.paths["Landmarks"], ", ".join(missing)))
        log("landmarks %s: %d points" % (self.paths["Landmarks"], len(self.landmark_points)))
        self.perturbed_proxy = None
        if self.has_similarity:
            moved = perturb_landmarks(self.bone_data, self.landmark_points, self.definition,
                                      self.args.labelling_error, self.args.seed)
            labels = list(self.landmark_points)
            pts = [moved[l][0] if l in moved else self.landmark_points[l] for l in labels]
            self.perturbed_proxy = producer(simple, landmark_polydata(labels, pts))
            lines = ["label,x,y,z,displacement_mm"]
            for l in labels:
                if l in moved:
                    p, d = moved[l]
                    lines.append("%s,%.6f,%.6f,%.6f,%.4f" % (l, p[0], p[1], p[2], d))
            write_text(os.path.join(self.out, "perturbed_landmarks.csv"), "\n".join(lines) + "\n")
            disp = [moved[l][1] for l in moved]
            log("simulated labelling error: %.1f mm along the bone surface, seed %d "
                "(actual displacement %.2f to %.2f mm) -> perturbed_landmarks.csv"
                % (self.args.labelling_error, self.args.seed, min(disp), max(disp)))

    def sheet(self, lig, landmarks, snap=True):
        s = self.simple
        props = dict(BoneA=self.bone_proxies["BoneA"], BoneB=self.bone_proxies["BoneB"],
                     Landmarks=landmarks, LigamentName=lig.name,
                     EndPointMode=lig.end_point_mode, IntraBoneSamples=lig.intra_samples,
                     InterBoneSamples=lig.inter_samples, SnapToBoneVertices=int(bool(snap)),
                     ComputeBoneAxes=1)
        if lig.end_point_mode == 0:
            props.update(BoneALandmark1=lig.landmark("BoneA1").label,
                         BoneALandmark2=lig.landmark("BoneA2").label,
                         BoneBLandmark1=lig.landmark("BoneB1").label,
                         BoneBLandmark2=lig.landmark("BoneB2").label)
        else:
            props.update(BoneAMidLandmark=lig.landmark("BoneAMid").label,
                         BoneBMidLandmark=lig.landmark("BoneBMid").label,
                         BoneAWidth=lig.width_a, BoneBWidth=lig.width_b)
        return s.LigamentSheet(**props)

    def tetrahedralize(self, solid):
        s = self.simple
        tets = s.TetrahedralizeLigament(Input=solid)
        if self.args.max_radius_edge_ratio is not None:
            names = tets.ListProperties()
            for cand in ("MaxRadiusEdgeRatio", "RadiusEdgeRatio", "QualityBound"):
                if cand in names:
                    tets.SetPropertyWithName(cand, self.args.max_radius_edge_ratio)
                    break
            else:
                raise InputError("TetrahedralizeLigament has no radius-edge ratio property "
                                 "(properties: %s)" % ", ".join(names))
        return tets

    def build(self, lig):
        """Build one ligament; returns its metrics row."""
        s = self.simple
        row = {"ligament": lig.name, "mode": lig.mode, "thickness_mm": lig.thickness,
               "samples": "%dx%d" % (lig.intra_samples, lig.inter_samples),
               "status": "ok", "note": ""}
        t0 = time.time()
        snap = self.args.snap == "on"
        sheet = self.sheet(lig, self.landmarks, snap)
        sd, warnings = fetch_with_warnings(sheet, "LigamentSheet %s" % lig.name)
        for w in warnings:
            log("%s: warning: %s" % (lig.name, w))
        used = sd.GetFieldData().GetArray("IntraBoneSamples")
        if used is not None:  # the samples LigamentSheet used (fewer on coarse bones)
            row["samples"] = "%dx%d" % (int(used.GetValue(0)), lig.inter_samples)
        row["note"] = "; ".join(warnings)
        row.update(width_a_mm=field(sd, "WidthA"), width_b_mm=field(sd, "WidthB"),
                   length_mm=field(sd, "Length"))
        save_data(s, os.path.join(self.out, "%s_sheet.vtp" % lig.name), sheet)
        log("%s: sheet %d points, %d triangles, width %.1f / %.1f mm, length %.1f mm"
            % (lig.name, sd.GetNumberOfPoints(), sd.GetNumberOfCells(), row["width_a_mm"],
               row["width_b_mm"], row["length_mm"]))

        solid = s.ExtrudeLigament(Input=sheet, Thickness=lig.thickness)
        so = lm.fetch(solid, "ExtrudeLigament %s" % lig.name)
        row.update(sheet_area_mm2=field(so, "SheetArea"), solid_volume_mm3=field(so, "Volume"))
        save_data(s, os.path.join(self.out, "%s_solid.vtp" % lig.name), solid)
        log("%s: solid %.1f mm thick, area %.1f mm^2, volume %.1f mm^3"
            % (lig.name, lig.thickness, row["sheet_area_mm2"], row["solid_volume_mm3"]))

        if self.has_tets:
            tets = self.tetrahedralize(solid)
            td = lm.fetch(tets, "TetrahedralizeLigament %s" % lig.name)
            ntet = field(td, "NumberOfTetrahedra")
            rmin, rmax = field(td, "MinRadiusEdgeRatio"), field(td, "MaxRadiusEdgeRatio")
            if ntet is None or rmin is None or rmax is None:
                ratios = radius_edge_ratios(td)
                ntet = len(ratios) if ntet is None else ntet
                if len(ratios):
                    rmin = float(ratios.min()) if rmin is None else rmin
                    rmax = float(ratios.max()) if rmax is None else rmax
            row.update(tetrahedra=int(ntet), min_radius_edge_ratio=rmin,
                       max_radius_edge_ratio=rmax)
            save_data(s, os.path.join(self.out, "%s_tets.vtu" % lig.name), tets)
            written = ["%s_tets.vtu" % lig.name]
            for ext in (".feb", ".inp"):
                path = os.path.join(self.out, lig.name + ext)
                if writer_for(tets, path):
                    save_data(s, path, tets, xml=False, BoneAName=self.definition.bones["BoneA"],
                              BoneBName=self.definition.bones["BoneB"], PartName=lig.name)
                    written.append(os.path.basename(path))
            log("%s: %d tetrahedra, radius-edge ratio %s..%s -> %s"
                % (lig.name, int(ntet), fmt(rmin), fmt(rmax), ", ".join(written)))

        if self.has_similarity:
            try:
                self.similarity(lig, solid, row)
            except lm.LigamentError as e:
                row["note"] = "; ".join(filter(None, [row["note"],
                                                      "similarity not computed: %s" % e]))
                log("%s: warning: %s" % (lig.name, row["note"]))
        log("%s: done in %.1f s" % (lig.name, time.time() - t0))
        return row

    def similarity(self, lig, solid, row):
        s = self.simple
        psheet = self.sheet(lig, self.perturbed_proxy, self.args.snap == "on")
        _, warnings = fetch_with_warnings(psheet, "LigamentSheet %s (perturbed landmarks)"
                                          % lig.name)
        for w in warnings:
            log("%s: warning (perturbed landmarks): %s" % (lig.name, w))
        psolid = s.ExtrudeLigament(Input=psheet, Thickness=lig.thickness)
        lm.update(psolid, "ExtrudeLigament %s (perturbed landmarks)" % lig.name)
        save_data(s, os.path.join(self.out, "%s_perturbed_solid.vtp" % lig.name), psolid)
        sim = s.MeshSimilarity(Mesh=psolid, Reference=solid)
        if "NumberOfThreads" in sim.ListProperties():
            sim.NumberOfThreads = max(1, self.args.threads)
        sd = lm.fetch(sim, "MeshSimilarity %s" % lig.name)
        row.update(hausdorff_mm=field(sd, "HausdorffDistance"),
                   mean_euclidean_mm=field(sd, "MeanEuclideanDistance"),
                   assd_mm=field(sd, "AverageSymmetricSurfaceDistance"),
                   rmssd_mm=field(sd, "RMSSymmetricSurfaceDistance"))
        log("%s: %.1f mm labelling error -> Hausdorff %s, mean %s, ASSD %s, RMS %s mm"
            % (lig.name, self.args.labelling_error, fmt(row["hausdorff_mm"], 2),
               fmt(row["mean_euclidean_mm"], 2), fmt(row["assd_mm"], 2),
               fmt(row["rmssd_mm"], 2)))

    def write_tables(self, rows):
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow([c[0] for c in METRIC_COLUMNS])
        for r in rows:
            w.writerow([fmt(r.get(c[0]), 4) for c in METRIC_COLUMNS])
        write_text(os.path.join(self.out, "metrics.csv"), buf.getvalue())

        bones = self.definition.bones
        head = []
        for key, title, unit in METRIC_COLUMNS:
            title = title.replace("BoneA", bones["BoneA"]).replace("BoneB", bones["BoneB"])
            head.append("%s (%s)" % (title, unit) if unit else title)
        md = ["# Ligament metrics: %s" % self.args.subject if not (self.args.bone_a or
                                                                  self.args.bone_b)
              else "# Ligament metrics", ""]
        md.append("Definition `%s`; BoneA = %s (`%s`), BoneB = %s (`%s`), landmarks `%s`."
                  % (os.path.basename(self.definition.path), bones["BoneA"],
                     os.path.basename(self.paths["BoneA"]), bones["BoneB"],
                     os.path.basename(self.paths["BoneB"]),
                     os.path.basename(self.paths["Landmarks"])))
        if os.path.abspath(self.paths["BoneA"]).startswith(os.path.join(ROOT, "Data", "demo")):
            md.append("The demo bones are SYNTHETIC (ligament_modeling.demo_bones).")
        if self.has_similarity:
            md.append("Similarity: ligament from landmarks moved by a simulated %.1f mm "
                      "labelling error (seed %d) against the one from the exact landmarks "
                      "(solid surfaces, MeshSimilarity defaults)."
                      % (self.args.labelling_error, self.args.seed))
        else:
            md.append("Similarity: not computed (%s)." % (
                "MeshSimilarity filter not available" if self.args.labelling_error > 0
                else "--labelling-error 0"))
        if not self.has_tets:
            md.append("Tetrahedral meshes: not made (TetrahedralizeLigament filter not "
                      "available).")
        md += ["", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for r in rows:
            md.append("| " + " | ".join((fmt(r.get(c[0]), 2) or
                                          ("" if c[0] == "note" else "n/a")).replace("|", "/")
                                         for c in METRIC_COLUMNS) + " |")
        write_text(os.path.join(self.out, "metrics.md"), "\n".join(md) + "\n")

    def run(self):
        t0 = time.time()
        self.setup()
        rows, failed = [], []
        for lig in self.ligaments:
            try:
                rows.append(self.build(lig))
            except lm.LigamentError as e:
                failed.append(lig.name)
                log("%s: FAILED: %s" % (lig.name, e))
                rows.append({"ligament": lig.name, "mode": lig.mode, "status": "failed",
                             "thickness_mm": lig.thickness, "note": str(e)})
        self.write_tables(rows)
        info = {"definition": self.definition.path, "inputs": self.paths,
                "options": vars(self.args), "plugin": lm.plugin_path(),
                "tetrahedralize": self.has_tets, "similarity": self.has_similarity,
                "failed": failed, "seconds": round(time.time() - t0, 2)}
        write_text(os.path.join(self.out, "run.json"), json.dumps(info, indent=2) + "\n")
        log("wrote metrics.csv, metrics.md, run.json in %s (%.1f s)"
            % (self.out, time.time() - t0))
        if failed:
            raise lm.LigamentError("%d of %d ligaments failed: %s (see metrics.md)"
                                   % (len(failed), len(rows), ", ".join(failed)))


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        Job(args).run()
    except InputError as e:
        print("[demo] error: %s" % e, file=sys.stderr, flush=True)
        return 2
    except lm.LigamentError as e:
        print("[demo] error: %s" % e, file=sys.stderr, flush=True)
        return 1
    except KeyboardInterrupt:
        print("[demo] error: interrupted", file=sys.stderr, flush=True)
        return 130
    except Exception as e:  # a bug: say so, with the details for the report
        import traceback
        traceback.print_exc()
        print("[demo] error: internal error %s: %s (please report it with the lines above)"
              % (type(e).__name__, e), file=sys.stderr, flush=True)
        return 1
    log("finished")
    return 0


if __name__ == "__main__":
    status = main()
    if status:  # no sys.exit on success: pvbatch under MPI must finalize
        sys.exit(status)
