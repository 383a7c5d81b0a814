"""The atlas: one PCA shape model per (bone, side) of a training folder, with atlas.json
(ligament_build_atlas.py; see ligament_modeling.pipeline and docs/Pipeline.md)."""

import copy
import json
import os
import re
import time

from . import LigamentError, fetch, local_output, local_pipelines, plugin_path
from .files import make_output_folder, write_text
from .ligaments import (InputError, MESH_EXTENSIONS, landmark_polydata, producer,
                        read_landmarks, read_polydata)
from .pipeline_base import (SIDES, _default_progress, _definition, _delete_new_sources, _mpi,
                            _multiblock, _no_context, _now, _proxy_props, _quiet,
                            _require_plugin, _sources, _threads_per_rank, check_units,
                            normalise_side)


ATLAS_FORMAT_VERSION = 1


LANDMARK_SUFFIXES = (".mrk.json", ".fcsv", ".json", ".pp", ".csv", ".vtp")


# Fast defaults for BuildShapeModel (the filter's own: Rank 100, IterationCounts 20 30 40 50).
DEFAULT_MODEL_OPTIONS = {"Rank": 40, "IterationCounts": [10, 15, 20, 30]}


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


def _training_error(error, items, side, bone):
    """BuildShapeModel's refusal of mixed units (the core's rule, kMaxTrainingExtentRatio in
    Filters/Core/shapemodel/ShapeModelBuilder.h, naming the shapes by their index) as an
    InputError naming the training files; any other error as it is."""
    msg = str(error)
    if "mixed units" not in msg:
        return error

    def named(m):
        i = int(m.group(1))
        return "%s (%s)" % (m.group(0), items[i]["mesh"]) if i < len(items) else m.group(0)
    return InputError("training meshes of %s %s: %s" % (side, bone,
                                                        re.sub(r"shape (\d+)", named, msg)))


def _read_training_group(simple, items, needed, definition, bone, side, training_dir, log):
    """Read one (bone, side) group of training meshes and landmark files: (shapes, landmark
    polydata, extents, label sets, common labels). Refuses bad bones (Check Bone) and missing
    labels; mixed units are BuildShapeModel's refusal (_training_error)."""
    shapes, lmsets, extents, label_sets = [], [], [], []
    for it in items:
        reader, data = read_polydata(simple, it["mesh"], "training mesh", MESH_EXTENSIONS)
        extents.append(check_units(reader, it["mesh"], "training mesh").max_extent)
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
    out = make_output_folder(output_dir, InputError, "atlas folder")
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
            try:
                if size > 1:
                    from . import update
                    update(build, "BuildShapeModel %s %s" % (side, bone))
                    model = local_output(build)  # rank 0: the model (builtin under MPI)
                else:
                    model = fetch(build, "BuildShapeModel %s %s" % (side, bone))
            except LigamentError as e:
                raise _training_error(e, items, side, bone) from None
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
