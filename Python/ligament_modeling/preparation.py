"""PrepareBone on bone mesh files (pvpython / pvbatch): read a raw mesh in any of the readable
formats and units, run the PrepareBone filter, check the result and write it as VTK XML
(.vtp, inline binary, atomically) with PrepareBone's field data.

Shared by the command-line tool Python/ligament_prepare.py and ``ligament_model_patient.py
--prepare`` (pipeline.model_patient's option ``prepare``)::

    import ligament_modeling as lm
    from ligament_modeling import preparation
    lm.load_plugin(); from paraview import simple
    props = preparation.properties(units="m", target_vertices=3000)   # PrepareBone properties
    proxy, data, warnings = preparation.prepare_bone(
        simple, "raw/radius.stl", "radius", bone_type="radius", side="right", props=props,
        output="prepared/radius.vtp")

The command-line names of the options (ligament_prepare.py) and the PrepareBone properties
they set are in OPTIONS; docs/PrepareBone.md and the README list them. Errors: InputError
(missing, unreadable or unusable mesh, an option PrepareBone refuses, a result that is not a
bone in millimetres: exit status 2 of the tools).
"""

import argparse
import contextlib
import os
import re
import time

from . import LigamentError
from .files import save_data
from .ligaments import (InputError, MESH_EXTENSIONS, check_bone, fetch_with_warnings, field,
                        read_landmarks, read_polydata)

__all__ = ["BONE_TYPES", "SIDES", "OPTIONS", "PATIENT_OPTIONS", "bone_type_of",
           "guess_bone_type", "add_arguments", "properties", "prepare_bone", "write_prepared",
           "describe"]

# Enumerations of ServerManager/PrepareBone.xml: command-line word -> property value.
BONE_TYPES = {"radius": 0, "ulna": 1, "generic": 2}
SIDES = {"auto": 0, "unknown": 0, "left": 1, "right": 2, "l": 1, "r": 2}
UNITS = {"auto": 0, "mm": 1, "cm": 2, "m": 3, "scale": 4, "normalise": 5, "normalize": 5}
MICROMETRES = 0.001        # --units um: an explicit scale factor (mm per um)
FILL_HOLES = {"none": 0, "holes": 1, "holes-and-cuts": 2}
RESOLUTION = {"keep": 0, "remesh": 1, "decimate": 2}
DISTAL_END = {"auto": 0, "minus": 1, "plus": 2, "hint": 3, "landmark": 4}
REFERENCE_SIDE = {"field": 0, "left": 1, "right": 2}


def _pair(text):
    return _floats(text, 2)


def _triple(text):
    return _floats(text, 3)


def _floats(text, n):
    try:
        v = [float(x) for x in text.replace(",", " ").split()]
    except ValueError:
        v = []
    if len(v) != n:
        raise argparse.ArgumentTypeError("expected %d comma-separated numbers, got %r" % (n, text))
    return v


# The options of PrepareBone on the command line: (flag, dest, argparse keywords, property).
# The property is set only when the option is given (otherwise the filter's default applies).
OPTIONS = [
    ("--units", "units", dict(choices=("auto", "mm", "cm", "m", "um", "normalise"),
                              help="units of the input mesh (PrepareBone Units): auto tries mm, "
                                   "m, cm and um against the bone type's expected length "
                                   "(default); normalise scales arbitrary units to the typical "
                                   "length"), "Units"),
    ("--scale-factor", "scale_factor", dict(type=float, metavar="MM_PER_UNIT",
                                            help="millimetres per input unit, e.g. 50 (Units "
                                                 "Explicit, ScaleFactor); overrides --{p}units"),
     "ScaleFactor"),
    ("--expected-length", "expected_length", dict(type=_pair, metavar="MIN,MAX",
                                                  help="expected full length in mm of a generic "
                                                       "bone (ExpectedLengthRange; default 10,1000)"),
     "ExpectedLengthRange"),
    ("--fill-holes", "fill_holes", dict(choices=tuple(FILL_HOLES),
                                        help="openings to close (FillHoles): none, holes "
                                             "(default: the cut of a partial bone stays open) or "
                                             "holes-and-cuts"), "FillHoles"),
    ("--keep-small-components", "keep_small_components",
     dict(action="store_true", default=None,
          help="keep disconnected pieces smaller than 5 %% of the largest (RemoveSmallComponents "
               "off)"), "RemoveSmallComponents"),
    ("--keep-spikes", "keep_spikes", dict(action="store_true", default=None,
                                          help="do not move spike vertices (RemoveSpikes off)"),
     "RemoveSpikes"),
    ("--spike-factor", "spike_factor", dict(type=float, help="spike threshold (SpikeFactor, "
                                                             "default 8)"), "SpikeFactor"),
    ("--resolution", "resolution", dict(choices=tuple(RESOLUTION),
                                        help="remesh (CGAL isotropic remeshing, default), "
                                             "decimate (edge collapse, coarsens only) or keep "
                                             "(ResolutionMethod)"), "ResolutionMethod"),
    ("--target-vertices", "target_vertices", dict(type=int, metavar="N",
                                                  help="vertices wanted, about (TargetVertices, "
                                                       "default 3000)"), "TargetVertices"),
    ("--target-edge-length", "target_edge_length", dict(type=float, metavar="MM",
                                                        help="edge length wanted in mm "
                                                             "(TargetEdgeLength; overrides "
                                                             "--{p}target-vertices)"),
     "TargetEdgeLength"),
    ("--remeshing-iterations", "remeshing_iterations",
     dict(type=int, help="iterations of isotropic remeshing (RemeshingIterations, default 3)"),
     "RemeshingIterations"),
    ("--tolerance", "tolerance", dict(type=float, metavar="MM",
                                      help="Hausdorff distance above which the remeshing is "
                                           "warned about (Tolerance, default 1 mm)"),
     "Tolerance"),
    ("--distal-end", "distal_end", dict(choices=tuple(DISTAL_END),
                                        help="which end is distal (DistalEnd): auto (the bone "
                                             "type's rule, default), minus / plus (towards -axis "
                                             "/ +axis), hint (nearer --{p}distal-hint), landmark "
                                             "(nearer --{p}distal-landmark of --landmarks)"),
     "DistalEnd"),
    ("--distal-hint", "distal_hint", dict(type=_triple, metavar="X,Y,Z",
                                          help="a point near the distal end, in mm (DistalHint; "
                                               "implies --{p}distal-end hint)"), "DistalHint"),
    ("--distal-landmark", "distal_landmark", dict(metavar="LABEL",
                                                  help="label of the landmark of --landmarks "
                                                       "near the distal end (DistalLandmark; "
                                                       "implies --{p}distal-end landmark)"),
     "DistalLandmark"),
    ("--reference-side", "reference_side", dict(choices=tuple(REFERENCE_SIDE),
                                                help="side of the --reference bone: field (its "
                                                     "field data Side, default), left or right "
                                                     "(ReferenceSide)"), "ReferenceSide"),
    ("--side-ratio-threshold", "side_ratio_threshold",
     dict(type=float, help="RMS ratio the reference fits must differ by for a side "
                           "(SideRatioThreshold, default 1.2)"), "SideRatioThreshold"),
]
# The subset offered by ligament_model_patient.py --prepare (raw patient bones).
PATIENT_OPTIONS = ("units", "scale_factor", "fill_holes", "resolution", "target_vertices",
                   "target_edge_length", "tolerance")


def add_arguments(parser, only=None, prefix=""):
    """Add the options of OPTIONS (or those whose dest is in `only`) to an argparse parser or
    group; `prefix` before each flag name (e.g. "prepare-" gives --prepare-units)."""
    for flag, dest, kwargs, _ in OPTIONS:
        if only is not None and dest not in only:
            continue
        kw = dict(kwargs, default=argparse.SUPPRESS)   # not given: the filter's default
        kw["help"] = kw["help"].replace("{p}", prefix)
        parser.add_argument("--" + prefix + flag[2:], dest=dest, **kw)


def properties(args=None, prefix="", **values):
    """PrepareBone properties (CamelCase) from parsed arguments (attributes named as the dests
    of OPTIONS; missing or None ones are left out) and/or keywords of the same names. prefix:
    that of add_arguments (for the flag names in the messages)."""
    def flag(dest):
        return "--" + prefix + dest.replace("_", "-")

    given = {}
    for _, dest, _, _ in OPTIONS:
        v = getattr(args, dest, None) if args is not None else None
        if dest in values:
            v = values.pop(dest)
        if v is not None:
            given[dest] = v
    if values:
        raise InputError("unknown preparation option(s) %s (known: %s)"
                         % (", ".join(sorted(values)), ", ".join(d for _, d, _, _ in OPTIONS)))
    props = {}
    units = given.get("units")
    if "scale_factor" in given:
        if units not in (None, "scale"):
            raise InputError("give either %s %s or %s, not both"
                             % (flag("units"), units, flag("scale_factor")))
        if not given["scale_factor"] > 0:
            raise InputError("%s must be positive (millimetres per input unit), got %g"
                             % (flag("scale_factor"), given["scale_factor"]))
        props.update(Units=UNITS["scale"], ScaleFactor=float(given["scale_factor"]))
    elif units == "um":
        props.update(Units=UNITS["scale"], ScaleFactor=MICROMETRES)
    elif units is not None:
        if units not in UNITS or units == "scale":
            raise InputError("%s must be auto, mm, cm, m, um or normalise, got %r"
                             % (flag("units"), units))
        props["Units"] = UNITS[units]
    enums = {"fill_holes": FILL_HOLES, "resolution": RESOLUTION, "distal_end": DISTAL_END,
             "reference_side": REFERENCE_SIDE}
    for _, dest, _, prop in OPTIONS:
        if dest not in given or dest in ("units", "scale_factor"):
            continue
        v = given[dest]
        if dest in enums:
            if v not in enums[dest]:
                raise InputError("%s must be one of %s, got %r"
                                 % (flag(dest), ", ".join(enums[dest]), v))
            v = enums[dest][v]
        elif dest in ("keep_small_components", "keep_spikes"):
            v = 0 if v else 1
        props[prop] = v
    if props.get("DistalEnd") == DISTAL_END["hint"] and "DistalHint" not in props:
        raise InputError("%s hint needs %s X,Y,Z" % (flag("distal_end"), flag("distal_hint")))
    for dest, prop, mode in (("distal_hint", "DistalHint", "hint"),
                             ("distal_landmark", "DistalLandmark", "landmark")):
        if prop in props and props.setdefault("DistalEnd", DISTAL_END[mode]) != DISTAL_END[mode]:
            raise InputError("%s needs %s %s (or no %s)"
                             % (flag(dest), flag("distal_end"), mode, flag("distal_end")))
    return props


def bone_type_of(name):
    """The BoneType word of a bone name: radius or ulna (any case), else generic."""
    n = str(name or "").strip().lower()
    return n if n in ("radius", "ulna") else "generic"


def guess_bone_type(path):
    """radius / ulna when the file name names exactly one of them, else None."""
    base = os.path.basename(path).lower()
    found = [b for b in ("radius", "ulna") if b in base]
    return found[0] if len(found) == 1 else None


@contextlib.contextmanager
def _captured_display_text(texts):
    """While inside, VTK's output window text (PrepareBone prints its summary there) is
    appended to the list `texts` instead of being printed (errors and warnings are observed
    separately, by update() and fetch_with_warnings())."""
    from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow
    old = vtkOutputWindow.GetInstance()
    if old is not None:
        old.Register(None)
    window = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(window)
    try:
        yield
    finally:
        vtkOutputWindow.SetInstance(old)
        if old is not None:
            old.UnRegister(None)
        texts.append(window.GetOutput())


def _hint(message, prefix=""):
    """The command-line flags of the PrepareBone properties a message names (prefix: that of
    add_arguments; "prepare-" for ligament_model_patient.py, which offers PATIENT_OPTIONS)."""
    flags = {}
    for flag, dest, _, prop in OPTIONS:
        if not prefix or dest in PATIENT_OPTIONS:
            flags[prop] = "--" + prefix + flag[2:]
    flags.update(Side="--side", BoneType="--bone-type" if not prefix else "the bone's name")
    if not prefix:
        flags.update(Reference="--reference", Landmarks="--landmarks")
    named = [p for p in flags if re.search(r"\b%s\b" % p, message)]
    if not named:
        return ""
    return " (command line: %s)" % ", ".join("%s = %s" % (p, flags[p]) for p in named)


def describe(props, bone_type, side):
    """One line: the PrepareBone settings (for the progress lines)."""
    inv = {"Units": {v: k for k, v in UNITS.items() if k not in ("normalize",)},
           "FillHoles": {v: k for k, v in FILL_HOLES.items()},
           "ResolutionMethod": {v: k for k, v in RESOLUTION.items()},
           "DistalEnd": {v: k for k, v in DISTAL_END.items()},
           "ReferenceSide": {v: k for k, v in REFERENCE_SIDE.items()}}
    parts = ["BoneType %s" % bone_type, "Side %s" % (side or "auto")]
    for k, v in props.items():
        if k in inv:
            v = inv[k].get(v, v)
        elif isinstance(v, (list, tuple)):
            v = ",".join("%g" % x for x in v)
        parts.append("%s %s" % (k, v))
    if "Units" not in props:
        parts.append("Units auto")
    return ", ".join(parts)


def prepare_bone(simple, path, what, bone_type="radius", side=None, props=None, reference=None,
                 landmarks=None, output=None, log=None, option_prefix=""):
    """Read the mesh file `path` (MESH_EXTENSIONS), run PrepareBone on it and, when `output`
    is given, write the result there (.vtp, inline binary, atomically: a temporary file in
    the same folder, then os.replace). Returns (PrepareBone proxy, vtkPolyData, warnings).

    what: the bone's name in the messages ("radius"); bone_type: radius, ulna or generic;
    side: left, right, or None / "auto" (unknown, or told by the reference); props: further
    PrepareBone properties (properties()); reference: a mesh file of the same bone type whose
    side is known (PrepareBone's Reference input); landmarks: a landmark file (DistalLandmark).
    log: a function of one string (progress lines: the settings, PrepareBone's report, its
    warnings, the result). option_prefix: that of the command-line options (add_arguments), for
    the flags named in the messages. Raises InputError for every problem of the input or the
    options."""
    log = log or (lambda m: None)
    props = dict(props or {})
    if bone_type not in BONE_TYPES:
        raise InputError("bone type of the %s must be one of %s, got %r"
                         % (what, ", ".join(BONE_TYPES), bone_type))
    side_word = str(side).strip().lower() if side else "auto"
    if side_word not in SIDES:
        raise InputError("side of the %s must be left, right or auto, got %r" % (what, side))
    t0 = time.time()
    reader, raw = read_polydata(simple, path, "%s mesh" % what, MESH_EXTENSIONS)
    if raw.GetNumberOfPolys() == 0:
        raise InputError("%s mesh %s has no polygons (%d points, %d cells of other types): give "
                         "a surface mesh" % (what, path, raw.GetNumberOfPoints(),
                                             raw.GetNumberOfCells()))
    inputs = dict(Input=reader)
    if reference:
        inputs["Reference"], _ = read_polydata(simple, reference, "%s reference" % what,
                                               MESH_EXTENSIONS)
    elif "ReferenceSide" in props or "SideRatioThreshold" in props:
        raise InputError("%s: --reference-side and --side-ratio-threshold need --reference"
                         % what)
    if landmarks:
        inputs["Landmarks"], _ = read_landmarks(simple, landmarks)
    if props.get("DistalEnd") == DISTAL_END["landmark"] and not landmarks:
        raise InputError("%s: --distal-end landmark needs --landmarks FILE and "
                         "--distal-landmark LABEL" % what)
    log("%s: %s (%d points, %d polygons); PrepareBone %s"
        % (what, path, raw.GetNumberOfPoints(), raw.GetNumberOfPolys(),
           describe(props, bone_type, side_word)))
    all_props = dict(props, BoneType=BONE_TYPES[bone_type], Side=SIDES[side_word])
    try:
        prep = simple.PrepareBone(**inputs, **all_props)
    except (AttributeError, ValueError, TypeError) as e:
        raise InputError("%s: PrepareBone does not accept these settings (%s): %s"
                         % (what, describe(props, bone_type, side_word), e))
    texts = []
    try:
        with _captured_display_text(texts):
            data, warnings = fetch_with_warnings(prep, "PrepareBone %s" % what)
    except InputError:
        raise
    except LigamentError as e:
        msg = str(e)
        if msg.startswith("PrepareBone %s failed: " % what):
            msg = msg[len("PrepareBone %s failed: " % what):]
        raise InputError("%s mesh %s: %s%s%s" % (what, path, msg, _hint(msg, option_prefix),
                                                  "" if msg.rstrip(". ").endswith("try again")
                                                  else "; fix the mesh or the options and "
                                                       "try again"))
    summary = (field(data, "PreparationSummary") or "").splitlines()
    for line in summary:          # PrepareBone's report, without its warnings (below)
        if line.strip() and not line.startswith("warning: "):
            log("%s:   %s" % (what, line))
    for line in "".join(texts).splitlines():    # anything else VTK printed meanwhile
        if line.strip() and line.strip() != "PrepareBone:" and line not in summary:
            log("%s: %s" % (what, line.strip()))
    for w in warnings:
        log("%s: warning: %s%s" % (what, w, _hint(w, option_prefix)))
    try:
        check_bone(simple, prep, "prepared %s" % what, path)
    except InputError as e:
        raise InputError("%s (PrepareBone took the units as %s, x%s: check --units / "
                         "--scale-factor)" % (e, field(data, "Units"), field(data, "UnitScale")))
    log("%s: prepared in %.1f s" % (what, time.time() - t0))
    if output:
        write_prepared(simple, what, prep, data, output, log)
    return prep, data, warnings


def write_prepared(simple, what, proxy, data, output, log=None):
    """Write a prepare_bone() result to `output` (.vtp: VTK XML, inline binary, with the
    field data; a temporary file in the same folder renamed into place). Returns output."""
    if not output.lower().endswith(".vtp"):
        raise InputError("the prepared %s is written as VTK XML PolyData: give a .vtp file "
                         "name, not %s" % (what, output))
    save_data(simple, output, proxy)
    if log:
        log("%s: -> %s (%d vertices, length %.1f mm, units %s x%g, side %s)"
            % (what, output, data.GetNumberOfPoints(), field(data, "BoneLength") or 0.0,
               field(data, "Units"), field(data, "UnitScale") or 1.0, field(data, "Side")))
    return output
