"""The patient pipeline: an atlas of shape models from training bones, then every ligament of a
definition for a patient (or a cohort of patients) from the patient's two bone meshes.
Run from pvpython / pvbatch (the command-line tools Python/ligament_build_atlas.py and
Python/ligament_model_patient.py wrap these functions); details in docs/Pipeline.md.

    import ligament_modeling as lm
    from ligament_modeling import pipeline
    manifest = pipeline.build_atlas("training/", "atlas/")              # -> atlas/atlas.json
    atlas = pipeline.load_atlas("atlas/")
    result = pipeline.model_patient(atlas, {"radius": "p_radius.stl", "ulna": "p_ulna.stl"},
                                    "right", "out/p01")
    summary = pipeline.model_cohort(atlas, "patients/", "out/")

Training folder: meshes ``<subject>_<side>_<bone>.<ext>`` (ext .vtp .vtk .stl .ply .obj; side
left/right, also L/R, any case) and landmark files ``<subject>_<side>_<bone>_landmarks.<fmt>``
(.csv label,x,y,z, .mrk.json, .fcsv, Scalismo .json, .pp, or .vtp with a string point array
Label). One PCA model per (bone, side) group: ``<bone>_<side>.h5`` (Statismo, landmarks inside
and in ``<bone>_<side>.landmarks.json``), plus ``atlas.json`` and a copy of the definition
(``definition.json``). A bone with training shapes of one side only serves the other side
mirrored (``atlas.json``: ``"mirror": true``; TransferLandmarks Mirror = On).

Patient output folder (exactly these names; evaluation tools read them):
    <LIG>_sheet.vtp  <LIG>_solid.vtp  <LIG>_tets.vtu  <LIG>.feb  <LIG>.inp   per ligament
    <bone>_refined.vtp   each bone with every ligament's contact vertices inserted (the
                         conforming bone an FE model shares nodes with; contact "insert")
    prepared/<bone>.vtp  with the option prepare (raw bones): each bone as PrepareBone made it
                         (mm, about 3,000 vertices, its field data), the bone the run used
    landmarks.csv (label,x,y,z,bone,sd_mm)  landmarks.mrk.json (3D Slicer)
    metrics.csv  metrics.md  run.json (inputs, options, timings, status per ligament)
The folder is written as a hidden sibling ``.<name>.partial-<pid>`` and renamed into place
when complete, so an interrupted or failed run never leaves a half-written subject folder.

Errors: InputError (bad input or arguments: exit 2 of the tools) or LigamentError (a step
failed: exit 1), each with a message saying what is wrong, with which file, what to do.
"""

import contextlib
import copy
import csv
import datetime
import io
import json
import os
import re
import shutil
import signal
import time

from . import (LigamentError, fetch, install_signal_handlers, load_plugin, local_output,
               local_pipelines,
               plugin_path, project_root, restore_signal_handlers)
from . import landmarks as lmio
from .definition import DefinitionError, load_definition
from .files import write_text
from .ligaments import (FE_MODELS, InputError, Interrupted, LigamentBuilder, MESH_EXTENSIONS,
                        fe_model_value,
                        check_bone, landmark_polydata, producer, read_landmarks, read_polydata,
                        select_ligaments, write_metrics, fmt)

__all__ = ["ATLAS_FORMAT_VERSION", "DEFAULT_MODEL_OPTIONS", "DEFAULT_FIT_OPTIONS", "Atlas",
           "build_atlas", "load_atlas", "model_patient", "model_cohort", "scan_training",
           "scan_patients", "normalise_side", "child_environment", "Interrupted", "InputError"]

ATLAS_FORMAT_VERSION = 1
SIDES = ("left", "right")
LANDMARK_SUFFIXES = (".mrk.json", ".fcsv", ".json", ".pp", ".csv", ".vtp")
# Fast defaults for BuildShapeModel (the filter's own: Rank 100, IterationCounts 20 30 40 50).
DEFAULT_MODEL_OPTIONS = {"Rank": 40, "IterationCounts": [10, 15, 20, 30]}
# TransferLandmarks options: fewer iterations than the filter's defaults (20 30 40 50), and the
# pose refined by alternating shape fits and rigid re-alignment (PoseEstimation 1, Alternating),
# not jointly with the shape (the filter's default): on a real pair the atlas has not seen, the
# joint fit can slide the model along a featureless shaft (leaving lv out of the atlas: its ulnar
# landmarks 15-24 mm too proximal, mean 8.27 mm; Alternating 1.47 mm; arm_r, r, openforge 0.86,
# 0.80, 1.15 mm against 0.86, 0.71, 1.20 jointly: test_atlas_leave_source_out); pose Off breaks
# r (4.30 mm). It takes about twice as long.
DEFAULT_FIT_OPTIONS = {"IterationCounts": [10, 15, 20, 30], "PoseEstimation": 1}
# The side check: the declared side is refused when the models fit the two bones this much
# better mirrored the other way (ratio of the sums of the model-fit RMS distances) ...
SIDE_RATIO = 0.85
# ... and the bones-swapped check: when the two models fit the two bones crosswise this much
# better than as given.
SWAP_RATIO = 0.7


def _default_progress(prefix):
    def log(message):
        print("[%s] %s" % (prefix, message), flush=True)
    return log


def normalise_side(side, what="side"):
    """left/right (also L/R, any case) -> "left"/"right"; anything else: InputError."""
    s = str(side or "").strip().lower()
    s = {"l": "left", "r": "right"}.get(s, s)
    if s not in SIDES:
        raise InputError("%s must be left or right (or L/R), got %r" % (what, side))
    return s


def _now():
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def _definition(definition):
    if definition is None or isinstance(definition, str):
        try:
            return load_definition(definition)
        except DefinitionError as e:
            raise InputError(str(e))
    return definition


def bone_side_field(path):
    """The field data Side ("left"/"right") of a bone mesh file that carries one (a PrepareBone
    output saved as .vtp or legacy .vtk), else None ("unknown", no field, other formats).
    Read with VTK's readers directly (no pipeline proxies)."""
    low = path.lower()
    if low.endswith(".vtp"):
        from vtkmodules.vtkIOXML import vtkXMLPolyDataReader as Reader
    elif low.endswith(".vtk"):
        from vtkmodules.vtkIOLegacy import vtkPolyDataReader as Reader
    else:
        return None
    reader = Reader()
    reader.SetFileName(path)
    reader.Update()
    out = reader.GetOutput()
    a = out.GetFieldData().GetAbstractArray("Side") if out is not None else None
    value = a.GetValue(0) if a is not None and a.IsA("vtkStringArray") and a.GetNumberOfValues() else None
    return value if value in SIDES else None


def _side_of_bones(names, given, side, log):
    """The patient's side from the argument and the bones' field data Side (PrepareBone's):
    (side, source). Refused: bones whose Side fields disagree, a declared side that
    contradicts them, no side at all."""
    fields = {n: bone_side_field(given[n]) for n in names}
    known = {n: v for n, v in fields.items() if v}
    described = ", ".join("the %s %s has Side %s" % (n, given[n], v) for n, v in known.items())
    if len(set(known.values())) > 1:
        raise InputError("the bones' field data Side disagree: %s; "
                         "a patient's bones are of one side, check the files" % described)
    from_bones = next(iter(known.values()), None)
    if side is None:
        if from_bones is None:
            raise InputError("the patient's side is not known: give --side left|right (the bone "
                             "files carry no field data Side; PrepareBone writes one when Side "
                             "is given or told by a Reference)")
        log("side: %s, from the bones' field data Side" % from_bones)
        return from_bones, "bones' field data Side"
    if from_bones is not None and from_bones != side:
        raise InputError("--side %s contradicts the bones' field data Side (as PrepareBone "
                         "writes it): %s; use --side %s, or check the files"
                         % (side, described, from_bones))
    return side, "given" + (" (agrees with the bones' field data Side)" if from_bones else "")


def check_units(data, path, what):
    """The bone checks of ligaments.check_bone (triangles, finite, millimetres)."""
    return check_bone(data, what, path)


# ----------------------------------------------------------------------------------------
# training folder

_MESH_RE = re.compile(r"^(?P<subject>.+)_(?P<side>left|right|l|r)_(?P<bone>[^_]+)"
                      r"(?P<ext>%s)$" % "|".join(re.escape(e) for e in MESH_EXTENSIONS), re.I)
_LMK_RE = re.compile(r"^(?P<subject>.+)_(?P<side>left|right|l|r)_(?P<bone>[^_]+)_landmarks"
                     r"(?P<ext>%s)$" % "|".join(re.escape(e) for e in LANDMARK_SUFFIXES), re.I)


def scan_training(training_dir):
    """{(bone, side): [{"subject", "mesh", "landmarks"}]} of a training folder (sorted by
    subject). Unmatched files are ignored; a mesh without a landmark file, a landmark file
    without a mesh, or two files for the same subject/side/bone: InputError."""
    if not os.path.isdir(training_dir):
        raise InputError("training folder not found: %s" % training_dir)
    meshes, lmks = {}, {}
    for name in sorted(os.listdir(training_dir)):
        path = os.path.join(training_dir, name)
        if name.startswith(".") or not os.path.isfile(path):
            continue
        m = _LMK_RE.match(name)
        target = lmks
        if not m:
            m = _MESH_RE.match(name)
            target = meshes
        if not m:
            continue
        key = (m.group("subject"), normalise_side(m.group("side")), m.group("bone").lower())
        if key in target:
            raise InputError("training folder %s: two %s files for subject %s, %s %s: %s and %s"
                             % (training_dir, "landmark" if target is lmks else "mesh", key[0],
                                key[1], key[2], os.path.basename(target[key]), name))
        target[key] = path
    if not meshes:
        raise InputError("training folder %s holds no meshes named <subject>_<side>_<bone>.<ext> "
                         "(ext %s, side left/right)" % (training_dir, ", ".join(MESH_EXTENSIONS)))
    for key in sorted(set(lmks) - set(meshes)):
        raise InputError("training folder %s: landmark file %s has no mesh %s_%s_%s.<ext>"
                         % (training_dir, os.path.basename(lmks[key]), *key))
    groups = {}
    for key in sorted(meshes):
        subject, side, bone = key
        if key not in lmks:
            raise InputError("training folder %s: mesh %s has no landmark file "
                             "%s_%s_%s_landmarks.<csv|mrk.json|fcsv|json|pp|vtp>"
                             % (training_dir, os.path.basename(meshes[key]), subject, side, bone))
        groups.setdefault((bone, side), []).append(
            {"subject": subject, "mesh": meshes[key], "landmarks": lmks[key]})
    return groups


def _definition_labels(definition, bone):
    """Labels the definition places on the bone named `bone` (any role)."""
    return [lab for lab, b, _ in definition.landmark_specs() if b.lower() == bone.lower()]


def _proxy_props(proxy_xml_name, options, defaults):
    """Merge options (CamelCase property names, or snake_case: iteration_counts) over defaults;
    check every name against the filter's properties."""
    out = dict(defaults)
    for key, value in (options or {}).items():
        if value is None:
            continue
        name = key if key[:1].isupper() else "".join(p.capitalize() for p in key.split("_"))
        out[name] = value
    from paraview import servermanager
    proto = servermanager.ProxyManager().SMProxyManager.GetPrototypeProxy("filters",
                                                                          proxy_xml_name)
    it = proto.NewPropertyIterator()
    known = set()
    it.Begin()
    while not it.IsAtEnd():
        known.add(it.GetKey())
        it.Next()
    unknown = sorted(set(out) - known)
    if unknown:
        raise InputError("%s has no options %s (it has %s)" % (proxy_xml_name, ", ".join(unknown),
                                                               ", ".join(sorted(known))))
    return out


def _sources():
    from paraview import simple
    return set(simple.GetSources())


def _delete_new_sources(before):
    """Delete the pipeline proxies created since `before` (= _sources()), newest first."""
    from paraview import simple
    new = [(k, p) for k, p in simple.GetSources().items() if k not in before]
    for _, p in sorted(new, key=lambda kp: int(kp[0][1]), reverse=True):
        try:
            simple.Delete(p)
        except Exception:  # noqa: BLE001 - cleanup only
            pass


def _multiblock(items):
    from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
    mb = vtkMultiBlockDataSet()
    for i, d in enumerate(items):
        mb.SetBlock(i, d)
    return mb


def _require_plugin():
    load_plugin()
    from paraview import simple
    for name in ("BuildShapeModel", "TransferLandmarks", "RigidAlign", "LigamentSheet",
                 "ExtrudeLigament", "ShapeModelReader"):
        if not hasattr(simple, name):
            raise LigamentError("the LigamentModeling plugin at %s lacks %s: rebuild it from "
                                "this source tree" % (plugin_path(), name))
    return simple


def _threads_per_rank(options, size):
    """Under MPI the ranks of one node share its cores: unless the options give
    NumberOfThreads, each rank's filters use its share of them."""
    if any(k.replace("_", "").lower() == "numberofthreads" for k in options):
        return options
    local = int(os.environ.get("OMPI_COMM_WORLD_LOCAL_SIZE") or
                os.environ.get("MPI_LOCALNRANKS") or size)
    return dict(options, NumberOfThreads=max(1, (os.cpu_count() or 1) // max(1, local)))


def _quiet(*args, **kwargs):
    pass


def _no_context():
    return contextlib.nullcontext()


def _read_training_group(simple, items, needed, definition, bone, side, training_dir, log):
    """Read one (bone, side) group of training meshes and landmark files: (shapes, landmark
    polydata, extents, label sets, common labels). Refuses missing labels and mixed units."""
    shapes, lmsets, extents, label_sets = [], [], [], []
    for it in items:
        _, data = read_polydata(simple, it["mesh"], "training mesh", MESH_EXTENSIONS)
        extents.append(check_units(data, it["mesh"], "training mesh"))
        _, pts = read_landmarks(simple, it["landmarks"])
        if it.get("mirror"):  # a bone of the other side, pooled (build_atlas pool_sides)
            from .realbones import mirrored_polydata
            data = mirrored_polydata(data)
            pts = {l: (-p[0], p[1], p[2]) for l, p in pts.items()}
        shapes.append(data)
        missing = [l for l in needed if l not in pts]
        if missing:
            raise InputError("landmark file %s lacks %s, needed by the definition %s on "
                             "the %s (it has %s)"
                             % (it["landmarks"], ", ".join(missing),
                                os.path.basename(definition.path), bone,
                                ", ".join(pts) or "none"))
        label_sets.append(pts)
    if max(extents) > 5.0 * min(extents):
        i, j = extents.index(min(extents)), extents.index(max(extents))
        raise InputError("training meshes of %s %s have mixed units: %s is %.4g long, "
                         "%s %.4g; scale them all to millimetres"
                         % (side, bone, items[i]["mesh"], extents[i], items[j]["mesh"],
                            extents[j]))
    # Labels carried in the model: those every landmark file of the group has.
    common = [l for l in label_sets[0] if all(l in s for s in label_sets[1:])]
    dropped = sorted({l for s in label_sets for l in s} - set(common))
    if dropped:
        log("%s %s: labels not in every landmark file, left out: %s"
            % (side, bone, ", ".join(dropped)))
    for pts in label_sets:
        lmsets.append(landmark_polydata(common, [pts[l] for l in common]))
    return shapes, lmsets, extents, label_sets, common


def build_atlas(training_dir, output_dir, definition=None, bones=None, progress=None,
                pool_sides=False, **model_options):
    """Build one PCA shape model per (bone, side) of a training folder (see the module
    docstring for the naming), write them and atlas.json into output_dir; returns the path of
    atlas.json. bones: names (list or comma-separated) to build, default all found.
    model_options: BuildShapeModel properties (Rank=40, IterationCounts=[...], NumberOfModes,
    ...; snake_case accepted), defaults DEFAULT_MODEL_OPTIONS. pool_sides=True: one model per
    bone from the bones of both sides, those of the less frequent side mirrored (x -> -x) into
    the other (twice the shapes when a cohort is split between sides); it serves the other
    side mirrored."""
    log = progress or _default_progress("atlas")
    t_start = time.time()
    definition = _definition(definition)
    groups = scan_training(training_dir)
    found = sorted({b for b, _ in groups})
    if bones:
        wanted = [b.strip().lower() for b in (bones.split(",") if isinstance(bones, str) else bones)
                  if b.strip()]
        unknown = [b for b in wanted if b not in found]
        if unknown:
            raise InputError("--bones: no training meshes for %s in %s (found %s)"
                             % (", ".join(unknown), training_dir, ", ".join(found)))
        groups = {k: v for k, v in groups.items() if k[0] in wanted}
    pooled = {}
    if pool_sides:
        merged = {}
        for bone in sorted({b for b, _ in groups}):
            by_side = {sd: groups.get((bone, sd), []) for sd in SIDES}
            target = max(SIDES, key=lambda sd: (len(by_side[sd]), sd == "right"))
            items = list(by_side[target])
            for sd in SIDES:
                if sd != target:
                    items += [dict(it, mirror=True) for it in by_side[sd]]
            merged[(bone, target)] = sorted(items, key=lambda it: it["subject"])
            pooled[bone] = [it["subject"] for it in items if it.get("mirror")]
        groups = merged
    for (bone, side), items in sorted(groups.items()):
        if len(items) < 2:
            other = [s for s in SIDES if s != side and len(groups.get((bone, s), [])) >= 2]
            raise InputError("training folder %s: only %d %s %s (subject %s): a shape model "
                             "needs at least 2 shapes; add training bones%s"
                             % (training_dir, len(items), side, bone, items[0]["subject"],
                                " or remove it (the %s model then serves the %s side mirrored)"
                                % (other[0], side) if other else ""))
    out = os.path.abspath(output_dir)
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        raise InputError("cannot create the atlas folder %s: %s" % (out, e.strerror))
    if not os.access(out, os.W_OK):
        raise InputError("atlas folder %s is not writable" % out)
    simple = _require_plugin()
    props = _proxy_props("BuildShapeModel", model_options, DEFAULT_MODEL_OPTIONS)
    log("training %s: %s" % (training_dir, ", ".join("%s %s x%d" % (b, s, len(v))
                                                      for (b, s), v in sorted(groups.items()))))
    log("definition %s; BuildShapeModel %s" % (definition.path, ", ".join(
        "%s=%s" % kv for kv in sorted(props.items()))))

    written = []
    models = {}
    before = _sources()
    # Under MPI (pvbatch --symmetric) every rank reads every training file itself (local
    # pipelines), BuildShapeModel shares its registrations over the ranks, the .h5 writer
    # gathers to rank 0, and rank 0 writes atlas.json.
    controller, rank, size = _mpi()
    reading = local_pipelines if size > 1 else _no_context
    if size > 1:
        props = _threads_per_rank(props, size)
        if rank > 0:
            log = _quiet     # rank 0 reports
    try:
        for (bone, side), items in sorted(groups.items()):
            t0 = time.time()
            needed = _definition_labels(definition, bone)
            with reading():
                shapes, lmsets, extents, label_sets, common = _read_training_group(
                    simple, items, needed, definition, bone, side, training_dir, log)
            log("%s %s: %d shapes (%s), %d landmarks, building the model%s ..."
                % (side, bone, len(shapes), ", ".join(it["subject"] for it in items), len(common),
                   " on %d ranks" % size if size > 1 else ""))
            with reading():
                inputs = dict(Shapes=producer(simple, _multiblock(shapes)),
                              Landmarks=producer(simple, _multiblock(lmsets)))
            build = simple.BuildShapeModel(**inputs, **props)
            if size > 1:
                from . import update
                update(build, "BuildShapeModel %s %s" % (side, bone))
                model = local_output(build)  # rank 0: the model (builtin under MPI)
            else:
                model = fetch(build, "BuildShapeModel %s %s" % (side, bone))
            var = model.GetFieldData().GetArray("Variance")
            variance = [float(var.GetValue(i)) for i in range(var.GetNumberOfTuples())] \
                if var is not None else []
            name = "%s_%s.h5" % (bone, side)
            path = os.path.join(out, name)
            writer = simple.CreateWriter(path, build)
            if writer is None:
                raise LigamentError("no ShapeModelWriter for %s: rebuild the plugin" % path)
            from . import update
            try:
                update(writer, "writing %s" % name)
            finally:
                simple.Delete(writer)
            written += [path, os.path.join(out, "%s_%s.landmarks.json" % (bone, side))]
            if rank == 0 and not os.path.exists(path):
                raise LigamentError("writing %s failed (no file written)" % path)
            models.setdefault(bone, {})[side] = {
                "file": name, "mirror": False, "subjects": [it["subject"] for it in items],
                "pooled_mirrored": [it["subject"] for it in items if it.get("mirror")],
                "training_files": [os.path.basename(it["mesh"]) for it in items],
                "landmarks": common, "modes": len(variance),
                "variance_mm2": [round(v, 6) for v in variance],
                "vertices": model.GetNumberOfPoints(),
                "extent_mm": [round(min(extents), 2), round(max(extents), 2)],
                "seconds": round(time.time() - t0, 2)}
            log("%s %s: %d modes, %d vertices -> %s (%.1f s)"
                % (side, bone, len(variance), model.GetNumberOfPoints(), name, time.time() - t0))
            _delete_new_sources(before)
        for bone, by_side in models.items():
            for side in SIDES:
                if side not in by_side:
                    other = [s for s in SIDES if s in by_side][0]
                    entry = copy.deepcopy(by_side[other])
                    entry.update(mirror=True, mirror_of=other)
                    by_side[side] = entry
                    log("%s %s: no training shapes, the %s model serves it mirrored"
                        % (side, bone, other))
        def_copy = os.path.join(out, "definition.json")
        if rank == 0:
            with open(definition.path, "r", encoding="utf-8") as f:
                write_text(def_copy, f.read())
        written.append(def_copy)
        manifest = {
            "format": "LigamentModeling atlas", "format_version": ATLAS_FORMAT_VERSION,
            "units": "mm", "bones": sorted(models), "sides": list(SIDES),
            "models": {b: {s: models[b][s] for s in SIDES} for b in sorted(models)},
            "model_options": props,
            "definition": {"file": "definition.json", "name": definition.name,
                           "source": os.path.abspath(definition.path),
                           "bones": definition.bones},
            "created": {"time": _now(), "training_folder": os.path.abspath(training_dir),
                        "tool": "ligament_modeling.pipeline.build_atlas",
                        "plugin": plugin_path(), "seconds": round(time.time() - t_start, 2)},
        }
        path = os.path.join(out, "atlas.json")
        if rank == 0:
            write_text(path, json.dumps(manifest, indent=2) + "\n")
    except BaseException:
        if rank == 0:
            for p in written:
                if os.path.exists(p):
                    os.remove(p)
        raise
    finally:
        _delete_new_sources(before)
    if controller is not None:
        controller.Barrier()   # every rank returns once atlas.json is there
    log("atlas %s: %s (%.1f s)" % (path, ", ".join(
        "%s %s%s" % (b, s, " (mirrored %s)" % models[b][s]["mirror_of"] if models[b][s]["mirror"]
                     else "") for b in sorted(models) for s in SIDES), time.time() - t_start))
    return path


# ----------------------------------------------------------------------------------------
# atlas

class Atlas:
    """An atlas folder (atlas.json + models). .bones, .sides, .definition (path),
    .model_path(bone, side) -> (path, mirror), .labels(bone, side), .manifest."""

    def __init__(self, path):
        folder = path if os.path.isdir(path) else os.path.dirname(os.path.abspath(path))
        manifest_path = os.path.join(folder, "atlas.json") if os.path.isdir(path) else path
        if not os.path.isfile(manifest_path):
            raise InputError("no atlas at %s (atlas.json not found: build one with "
                             "ligament_build_atlas.py)" % path)
        try:
            with open(manifest_path, "r", encoding="utf-8") as f:
                m = json.load(f)
        except (OSError, ValueError) as e:
            raise InputError("atlas %s: cannot read atlas.json: %s" % (manifest_path, e))
        if m.get("format_version") != ATLAS_FORMAT_VERSION or "models" not in m:
            raise InputError("atlas %s: unsupported format_version %r (this reader knows %d)"
                             % (manifest_path, m.get("format_version"), ATLAS_FORMAT_VERSION))
        self.folder = os.path.abspath(folder)
        self.path = os.path.abspath(manifest_path)
        self.manifest = m
        self.bones = list(m.get("bones", sorted(m["models"])))
        self.sides = list(m.get("sides", SIDES))
        self.definition = os.path.join(self.folder, m["definition"]["file"])
        for bone in self.bones:
            for side in self.sides:
                p, _ = self.model_path(bone, side)
                if not os.path.isfile(p):
                    raise InputError("atlas %s: model file %s is missing" % (self.path, p))

    def entry(self, bone, side):
        side = normalise_side(side)
        if bone not in self.manifest["models"]:
            raise InputError("atlas %s has no model of the %s (it has %s)"
                             % (self.path, bone, ", ".join(self.bones)))
        if side not in self.manifest["models"][bone]:
            raise InputError("atlas %s has no %s %s model" % (self.path, side, bone))
        return self.manifest["models"][bone][side]

    def model_path(self, bone, side):
        e = self.entry(bone, side)
        return os.path.join(self.folder, e["file"]), bool(e.get("mirror", False))

    def labels(self, bone, side):
        return list(self.entry(bone, side).get("landmarks", []))

    def __repr__(self):
        return "Atlas(%r, bones=%r)" % (self.folder, self.bones)


def load_atlas(path):
    """Read an atlas folder (or its atlas.json)."""
    return atlas_of(path)


def atlas_of(atlas):
    return atlas if isinstance(atlas, Atlas) else Atlas(atlas)


# ----------------------------------------------------------------------------------------
# one patient

def _prepare_output(output_dir):
    """Check that output_dir can be written and create its partial sibling folder. Returns
    (final path, partial path). Nothing is written into output_dir itself."""
    out = os.path.abspath(output_dir)
    parent, name = os.path.split(out)
    if not name:
        raise InputError("output folder %r has no name" % output_dir)
    if os.path.exists(out) and not os.path.isdir(out):
        raise InputError("output %s exists and is not a folder" % out)
    try:
        os.makedirs(parent, exist_ok=True)
    except OSError as e:
        raise InputError("output folder %s cannot be written: cannot create %s (%s)"
                         % (out, parent, e.strerror))
    if not os.access(parent, os.W_OK | os.X_OK) or (os.path.isdir(out)
                                                    and not os.access(out, os.W_OK | os.X_OK)):
        raise InputError("output folder %s cannot be written (no write permission in %s); "
                         "choose another --output" % (out, parent if not os.path.isdir(out)
                                                      else out))
    _remove_stale_partials(parent, name)
    partial = os.path.join(parent, ".%s.partial-%d" % (name, os.getpid()))
    if os.path.exists(partial):
        shutil.rmtree(partial)
    try:
        os.mkdir(partial)
    except OSError as e:
        raise InputError("output folder %s cannot be written: %s (%s)"
                         % (out, partial, e.strerror))
    return out, partial


def _pid_alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _remove_stale_partials(parent, name):
    """Remove .<name>.partial-<pid> folders left by killed runs (pid no longer running)."""
    prefix = ".%s.partial-" % name
    for entry in os.listdir(parent):
        if entry.startswith(prefix):
            try:
                pid = int(entry[len(prefix):])
            except ValueError:
                continue
            if pid != os.getpid() and not _pid_alive(pid):
                shutil.rmtree(os.path.join(parent, entry), ignore_errors=True)


def _commit_output(partial, out):
    """Rename the finished partial folder into place (replacing an older result)."""
    old = None
    if os.path.exists(out):
        old = "%s.old-%d" % (os.path.join(os.path.dirname(out), "." + os.path.basename(out)),
                             os.getpid())
        os.replace(out, old)
    os.replace(partial, out)
    if old:
        shutil.rmtree(old, ignore_errors=True)


def _rigid(simple, moving, fixed, mirror, scaling=False):
    """(RMS distance mm, scale) of RigidAlign of moving onto fixed with Mirror 0/1/2 (its
    convergence warnings are collected, not printed)."""
    from .ligaments import fetch_with_warnings, field
    ra = simple.RigidAlign(Moving=moving, Fixed=fixed, Mirror=int(mirror),
                           AllowScaling=int(bool(scaling)))
    out, _ = fetch_with_warnings(ra, "RigidAlign")
    rms, scale = field(out, "RMSDistance"), field(out, "Scale")
    simple.Delete(ra)
    return rms, scale


def _length(data):
    """Extent of a mesh along its principal axis (mm)."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    p = vtk_to_numpy(data.GetPoints().GetData()).astype(float)
    c = p - p.mean(axis=0)
    axis = np.linalg.svd(c, full_matrices=False)[2][0]
    s = c @ axis
    return float(s.max() - s.min())


_BUILT = [0]


def _test_hook_interrupt():
    """For the tests: LIGAMENT_TEST_INTERRUPT_AFTER=N sends SIGTERM to this process after N
    ligaments built by it (over all its patients), simulating a run stopped half-way."""
    _BUILT[0] += 1
    n = os.environ.get("LIGAMENT_TEST_INTERRUPT_AFTER")
    if n and _BUILT[0] >= int(n):
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(1.0)  # the handler raises Interrupted


SIDE_CHECK_FIT = {"IterationCounts": [10, 20], "RegularisationWeights": [0.1, 0.01]}


def _side_fit(simple, name, side, reader, bone, mirror, fit, fit_props, log):
    """A quick TransferLandmarks fit (SIDE_CHECK_FIT) with the opposite mirroring; its RMS goes
    into fit["side_check_rms_mm"] beside the full fit's."""
    from .ligaments import fetch_with_warnings, field
    props = dict(fit_props)
    props.update(SIDE_CHECK_FIT)
    tl = simple.TransferLandmarks(Model=reader, Bone=bone, Mirror=int(not mirror), **props)
    res, _ = fetch_with_warnings(tl, "TransferLandmarks %s (side check)" % name)
    opposite = field(res, "RMSDistance")
    simple.Delete(tl)
    other = [s for s in SIDES if s != side][0]
    fit["side_check_rms_mm"] = {side: fit["rms_mm"], other: opposite}
    log("side check %s: model fit RMS as a %s bone %.2f mm, as a %s bone %.2f mm"
        % (name, side, fit["rms_mm"], other, opposite))


def _check_side(names, given, side, mirror, fits):
    """Refuse bones of the other side: the two bones (one arm) fitted with the opposite
    mirroring (quick fits, _side_fit) fit better in sum than SIDE_RATIO x the full fits as
    declared. A shape model of one side fits a mirrored bone worse; the quick fits are less
    converged, so the test leans towards the declared side."""
    other = [s for s in SIDES if s != side][0]
    declared = sum(fits[n]["side_check_rms_mm"][side] for n in names)
    opposite = sum(fits[n]["side_check_rms_mm"][other] for n in names)
    if opposite < SIDE_RATIO * declared:
        raise InputError("the bones look like %s bones, not %s: the atlas models fit %s with "
                         "RMS %s mm as %s bones and %s mm as %s bones; use --side %s, or "
                         "--mirror %s to force the declared side"
                         % (other, side, " and ".join(given[n] for n in names),
                            " + ".join("%.2f" % fits[n]["side_check_rms_mm"][other]
                                       for n in names), other,
                            " + ".join("%.2f" % fits[n]["side_check_rms_mm"][side]
                                       for n in names), side, other,
                            "on" if mirror[names[0]] else "off"))


def _check_swapped(simple, names, given, data, bones, readers, log):
    """Refuse two bones given the wrong way round. First cue: the length ratio of the two
    bones against that of the two atlas means (when those differ by more than 3 %, e.g. ulna /
    radius 1.08): swapped when the patient's ratio is nearer the inverse. Otherwise: the rigid
    fit of each model mean onto each bone, swapped when crosswise fits better than SWAP_RATIO x
    as given."""
    import math
    a, b = names
    mean = {n: fetch(readers[n], "the %s model" % n) for n in names}
    model_ratio = math.log(_length(mean[a]) / _length(mean[b]))
    ratio = math.log(_length(data[a]) / _length(data[b]))
    if abs(model_ratio) > math.log(1.03):
        log("bone check: length %s / %s %.3f (atlas means %.3f)"
            % (a, b, math.exp(ratio), math.exp(model_ratio)))
        if abs(ratio + model_ratio) < abs(ratio - model_ratio):
            raise InputError("the bones look swapped: %s given as the %s and %s given as the %s "
                             "have the length ratio %s / %s = %.3f, but the atlas's is %.3f (the "
                             "%s is the %s one); exchange the two files"
                             % (given[a], a, given[b], b, a, b, math.exp(ratio),
                                math.exp(model_ratio), a if model_ratio > 0 else b,
                                "longer" if model_ratio > 0 else "shorter"))
        return
    rms = {(m, x): _rigid(simple, readers[m], bones[x], 2)[0] for m in names for x in names}
    straight = rms[(a, a)] + rms[(b, b)]
    crossed = rms[(a, b)] + rms[(b, a)]
    log("bone check: rigid RMS as given %.2f mm, swapped %.2f mm" % (straight, crossed))
    if crossed < SWAP_RATIO * straight:
        raise InputError("the bones look swapped: %s given as the %s fits the %s model better "
                         "(rigid RMS %.2f vs %.2f mm) and %s given as the %s fits the %s model "
                         "better (%.2f vs %.2f mm); exchange the two files"
                         % (given[a], a, b, rms[(b, a)], rms[(a, a)], given[b], b, a,
                            rms[(a, b)], rms[(b, b)]))


def _landmarks_onto_crest(simple, names, bones, sources, transferred, log):
    """Move the transferred landmarks of each bone onto its crest facing the other bone at
    their transferred heights (placement.onto_crest, fed by the TransferLandmarks proxy
    itself); `sources` {bone: landmark proxy} becomes the crest proxies and `transferred` the
    crest points, in place. Returns {label: distance moved, mm}. A bone whose crest cannot be
    found keeps its landmarks where the transfer put them (logged)."""
    from .placement import onto_crest
    moved = {}
    for n in names:
        other = names[1] if n == names[0] else names[0]
        if not any(v[0] == n for v in transferred.values()):
            continue
        try:
            placed, crest = onto_crest(bones[n], bones[other], sources[n], proxy=True)
        except LigamentError as e:
            log("%s: landmarks left where transferred: no crest (%s)" % (n, e))
            continue
        sources[n] = crest
        for l, (q, _, d) in placed.items():
            transferred[l] = (n, q, transferred[l][2])
            moved[l] = d
        log("%s: %d landmarks onto the crest at their transferred heights (moved %.2f mm on "
            "average, at most %.2f mm)" % (n, len(placed), sum(placed[l][2] for l in placed)
                                          / len(placed), max(placed[l][2] for l in placed)))
    return moved


def model_patient(atlas, bone_paths, side, output_dir, definition=None, ligaments=None,
                  tetrahedralize=True, fe_formats=("feb", "inp"), progress=None, fe_model=None,
                  **options):
    """Transfer the atlas landmarks to a patient's bones and build every ligament.

    bone_paths: {bone name: mesh path} for the definition's two bones; side: the patient's
    side (left/right). options: mirror (None: from the atlas and checked; True/False: force
    TransferLandmarks Mirror and skip the side check), check_side (True: the side check, two
    quick extra fits; False skips it), check_bones (True: refuse swapped bones), subject (name for the tables), contact ("insert", "snap" or "project": LigamentSheet ContactVertices), max_radius_edge_ratio,
    refine_landmarks ("crest", the default: each transferred landmark moved onto its bone's
    crest facing the other bone at its transferred height, placement.onto_crest; "none": the
    paper's nearest bone vertex only), and
    TransferLandmarks properties (iteration_counts, observation_noise, number_of_threads,
    pose_estimation, ...). fe_model: "static" (default, ligaments.DEFAULT_FE_MODEL: complete
    static FE models) or "mesh" (the mesh only). Returns the run.json content (a dict, plus
    "output"). Raises InputError (bad input, nothing written) or LigamentError (a step failed; if some
    ligaments failed, the folder is still written, run.json says which, and the error has
    .result).

    Raw bones: option prepare, None (the bones are used as read: millimetres, model-ready) or
    a dict of PrepareBone properties (preparation.properties(); {} for the filter's defaults):
    each bone is run through PrepareBone first (BoneType from its name, Side the patient's),
    written as prepared/<bone>.vtp into the output folder and used."""
    log = progress or _default_progress("patient")
    t_start = time.time()
    timings = {}
    atlas = atlas_of(atlas)
    definition = _definition(definition or atlas.definition)
    ligs = select_ligaments(definition, ligaments)
    side = normalise_side(side) if side else None
    opts = dict(options)
    prepare = opts.pop("prepare", None)     # raw bones: PrepareBone options, or None
    mirror_override = opts.pop("mirror", None)
    check_bones = opts.pop("check_bones", True)
    check_side = opts.pop("check_side", True) and mirror_override is None
    subject = opts.pop("subject", None) or os.path.basename(os.path.abspath(output_dir))
    contact = opts.pop("contact", "insert")
    max_rer = opts.pop("max_radius_edge_ratio", None)
    refine = opts.pop("refine_landmarks", "crest")
    if refine not in ("crest", "none"):
        raise InputError("refine_landmarks: 'crest' or 'none', got %r" % (refine,))
    fe_model = FE_MODELS[fe_model_value(fe_model)]
    # inputs named as the definition's bones
    # bone names are compared in lower case (training file names are lower-cased too)
    roles = {r: n.lower() for r, n in definition.bones.items()}
    names = [roles["BoneA"], roles["BoneB"]]
    given = {k.lower(): v for k, v in (bone_paths or {}).items()}
    unknown = [k for k in given if k not in names]
    missing = [n for n in names if n not in given]
    if unknown or missing:
        raise InputError("bones: the definition %s needs %s (got %s)%s"
                         % (os.path.basename(definition.path), " and ".join(names),
                            ", ".join(sorted(given)) or "none",
                            ("; unknown: %s" % ", ".join(unknown)) if unknown else ""))
    for n in names:
        if not os.path.isfile(given[n]):
            raise InputError("%s mesh not found: %s" % (n, given[n]))
    side, side_source = _side_of_bones(names, given, side, log)
    models = {}
    for n in names:
        if n not in atlas.bones:
            raise InputError("atlas %s has no model of the %s (it has %s)"
                             % (atlas.path, n, ", ".join(atlas.bones)))
        models[n] = atlas.model_path(n, side)
    # definition landmark names against the atlas models
    for lig in ligs:
        for lmk in lig.landmarks:
            bone = roles[lmk.bone]
            if lmk.label not in atlas.labels(bone, side):
                raise InputError("landmark %s of ligament %s (definition %s) is not in the atlas "
                                 "%s model %s (its landmarks: %s): use the definition the atlas "
                                 "was built with (%s) or rebuild the atlas"
                                 % (lmk.label, lig.name, os.path.basename(definition.path),
                                    bone, os.path.basename(models[bone][0]),
                                    ", ".join(atlas.labels(bone, side)), atlas.definition))
    out, partial = _prepare_output(output_dir)
    old_handlers = install_signal_handlers()
    result = None
    failed = []
    before = None
    try:
        simple = _require_plugin()
        before = _sources()
        fit_props = _proxy_props("TransferLandmarks", opts, DEFAULT_FIT_OPTIONS)
        t0 = time.time()
        bones, data = {}, {}
        for n in names:
            if prepare is not None:   # raw bones: PrepareBone, written to prepared/<n>.vtp
                from .preparation import bone_type_of, prepare_bone
                os.makedirs(os.path.join(partial, "prepared"), exist_ok=True)
                bones[n], data[n], _ = prepare_bone(
                    simple, given[n], n, bone_type=bone_type_of(n), side=side, props=prepare,
                    output=os.path.join(partial, "prepared", "%s.vtp" % n), log=log,
                    option_prefix="prepare-")
            else:
                bones[n], data[n] = read_polydata(simple, given[n], "%s mesh" % n,
                                                  MESH_EXTENSIONS)
            check_units(data[n], given[n], "%s mesh" % n)
            if prepare is None:
                log("%s: %s (%d vertices)" % (n, given[n], data[n].GetNumberOfPoints()))
        if prepare is not None:
            timings["prepare"] = round(time.time() - t0, 3)
        readers = {}
        for n in names:
            readers[n] = simple.ShapeModelReader(FileName=models[n][0])
            fetch(readers[n], "reading the %s model %s" % (n, models[n][0]))
        timings["read"] = round(time.time() - t0, 3)

        t0 = time.time()
        if check_bones:
            _check_swapped(simple, names, given, data, bones, readers, log)
        mirror = {n: bool(mirror_override) if mirror_override is not None else models[n][1]
                  for n in names}
        timings["checks"] = round(time.time() - t0, 3)

        t0 = time.time()
        transferred = {}
        fits = {}
        sources = {}   # bone -> the proxy of its landmarks (TransferLandmarks, then the crest)
        for n in names:
            tl = simple.TransferLandmarks(Model=readers[n], Bone=bones[n],
                                          Mirror=int(mirror[n]), **fit_props)
            sources[n] = tl
            from .ligaments import fetch_with_warnings, field
            res, warnings = fetch_with_warnings(tl, "TransferLandmarks %s" % n)
            for w in warnings:
                log("%s: TransferLandmarks warning: %s" % (n, w))
            lab = res.GetPointData().GetAbstractArray("Label")
            sd = res.GetPointData().GetArray("StandardDeviation")
            for i in range(res.GetNumberOfPoints()):
                transferred[lab.GetValue(i)] = (n, res.GetPoint(i),
                                                float(sd.GetValue(i)) if sd else float("nan"))
            fits[n] = {"model": os.path.relpath(models[n][0], atlas.folder),
                       "mirror": mirror[n], "rms_mm": field(res, "RMSDistance"),
                       "landmarks": res.GetNumberOfPoints()}
            if check_side:
                _side_fit(simple, n, side, readers[n], bones[n], mirror[n], fits[n], fit_props,
                          log)
            log("%s: %d landmarks transferred (model %s%s), fit RMS %.2f mm"
                % (n, res.GetNumberOfPoints(), os.path.basename(models[n][0]),
                   ", mirrored" if mirror[n] else "", fits[n]["rms_mm"]))
        if check_side:
            _check_side(names, given, side, mirror, fits)
        timings["transfer"] = round(time.time() - t0, 3)

        moved = {}
        if refine == "crest":
            t0 = time.time()
            moved = _landmarks_onto_crest(simple, names, bones, sources, transferred, log)
            timings["crest"] = round(time.time() - t0, 3)
        labels = list(transferred)
        # the landmarks of both bones, straight from the filters' output ports
        lm_proxy = simple.AppendGeometry(Input=[sources[n] for n in names])
        lines = ["label,x,y,z,bone,sd_mm,moved_to_crest_mm"]
        for l in labels:
            n, p, s = transferred[l]
            lines.append("%s,%.6f,%.6f,%.6f,%s,%.4f,%s" % (l, p[0], p[1], p[2], n, s,
                                                           "%.4f" % moved[l] if l in moved else ""))
        write_text(os.path.join(partial, "landmarks.csv"), "\n".join(lines) + "\n")
        lmio.save_landmarks(os.path.join(partial, "landmarks.mrk.json"), lm_proxy)

        t0 = time.time()
        def after(lig, solid, row):
            _test_hook_interrupt()

        builder = LigamentBuilder(
            simple, {"BoneA": bones[roles["BoneA"]], "BoneB": bones[roles["BoneB"]]}, lm_proxy,
            definition, partial, contact=contact, tetrahedralize=tetrahedralize,
            fe_formats=fe_formats, max_radius_edge_ratio=max_rer, log=log, fe_model=fe_model)
        per_lig = {}
        rows, failed = [], []
        for lig in ligs:
            tl0 = time.time()
            r, f = builder.build_all([lig], after)
            rows += r
            failed += f
            per_lig[lig.name] = round(time.time() - tl0, 3)
        timings["ligaments"] = per_lig
        refined = builder.write_refined_bones() if contact == "insert" else []
        for name in refined:
            log("%s: the bone with every ligament's contact vertices" % name)
        write_metrics(partial, rows, definition, "Ligament metrics: %s (%s)" % (subject, side), [
            "Definition `%s`; %s = `%s`, %s = `%s`; atlas `%s`; landmarks transferred by "
            "TransferLandmarks (landmarks.csv, with their posterior standard deviation)."
            % (os.path.basename(definition.path), roles["BoneA"],
               os.path.basename(given[roles["BoneA"]]), roles["BoneB"],
               os.path.basename(given[roles["BoneB"]]), atlas.folder)])
        status = "ok" if not failed else "failed"
        timings["total"] = round(time.time() - t_start, 3)
        result = {
            "status": status, "subject": subject, "side": side, "side_source": side_source,
            "time": _now(),
            "inputs": {"atlas": atlas.path, "bones": {n: os.path.abspath(given[n]) for n in names},
                       "definition": os.path.abspath(definition.path)},
            "prepared": ({n: "prepared/%s.vtp" % n for n in names}
                         if prepare is not None else None),
            "options": {"ligaments": [l.name for l in ligs], "tetrahedralize": bool(tetrahedralize),
                        "fe_formats": list(fe_formats or ()), "fe_model": fe_model,
                        "contact": contact, "refine_landmarks": refine,
                        "max_radius_edge_ratio": max_rer, "mirror": mirror_override,
                        "prepare": prepare,
                        "check_bones": bool(check_bones), "check_side": bool(check_side),
                        "transfer_landmarks": fit_props},
            "fits": fits, "timings_s": timings,
            "ligaments": {r["ligament"]: dict({"status": r["status"], "note": r.get("note", "")},
                                              **({"tet_quality": r["quality"]}
                                                 if r.get("quality") else {}))
                          for r in rows},
            "failed": failed, "plugin": plugin_path(),
        }
        write_text(os.path.join(partial, "run.json"), json.dumps(result, indent=2) + "\n")
        _commit_output(partial, out)
        result["output"] = out
    finally:
        restore_signal_handlers(old_handlers)
        if before is not None:
            _delete_new_sources(before)
        if os.path.exists(partial):
            shutil.rmtree(partial, ignore_errors=True)
    log("%s: %s in %.1f s -> %s" % (subject, "done" if not failed else
                                     "%d ligament(s) FAILED: %s" % (len(failed), ", ".join(failed)),
                                     time.time() - t_start, out))
    if failed:
        err = LigamentError("%s: %d of %d ligaments failed: %s (see %s)"
                            % (subject, len(failed), len(rows), ", ".join(failed),
                               os.path.join(out, "metrics.md")))
        err.result = result
        raise err
    return result


# ----------------------------------------------------------------------------------------
# a cohort (optionally over MPI ranks)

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


def _mpi():
    """(controller or None, rank, size) of pvbatch --symmetric (vtkMultiProcessController)."""
    try:
        from vtkmodules.vtkParallelCore import vtkMultiProcessController
    except ImportError:
        return None, 0, 1
    c = vtkMultiProcessController.GetGlobalController()
    if c is None or c.GetNumberOfProcesses() <= 1:
        return None, 0, 1
    return c, c.GetLocalProcessId(), c.GetNumberOfProcesses()


def _complete(folder):
    try:
        with open(os.path.join(folder, "run.json"), "r", encoding="utf-8") as f:
            return json.load(f).get("status") == "ok"
    except (OSError, ValueError):
        return False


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
