"""Building the ligaments of a definition between two bones, and their files (pvpython/pvbatch).

Shared by the main job (Python/ligament_demo.py) and the patient pipeline
(ligament_modeling.pipeline). The plugin's IOM Ligaments filter computes every ligament of a
definition in one step (in C++: LigamentSheet (bones + landmarks) -> ExtrudeLigament
(thickness) -> TetrahedralizeLigament per ligament); this module orchestrates it and writes,
from its outputs (blocks and the Summary table), each ligament's files (FEBio .feb / Abaqus
.inp through the plugin's writers), written into a folder as ``<LIG>_sheet.vtp``, ``<LIG>_solid.vtp``, ``<LIG>_tets.vtu`` (VTK XML,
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
    rows, failed = builder.build_all([definition.ligament("CB")])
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
           "landmark_polydata", "producer", "read_landmarks", "field",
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


def _number(v):
    """A Summary table value: None for NaN (absent)."""
    return None if v is None or (isinstance(v, float) and math.isnan(v)) else v


def _failure_note(name, error):
    """IOM Ligaments' "IOMLigaments: ligament CB: LigamentSheet: ..." -> "LigamentSheet CB
    failed: LigamentSheet: ..." (the step's own message, as the tools have always written)."""
    prefix = "IOMLigaments: ligament %s: " % name
    if not error.startswith(prefix):
        return error
    message = error[len(prefix):]
    step = message.split(":", 1)[0]
    if step in ("LigamentSheet", "ExtrudeLigament", "TetrahedralizeLigament"):
        return "%s %s failed: %s" % (step, name, message)
    return message


class LigamentBuilder:
    """Builds ligaments of `definition` between two bone proxies {"BoneA", "BoneB"} from a
    landmark proxy (string point array Label) with the plugin's IOM Ligaments filter (one
    proxy for all of them: Ligament Sheet -> Extrude Ligament -> Tetrahedralize Ligament per
    ligament, in C++) and writes their files into `out` from the filter's outputs.

    contact: ContactVertices ("insert": the contact points are inserted into the bones, and
    every ligament takes the bones as refined by the ligaments before it, so that
    refined_bones() ends with every ligament's contact vertices; "snap": snapped to existing
    bone vertices, the paper's method; "project"); tetrahedralize: also the tetrahedra (and
    the FE writers in fe_formats, e.g. ("feb", "inp")); fe_model: "static" (default: complete
    static models, the writers' FEModel Static) or "mesh" (the mesh only); fe_options: other
    writer properties (Strain, FiberModulus, ...); max_radius_edge_ratio: TetGen bound
    (None = the filter's default); log: a function of one string (progress lines);
    on_ligament: a function of no argument called for every ligament the filter has finished
    (from its progress, while it runs, in a VTK observer: a signal it sends is deferred and
    stops the filter before the next ligament; the LIGAMENT_TEST_INTERRUPT_AFTER hook)."""

    def __init__(self, simple, bone_proxies, landmarks, definition, out, contact="insert",
                 tetrahedralize=True, fe_formats=("feb", "inp"), max_radius_edge_ratio=None,
                 log=print, fe_model=None, fe_options=None, on_ligament=None):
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
        self.on_ligament = on_ligament
        self.iom = None   # the IOM Ligaments proxy of the last build_all
        self._blocks = {}  # its multiblock outputs: {port: {name: data}}

    def sheet(self, lig, landmarks=None, contact=None):
        """A Ligament Sheet proxy of one ligament between the input bones (landmarks: default
        the builder's), e.g. for a check with other landmarks (ligament_single_subject)."""
        contact = self.contact if contact is None else contact
        props = lig.sheet_properties()
        props.update(BoneA=self.bone_proxies["BoneA"], BoneB=self.bone_proxies["BoneB"],
                     Landmarks=self.landmarks if landmarks is None else landmarks,
                     ContactVertices=CONTACT_MODES[contact])
        return self.simple.LigamentSheet(**props)

    def refined_bones(self):
        """{"BoneA": proxy, "BoneB": proxy}: the bones with the contact vertices of every
        ligament built (IOM Ligaments outputs 2 and 3; the input bones before build_all)."""
        if self.iom is None:
            return dict(self.bone_proxies)
        s = self.simple
        return {"BoneA": s.OutputPort(self.iom, 2), "BoneB": s.OutputPort(self.iom, 3)}

    def write_refined_bones(self):
        """Writes <bone>_refined.vtp for both bones (the bones sharing nodes with the
        ligaments); returns the file names."""
        names = []
        for role, proxy in self.refined_bones().items():
            name = "%s_refined.vtp" % self.definition.bones[role]
            save_data(self.simple, self.path(name), proxy)
            names.append(name)
        return names

    def path(self, name):
        return os.path.join(self.out, name)

    def block(self, port, name):
        """A source proxy serving the block `name` of IOM Ligaments output `port` (fetched once
        per build_all; producer(): in this process, or rebuilt on the pvserver), for the
        writers and the extra() hook."""
        if port not in self._blocks:
            from . import fetch
            data = fetch(self.simple.OutputPort(self.iom, port), "IOMLigaments output %d" % port)
            self._blocks[port] = {data.GetMetaData(i).Get(data.NAME()): data.GetBlock(i)
                                  for i in range(data.GetNumberOfBlocks())}
        return producer(self.simple, self._blocks[port][name])

    def _definition_file(self):
        """The file IOM Ligaments reads: the definition's own, or, when the in-memory
        definition differs from it (e.g. a subject's true widths, cohort.subject_definition),
        a copy with its values (widths, thickness, samples) in a temporary folder that is
        removed when the process ends."""
        from .definition import load_definition
        d = self.definition
        def values(ligs):   # what the filter takes from the file (NaN: absent)
            return [(l.name, l.mode, l.labels(), l.thickness, l.intra_samples, l.inter_samples)
                    + tuple(None if v is None or math.isnan(v) else v
                            for v in (l.width_a, l.width_b)) for l in ligs]
        try:
            if values(load_definition(d.path).ligaments) == values(d.ligaments):
                return d.path
        except Exception:   # noqa: BLE001 -- unreadable: write what we have
            pass
        import atexit
        import json
        import shutil
        import tempfile
        # The file's entries as they are (load_definition has read and validated it through
        # LigamentDefinitionReader); only the values below are replaced.
        with open(d.path, encoding="utf-8") as f:
            raw = json.load(f)
        mine = {lig.name: lig for lig in d.ligaments}
        for entry in raw.get("ligaments", []):
            lig = mine.get(entry.get("name"))
            if lig is not None:
                entry.update(thickness_mm=lig.thickness, intra_bone_samples=lig.intra_samples,
                             inter_bone_samples=lig.inter_samples)
                for key, v in (("bone_a_width_mm", lig.width_a), ("bone_b_width_mm", lig.width_b)):
                    if v is not None and not math.isnan(v):
                        entry[key] = v
        folder = tempfile.mkdtemp(prefix="ligament_definition_")
        atexit.register(shutil.rmtree, folder, True)
        path = os.path.join(folder, os.path.basename(d.path) or "definition.json")
        with open(path, "w", encoding="utf-8") as f:
            json.dump(raw, f, indent=1)
        return path

    def _filter(self, ligaments):
        s = self.simple
        props = dict(Radius=self.bone_proxies["BoneA"], Ulna=self.bone_proxies["BoneB"],
                     Landmarks=self.landmarks, DefinitionFile=self._definition_file(),
                     ContactVertices=CONTACT_MODES[self.contact],
                     Tetrahedralize=int(self.has_tets), ContinueOnFailure=1)
        if self.max_radius_edge_ratio is not None:
            props["MaxRadiusEdgeRatio"] = self.max_radius_edge_ratio
        iom = s.IOMLigaments(**props)
        iom.Ligaments = [lig.name for lig in ligaments]
        return iom

    def _run(self, iom, count):
        """Update the filter; on_ligament for each finished ligament (from the progress text
        "ligament NAME (k of n)"), a deferred signal aborting it before the next ligament.
        Returns the filter's warnings."""
        from . import _PENDING_SIGNAL, _local_object, is_remote, observer, update
        done = [0]
        current = [None]

        @observer
        def on_progress(obj, event):
            text = obj.GetProgressText() or ""
            if text.startswith("ligament ") and text != current[0]:
                if current[0] is not None:
                    done[0] += 1
                    if self.on_ligament is not None:
                        self.on_ligament()
                current[0] = text
            if _PENDING_SIGNAL[0] is not None:
                obj.SetAbortExecute(1)   # the filter stops before this ligament

        obj, tag = None, None
        if not is_remote():
            obj = _local_object(iom)
            tag = obj.AddObserver("ProgressEvent", on_progress)
        warnings = []
        try:
            update(iom, "IOMLigaments", warnings=warnings)
        finally:
            if obj is not None:
                obj.RemoveObserver(tag)
        if self.on_ligament is not None and obj is not None:
            for _ in range(count - done[0]):   # the last one(s): after the filter
                self.on_ligament()
        return warnings

    def build_all(self, ligaments, extra=None):
        """Build the ligaments with one IOM Ligaments filter (ContinueOnFailure) and write
        every ligament's files; a failure becomes a row with status "failed" and its message,
        the others are still built. extra(lig, solid, row), if given, runs after each built
        ligament's files (e.g. similarity checks; solid: a proxy of its solid). Returns
        (rows, names of the failed ligaments)."""
        from . import fetch
        s = self.simple
        ligaments = list(ligaments)
        rows, failed = [], []
        if not ligaments:
            return rows, failed
        self.iom = iom = self._filter(ligaments)
        self._blocks = {}
        try:
            warnings = self._run(iom, len(ligaments))
            table = fetch(s.OutputPort(iom, 6), "IOMLigaments summary")
        except Interrupted:
            raise
        except LigamentError as e:   # the filter as a whole (definition, landmarks, ...)
            for lig in ligaments:
                failed.append(lig.name)
                self.log("%s: FAILED: %s" % (lig.name, e))
                rows.append({"ligament": lig.name, "mode": lig.mode, "status": "failed",
                             "thickness_mm": lig.thickness, "note": str(e)})
            return rows, failed
        for w in warnings:
            if not w.startswith("IOMLigaments: ligament "):
                self.log("warning: %s" % w)
        summary = {}
        names = [table.GetColumn(c).GetName() for c in range(table.GetNumberOfColumns())]
        for r in range(table.GetNumberOfRows()):
            summary[table.GetValueByName(r, "Name").ToString()] = {
                n: (table.GetValueByName(r, n).ToString()
                    if n in ("Name", "Status", "Error", "Warnings")
                    else _number(table.GetValueByName(r, n).ToDouble())) for n in names}
        for lig in ligaments:
            t = summary.get(lig.name)
            if t is None:
                raise LigamentError("IOMLigaments: no summary row for %s" % lig.name)
            if t["Status"] != "ok":
                failed.append(lig.name)
                note = _failure_note(lig.name, t["Error"])
                self.log("%s: FAILED: %s" % (lig.name, note))
                rows.append({"ligament": lig.name, "mode": lig.mode, "status": "failed",
                             "thickness_mm": lig.thickness, "note": note,
                             "seconds": round(t["Seconds"] or 0.0, 3)})
                continue
            rows.append(self._files(lig, t, extra))
        return rows, failed

    def _files(self, lig, t, extra):
        """The files of one built ligament and its metrics row, from its Summary row `t`."""
        s = self.simple
        log = self.log
        t0 = time.time()
        warnings = [w for w in t["Warnings"].split("\n") if w.strip()]
        for w in warnings:
            log("%s: warning: %s" % (lig.name, w))
        used = t["IntraBoneSamples"]
        row = {"ligament": lig.name, "mode": lig.mode, "thickness_mm": lig.thickness,
               "samples": "%dx%d" % (int(used) if used is not None else lig.intra_samples,
                                     lig.inter_samples),
               "status": "ok", "note": "; ".join(warnings),
               "width_a_mm": t["WidthA"], "width_b_mm": t["WidthB"], "length_mm": t["Length"],
               "sheet_area_mm2": t["SheetArea"], "solid_volume_mm3": t["Volume"],
               "thickness_measured_mm": t["MeasuredThickness"]}
        sheet = self.block(4, lig.name)
        save_data(s, self.path("%s_sheet.vtp" % lig.name), sheet)
        log("%s: sheet %d points, %d triangles, width %.1f / %.1f mm, length %.1f mm"
            % (lig.name, int(t["SheetPoints"]), int(t["SheetCells"]), row["width_a_mm"],
               row["width_b_mm"], row["length_mm"]))
        solid = self.block(5, lig.name)
        save_data(s, self.path("%s_solid.vtp" % lig.name), solid)
        log("%s: solid %.1f mm thick, area %.1f mm^2, volume %.1f mm^3"
            % (lig.name, lig.thickness, row["sheet_area_mm2"], row["solid_volume_mm3"]))
        if self.has_tets:
            ntet = int(t["NumberOfTetrahedra"])
            rmin, rmax = t["MinRadiusEdgeRatio"], t["MaxRadiusEdgeRatio"]
            share = t["ShareAboveRadiusEdgeBound"]
            row.update(tetrahedra=ntet, min_radius_edge_ratio=rmin, max_radius_edge_ratio=rmax,
                       share_above_bound_pct=None if share is None else 100.0 * share,
                       min_dihedral_deg=t["MinDihedralAngle"], fiber_length_mm=t["FiberLength"])
            row["quality"] = {
                "tetrahedra": ntet, "radius_edge_bound": t["RadiusEdgeBound"],
                "above_bound": t["TetrahedraAboveRadiusEdgeBound"],
                "share_above_bound": share, "max_radius_edge_ratio": rmax,
                "min_dihedral_deg": t["MinDihedralAngle"],
                "inverted": t["InvertedTetrahedra"],
                "surface_remeshed": bool(t["SurfaceRemeshed"] or 0),
                "remesh_edge_length_mm": t["RemeshEdgeLength"],
                "first_pass_share_above_bound": t["FirstPassShareAboveBound"]}
            tets = self.block(0, lig.name)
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
                % (lig.name, ntet, fmt(rmin), fmt(rmax), fmt(row["share_above_bound_pct"], 2),
                   ", surface remeshed" if row["quality"]["surface_remeshed"] else "",
                   fmt(row["min_dihedral_deg"], 1), ", ".join(written),
                   " (%s models)" % self.fe_model if len(written) > 1 else ""))
        if extra is not None:
            extra(lig, solid, row)
        row["seconds"] = round(t["Seconds"] + time.time() - t0, 3)
        log("%s: done in %.1f s" % (lig.name, row["seconds"]))
        return row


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
