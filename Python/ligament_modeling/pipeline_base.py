"""What the atlas builder, the patient pipeline and the cohort runner share: sides, the
definition, progress lines, filter options checked against the plugin's proxies, the
pipeline proxies a step made (deleted afterwards), MPI. See ligament_modeling.pipeline."""

import contextlib
import datetime
import os

from . import LigamentError, load_plugin, plugin_path
from .definition import DefinitionError, load_definition
from .ligaments import InputError, check_bone


SIDES = ("left", "right")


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


def check_units(bone, path, what):
    """The bone checks of bones.check_bone (Check Bone: triangles, finite, millimetres) on a
    bone proxy or vtkPolyData; returns its BoneSize (max_extent, main_axis_length, mm)."""
    from paraview import simple
    return check_bone(simple, bone, what, path)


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
