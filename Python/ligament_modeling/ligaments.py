"""Building the ligaments of a definition between two bones, and their files (pvpython/pvbatch).

Shared by the main job (Python/ligament_demo.py) and the patient pipeline
(ligament_modeling.pipeline). For one ligament of a definition::

    LigamentSheet (bones + landmarks) -> ExtrudeLigament (thickness)
        -> TetrahedralizeLigament -> FEBio .feb / Abaqus .inp writers

written into a folder as ``<LIG>_sheet.vtp``, ``<LIG>_solid.vtp``, ``<LIG>_tets.vtu`` (VTK XML,
inline binary), ``<LIG>.feb``, ``<LIG>.inp`` (every file atomically, ligament_modeling.files),
and one metrics row per ligament (widths, length, area, volume, tetrahedra and their quality),
written as ``metrics.csv`` and ``metrics.md`` by write_metrics(). With the default contact mode
the bones with every ligament's contact vertices are written as ``<bone>_refined.vtp``
(write_refined_bones()).

    import ligament_modeling as lm
    from ligament_modeling.ligaments import LigamentBuilder, read_polydata, read_landmarks
    lm.load_plugin(); from paraview import simple
    radius, _ = read_polydata(simple, "radius.vtp", "radius")
    ...
    builder = LigamentBuilder(simple, {"BoneA": radius, "BoneB": ulna}, landmarks_proxy,
                              definition, "out")
    row, solid = builder.build(definition.ligament("CB"))
"""

import csv
import io
import math
import os
import time

from . import Interrupted, LigamentError, fetch
from . import landmarks as lmio
from .files import save_data, write_text, writer_for

__all__ = ["InputError", "Interrupted", "MESH_EXTENSIONS", "METRIC_COLUMNS", "FE_MODELS",
           "fe_model_value", "read_polydata",
           "landmark_polydata", "producer", "read_landmarks", "field", "radius_edge_ratios",
           "fetch_with_warnings", "fmt", "LigamentBuilder", "write_metrics", "select_ligaments"]

# Surface formats read through ParaView's readers (lower case, with the dot).
MESH_EXTENSIONS = (".vtp", ".vtk", ".stl", ".ply", ".obj")

METRIC_COLUMNS = [
    ("ligament", "ligament", ""),
    ("status", "status", ""),
    ("mode", "end points", ""),
    ("samples", "samples (intra x inter)", ""),
    ("width_a_mm", "width on BoneA", "mm"),
    ("width_b_mm", "width on BoneB", "mm"),
    ("length_mm", "length", "mm"),
    ("thickness_mm", "thickness", "mm"),
    ("thickness_measured_mm", "measured thickness", "mm"),
    ("sheet_area_mm2", "sheet area", "mm^2"),
    ("solid_volume_mm3", "solid volume", "mm^3"),
    ("tetrahedra", "tetrahedra", ""),
    ("min_radius_edge_ratio", "min radius-edge", ""),
    ("max_radius_edge_ratio", "max radius-edge", ""),
    ("share_above_bound_pct", "tets above the radius-edge bound", "%"),
    ("min_dihedral_deg", "min dihedral", "deg"),
    ("fiber_length_mm", "fibre length", "mm"),
    ("hausdorff_mm", "Hausdorff", "mm"),
    ("mean_euclidean_mm", "mean Euclidean", "mm"),
    ("assd_mm", "ASSD", "mm"),
    ("rmssd_mm", "RMS SSD", "mm"),
    ("note", "note", ""),
]


# --fe-model of the command-line tools: the FE writers' FEModel property.
FE_MODELS = ("mesh", "static")
DEFAULT_FE_MODEL = "static"


def fe_model_value(fe_model):
    """"mesh" / "static" (None: DEFAULT_FE_MODEL) -> the writers' FEModel value (0 / 1)."""
    m = (fe_model or DEFAULT_FE_MODEL).strip().lower()
    if m not in FE_MODELS:
        raise InputError("--fe-model: unknown %r (mesh or static)" % fe_model)
    return FE_MODELS.index(m)


class InputError(LigamentError):
    """Bad command line or unreadable / unusable input: exit status 2 of the tools."""


# ----------------------------------------------------------------------------------------
# inputs

def read_polydata(simple, path, what, extensions=(".vtp",)):
    """Read a surface mesh with ParaView's readers: (proxy, vtkPolyData). .vtp with the XML
    reader; the other MESH_EXTENSIONS (when allowed by `extensions`) through OpenDataFile,
    ExtractSurface and Triangulate. Raises InputError when missing, unreadable or empty."""
    if not os.path.isfile(path):
        raise InputError("%s not found: %s" % (what, path))
    low = path.lower()
    if not low.endswith(tuple(extensions)):
        if tuple(extensions) == (".vtp",):
            raise InputError("%s must be a .vtp file: %s" % (what, path))
        raise InputError("%s must be one of %s: %s" % (what, ", ".join(extensions), path))
    if low.endswith(".vtp"):
        reader = simple.XMLPolyDataReader(FileName=[path])
    else:
        try:
            src = simple.OpenDataFile(path)
        except RuntimeError as e:  # paraview.simple: "File not readable. No reader found ..."
            raise InputError("%s: ParaView cannot read %s (%s); give a complete, readable mesh "
                             "file in its place" % (what, path, str(e).strip()))
        if src is None:
            raise InputError("%s: ParaView has no reader for %s" % (what, path))
        reader = simple.Triangulate(Input=simple.ExtractSurface(Input=src))
    try:
        data = fetch(reader, "reading %s %s" % (what, path))
    except LigamentError as e:
        raise InputError("%s; give a complete, readable mesh file in place of %s" % (e, path))
    if data.GetNumberOfPoints() == 0:
        # the XML reader reports parse errors while the proxy is created, before fetch()
        # observes it: they are printed above, this says which input
        kind = "VTK XML PolyData (.vtp)" if low.endswith(".vtp") else os.path.splitext(low)[1]
        raise InputError("%s has no points: %s is empty, truncated or not a %s file (see the "
                         "reader's errors above, e.g. XML parse errors); give a complete %s file"
                         % (what, path, kind, kind))
    return reader, data


from .bones import check_bone  # noqa: E402,F401  (the bone checks: bones.py, Check Bone)


def landmark_polydata(labels, points):
    """Vertex point set with a string point array Label."""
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
    """A source proxy serving an in-memory data object (polydata, unstructured grid, or a
    multiblock of those): a TrivialProducer in the builtin session; connected to a pvserver,
    a Programmable Source that rebuilds the data on the server from its VTK XML text (inline
    binary, in the script), so nothing relies on an object in the client process."""
    from . import is_remote, local_output, update, _local_object
    if is_remote():
        p = _remote_producer(simple, data)
    else:
        p = simple.TrivialProducer()
        _local_object(p).SetOutput(data)
    update(p, "producer")
    return p


_XML_READERS = {"vtkPolyData": "vtkXMLPolyDataReader",
                "vtkUnstructuredGrid": "vtkXMLUnstructuredGridReader"}


def _xml_text(data):
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter, vtkXMLUnstructuredGridWriter
    cls = data.GetClassName()
    if cls not in _XML_READERS:
        raise LigamentError("no remote producer for a %s" % cls)
    w = vtkXMLPolyDataWriter() if cls == "vtkPolyData" else vtkXMLUnstructuredGridWriter()
    w.SetDataModeToBinary()   # inline base64: the XML is plain text
    w.WriteToOutputStringOn()
    w.SetInputData(data)
    w.Write()
    return cls, w.GetOutputString()


def _remote_producer(simple, data):
    if data.IsA("vtkMultiBlockDataSet"):
        blocks = [_xml_text(data.GetBlock(i)) for i in range(data.GetNumberOfBlocks())]
        kind = "vtkMultiblockDataSet"
    else:
        blocks = [_xml_text(data)]
        kind = blocks[0][0]
    script = """
from vtkmodules import vtkIOXML
from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
BLOCKS = %r
READERS = %r
def read(cls, text):
    r = getattr(vtkIOXML, READERS[cls])()
    r.ReadFromInputStringOn()
    r.SetInputString(text)
    r.Update()
    return r.GetOutputDataObject(0)
out = self.GetOutputDataObject(0)
if %r:
    mb = vtkMultiBlockDataSet()
    for i, (cls, text) in enumerate(BLOCKS):
        mb.SetBlock(i, read(cls, text))
    out.ShallowCopy(mb)
else:
    out.ShallowCopy(read(*BLOCKS[0]))
""" % (blocks, _XML_READERS, kind == "vtkMultiblockDataSet")
    return simple.ProgrammableSource(OutputDataSetType=kind, Script=script)


def read_landmarks(simple, path):
    """Returns (proxy, {label: (x, y, z)}) of a landmark file (.mrk.json, .fcsv, Scalismo
    .json, .pp, .csv: the plugin's LandmarkReader) or a .vtp point set with a Label array.
    Duplicate labels are refused."""
    if not os.path.isfile(path):
        raise InputError("landmarks not found: %s" % path)
    if not path.lower().endswith(".vtp"):
        reader = simple.LandmarkReader(FileName=path)
        try:
            data = fetch(reader, "reading landmarks %s" % path)
        except LigamentError as e:
            raise InputError(lmio._filter_message(e))
        return reader, lmio.labelled_points(data)
    reader, data = read_polydata(simple, path, "landmarks")
    arr = data.GetPointData().GetAbstractArray("Label")
    if arr is None or arr.GetClassName() != "vtkStringArray":
        raise InputError("%s: no string point array named Label" % path)
    labels = [arr.GetValue(i) for i in range(data.GetNumberOfPoints())]
    dup = sorted({l for l in labels if labels.count(l) > 1})
    if dup:
        raise InputError("%s: duplicate landmark labels %s" % (path, ", ".join(dup)))
    pts = {l: data.GetPoint(i) for i, l in enumerate(labels)}
    return reader, pts


def select_ligaments(definition, wanted, option="--ligaments"):
    """The definition's ligaments named in `wanted` (a list or a comma-separated string; None
    = all), in definition order. Unknown names raise InputError listing the known ones."""
    if not wanted:
        return list(definition.ligaments)
    if isinstance(wanted, str):
        wanted = [s.strip() for s in wanted.split(",") if s.strip()]
    names = definition.names()
    unknown = [w for w in wanted if w not in names]
    if unknown:
        raise InputError("%s: unknown %s (the definition has %s)"
                         % (option, ", ".join(unknown), ", ".join(names)))
    return [l for l in definition.ligaments if l.name in wanted]


# ----------------------------------------------------------------------------------------
# metrics helpers

def field(data, name):
    """First value of a field-data array (string or number), None when absent."""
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
    """fetch(), also collecting the filter's own warnings (returned, and so not printed as
    console WARN lines; the tools print them as progress lines and notes)."""
    warnings = []
    data = fetch(proxy, what, warnings=warnings)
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
# building

CONTACT_MODES = {"insert": 0, "snap": 1, "project": 2}


class LigamentBuilder:
    """Builds ligaments of `definition` between two bone proxies {"BoneA", "BoneB"} from a
    landmark proxy (string point array Label) and writes their files into `out`.

    contact: LigamentSheet ContactVertices ("insert": the contact points are inserted into the
    bones, and every ligament takes the bones as refined by the ligaments before it, so that
    refined_bones() ends with every ligament's contact vertices; "snap": snapped to existing
    bone vertices, the paper's method; "project"); the solids conform to the bones
    (ExtrudeLigament with the sheet's bones); tetrahedralize: run TetrahedralizeLigament (and
    the FE writers in fe_formats, e.g. ("feb", "inp")); fe_model: "static" (default: complete
    static models, the writers' FEModel Static) or "mesh" (the mesh only); fe_options: other
    writer properties (Strain, FiberModulus, ...); max_radius_edge_ratio: TetGen bound
    (None = the filter's default); log: a function of one string (progress lines)."""

    def __init__(self, simple, bone_proxies, landmarks, definition, out, contact="insert",
                 tetrahedralize=True, fe_formats=("feb", "inp"), max_radius_edge_ratio=None,
                 log=print, fe_model=None, fe_options=None):
        if contact not in CONTACT_MODES:
            raise InputError("contact must be one of %s, got %r"
                             % (", ".join(CONTACT_MODES), contact))
        self.simple = simple
        self.bone_proxies = dict(bone_proxies)
        self.landmarks = landmarks
        self.definition = definition
        self.out = out
        self.contact = contact
        self.has_tets = bool(tetrahedralize)
        self.fe_formats = tuple(fe_formats or ())
        self.max_radius_edge_ratio = max_radius_edge_ratio
        self.log = log
        self.fe_model = FE_MODELS[fe_model_value(fe_model)]
        self.fe_options = dict(fe_options or {})

    def sheet(self, lig, landmarks=None, contact=None):
        """The LigamentSheet proxy of one ligament (landmarks: default the builder's)."""
        contact = self.contact if contact is None else contact
        props = lig.sheet_properties()
        props.update(BoneA=self.bone_proxies["BoneA"], BoneB=self.bone_proxies["BoneB"],
                     Landmarks=self.landmarks if landmarks is None else landmarks,
                     ContactVertices=CONTACT_MODES[contact])
        return self.simple.LigamentSheet(**props)

    def refined_bones(self):
        """{"BoneA": proxy, "BoneB": proxy}: the bones with the contact vertices of every
        ligament built so far (the input bones when none was built)."""
        return dict(self.bone_proxies)

    def write_refined_bones(self):
        """Writes <bone>_refined.vtp for both bones (the bones sharing nodes with the
        ligaments); returns the file names."""
        names = []
        for role, proxy in self.bone_proxies.items():
            name = "%s_refined.vtp" % self.definition.bones[role]
            save_data(self.simple, self.path(name), proxy)
            names.append(name)
        return names

    def tetrahedralize(self, solid):
        tets = self.simple.TetrahedralizeLigament(Input=solid)
        if self.max_radius_edge_ratio is not None:
            names = tets.ListProperties()
            for cand in ("MaxRadiusEdgeRatio", "RadiusEdgeRatio", "QualityBound"):
                if cand in names:
                    tets.SetPropertyWithName(cand, self.max_radius_edge_ratio)
                    break
            else:
                raise InputError("TetrahedralizeLigament has no radius-edge ratio property "
                                 "(properties: %s)" % ", ".join(names))
        return tets

    @staticmethod
    def radius_edge_bound(tets):
        for cand in ("MaxRadiusEdgeRatio",):
            if cand in tets.ListProperties():
                return float(tets.GetPropertyValue(cand))
        return None

    def path(self, name):
        return os.path.join(self.out, name)

    def build(self, lig, extra=None):
        """Build one ligament and write its files; returns (metrics row, solid proxy).
        extra(lig, solid, row), if given, runs after the files (e.g. similarity checks)."""
        s = self.simple
        log = self.log
        row = {"ligament": lig.name, "mode": lig.mode, "thickness_mm": lig.thickness,
               "samples": "%dx%d" % (lig.intra_samples, lig.inter_samples),
               "status": "ok", "note": ""}
        t0 = time.time()
        sheet = self.sheet(lig)
        sd, warnings = fetch_with_warnings(sheet, "LigamentSheet %s" % lig.name)
        for w in warnings:
            log("%s: warning: %s" % (lig.name, w))
        used = sd.GetFieldData().GetArray("IntraBoneSamples")
        if used is not None:  # the samples LigamentSheet used (fewer on coarse bones)
            row["samples"] = "%dx%d" % (int(used.GetValue(0)), lig.inter_samples)
        row["note"] = "; ".join(warnings)
        row.update(width_a_mm=field(sd, "WidthA"), width_b_mm=field(sd, "WidthB"),
                   length_mm=field(sd, "Length"))
        save_data(s, self.path("%s_sheet.vtp" % lig.name), sheet)
        log("%s: sheet %d points, %d triangles, width %.1f / %.1f mm, length %.1f mm"
            % (lig.name, sd.GetNumberOfPoints(), sd.GetNumberOfCells(), row["width_a_mm"],
               row["width_b_mm"], row["length_mm"]))

        solid = s.ExtrudeLigament(Input=sheet, BoneA=s.OutputPort(sheet, 1),
                                  BoneB=s.OutputPort(sheet, 2), Thickness=lig.thickness)
        so = fetch(solid, "ExtrudeLigament %s" % lig.name)
        row.update(sheet_area_mm2=field(so, "SheetArea"), solid_volume_mm3=field(so, "Volume"),
                   thickness_measured_mm=field(so, "MeasuredThickness"))
        save_data(s, self.path("%s_solid.vtp" % lig.name), solid)
        log("%s: solid %.1f mm thick, area %.1f mm^2, volume %.1f mm^3"
            % (lig.name, lig.thickness, row["sheet_area_mm2"], row["solid_volume_mm3"]))

        if self.has_tets:
            tets = self.tetrahedralize(solid)
            td = fetch(tets, "TetrahedralizeLigament %s" % lig.name)
            ntet = field(td, "NumberOfTetrahedra")
            rmin, rmax = field(td, "MinRadiusEdgeRatio"), field(td, "MaxRadiusEdgeRatio")
            if ntet is None or rmin is None or rmax is None:
                ratios = radius_edge_ratios(td)
                ntet = len(ratios) if ntet is None else ntet
                if len(ratios):
                    rmin = float(ratios.min()) if rmin is None else rmin
                    rmax = float(ratios.max()) if rmax is None else rmax
            share = field(td, "ShareAboveRadiusEdgeBound")
            row.update(tetrahedra=int(ntet), min_radius_edge_ratio=rmin,
                       max_radius_edge_ratio=rmax,
                       share_above_bound_pct=None if share is None else 100.0 * share,
                       min_dihedral_deg=field(td, "MinDihedralAngle"),
                       fiber_length_mm=field(td, "FiberLength"))
            row["quality"] = {
                "tetrahedra": int(ntet), "radius_edge_bound": self.radius_edge_bound(tets),
                "above_bound": field(td, "TetrahedraAboveRadiusEdgeBound"),
                "share_above_bound": share, "max_radius_edge_ratio": rmax,
                "min_dihedral_deg": field(td, "MinDihedralAngle"),
                "inverted": field(td, "InvertedTetrahedra"),
                "surface_remeshed": bool(field(td, "SurfaceRemeshed") or 0),
                "remesh_edge_length_mm": field(td, "RemeshEdgeLength"),
                "first_pass_share_above_bound": field(td, "FirstPassShareAboveBound")}
            save_data(s, self.path("%s_tets.vtu" % lig.name), tets)
            written = ["%s_tets.vtu" % lig.name]
            for ext in self.fe_formats:
                path = self.path("%s.%s" % (lig.name, ext.lstrip(".")))
                if writer_for(tets, path):
                    save_data(s, path, tets, xml=False,
                              BoneAName=self.definition.bones["BoneA"],
                              BoneBName=self.definition.bones["BoneB"], PartName=lig.name,
                              FEModel=fe_model_value(self.fe_model), **self.fe_options)
                    written.append(os.path.basename(path))
            log("%s: %d tetrahedra, radius-edge ratio %s..%s (%s %% above the bound%s), min "
                "dihedral %s deg -> %s%s"
                % (lig.name, int(ntet), fmt(rmin), fmt(rmax), fmt(row["share_above_bound_pct"], 2),
                   ", surface remeshed" if row["quality"]["surface_remeshed"] else "",
                   fmt(row["min_dihedral_deg"], 1), ", ".join(written),
                   " (%s models)" % self.fe_model if len(written) > 1 else ""))
        if extra is not None:
            extra(lig, solid, row)
        # The next ligament inserts its contact points into the bones refined so far.
        self.bone_proxies = {"BoneA": s.OutputPort(solid, 1), "BoneB": s.OutputPort(solid, 2)}
        log("%s: done in %.1f s" % (lig.name, time.time() - t0))
        return row, solid

    def build_all(self, ligaments, extra=None):
        """Build each ligament; a failure becomes a row with status "failed" and its message.
        Returns (rows, names of the failed ligaments)."""
        rows, failed = [], []
        for lig in ligaments:
            try:
                rows.append(self.build(lig, extra)[0])
            except Interrupted:
                raise
            except LigamentError as e:
                failed.append(lig.name)
                self.log("%s: FAILED: %s" % (lig.name, e))
                rows.append({"ligament": lig.name, "mode": lig.mode, "status": "failed",
                             "thickness_mm": lig.thickness, "note": str(e)})
        return rows, failed


def write_metrics(out, rows, definition, title, lines=()):
    """metrics.csv (one row per ligament, METRIC_COLUMNS) and metrics.md (a title, the
    explanatory `lines`, then the table with the definition's bone names) in folder out."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow([c[0] for c in METRIC_COLUMNS])
    for r in rows:
        w.writerow([fmt(r.get(c[0]), 4) for c in METRIC_COLUMNS])
    write_text(os.path.join(out, "metrics.csv"), buf.getvalue())

    bones = definition.bones
    head = []
    for key, name, unit in METRIC_COLUMNS:
        name = name.replace("BoneA", bones["BoneA"]).replace("BoneB", bones["BoneB"])
        head.append("%s (%s)" % (name, unit) if unit else name)
    md = ["# %s" % title, ""] + list(lines)
    md += ["", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        md.append("| " + " | ".join((fmt(r.get(c[0]), 2) or
                                      ("" if c[0] == "note" else "n/a")).replace("|", "/")
                                     for c in METRIC_COLUMNS) + " |")
    write_text(os.path.join(out, "metrics.md"), "\n".join(md) + "\n")
