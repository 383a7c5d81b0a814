"""Prepare raw bone meshes for LigamentModeling: PrepareBone on mesh files from the command line.

    pvpython Python/ligament_prepare.py RAW.stl --bone-type radius --side right --output OUT.vtp
    pvpython Python/ligament_prepare.py --bone radius=R.stl --bone ulna=U.obj --side left \\
        --output DIR                                    (several bones: DIR/<name>.vtp each)

Input: a surface mesh (.vtp .vtk .stl .ply .obj) in mm, cm, m or um (found automatically from
the bone type's expected length, or given: --units, --scale-factor). PrepareBone repairs it,
converts it to millimetres, remeshes it to about 3,000 vertices and finds its length axis,
ends and side; the result is written as VTK XML PolyData (.vtp, inline binary) with
PrepareBone's field data (BoneType, Units, UnitScale, BoneLength, LengthAxis, DistalEnd, Side,
... and PreparationSummary), each file written under a temporary name in its folder and renamed
into place. Progress and PrepareBone's report on stdout. All bones are prepared before any
file is written, so a bad bone leaves no output. See docs/PrepareBone.md.

Exit status: 0 ok; 1 a step failed; 2 bad arguments or input (message on stderr naming the
file and what to do); 130 interrupted.
"""

import os
import sys

from ligament_modeling import cli, preparation
from ligament_modeling.ligaments import InputError, MESH_EXTENSIONS


def parse_args(argv):
    ap = cli.parser("ligament_prepare",
                    "Make raw bone meshes model-ready with PrepareBone (repair, millimetres, "
                    "about 3,000 vertices, length axis, distal end, side) and write each as a "
                    ".vtp with PrepareBone's field data.",
                    "%s Readable meshes: %s." % (cli.EXIT_EPILOG, ", ".join(MESH_EXTENSIONS)),
                    show_defaults=False)
    ap.add_argument("input", nargs="?", help="one raw bone mesh (or use --bone)")
    ap.add_argument("--bone", action="append", default=[], metavar="NAME=PATH",
                    help="a bone to prepare, e.g. radius=raw_radius.stl (repeatable; written as "
                         "OUTPUT/NAME.vtp; radius and ulna set the bone type, other names are "
                         "generic bones)")
    ap.add_argument("--output", required=True,
                    help="the prepared .vtp (one input), or a folder (created): OUTPUT/<name>.vtp "
                         "for each --bone, OUTPUT/<input name>.vtp for one input")
    ap.add_argument("--bone-type", choices=tuple(preparation.BONE_TYPES),
                    help="PrepareBone BoneType of the one input (default: from --bone's NAME or "
                         "the file name when it says radius or ulna); sets the expected length "
                         "used for the units (radius 190-290 mm, ulna 210-320 mm, generic "
                         "--expected-length) and the distal-end rule")
    ap.add_argument("--side", choices=("left", "right", "auto"), default="auto",
                    help="the body side, written as field data Side; auto: told by --reference "
                         "when given, else unknown")
    ap.add_argument("--reference", action="append", default=[], metavar="[NAME=]PATH",
                    help="a bone of the same type whose side is known (its field data Side or "
                         "--reference-side): PrepareBone's Reference input, which tells the "
                         "side when --side is auto; NAME=PATH for one of several --bone")
    ap.add_argument("--landmarks", metavar="FILE",
                    help="landmark file (.csv .mrk.json .fcsv .json .pp .vtp) in the prepared "
                         "bone's mm, for --distal-landmark (one input only)")
    preparation.add_arguments(ap)
    return ap.parse_args(argv)


def _named(items, option, example):
    out = {}
    for b in items:
        name, sep, path = b.partition("=")
        if not sep or not name.strip() or not path.strip():
            raise InputError("%s expects NAME=PATH, e.g. %s, got %r" % (option, example, b))
        key = name.strip().lower()
        if key in out:
            raise InputError("%s %s given twice" % (option, name.strip()))
        out[key] = path.strip()
    return out


def plan(args):
    """[(name, input, output, bone type, reference)] of the bones to prepare."""
    if args.input and args.bone:
        raise InputError("give either one input file or --bone NAME=PATH (several bones), "
                         "not both")
    if not args.input and not args.bone:
        raise InputError("give the raw bone mesh (ligament_prepare.py RAW.stl --output OUT.vtp) "
                         "or --bone NAME=PATH (e.g. --bone radius=raw_radius.stl)")
    out = os.path.abspath(args.output)
    refs = {}
    if args.bone:
        bones = _named(args.bone, "--bone", "radius=raw_radius.stl")
        if args.bone_type and len(bones) > 1:
            raise InputError("--bone-type applies to one bone; with several --bone the names "
                             "say the types (radius, ulna, anything else generic)")
        if out.lower().endswith(".vtp") and len(bones) > 1:
            raise InputError("--output %s: with several --bone give a folder (each bone is "
                             "written as <folder>/<name>.vtp)" % args.output)
        bare = [r for r in args.reference if "=" not in r]
        if bare and len(bones) > 1:
            raise InputError("--reference %s: with several --bone give NAME=PATH" % bare[0])
        refs = _named([r for r in args.reference if "=" in r], "--reference",
                      "radius=reference_radius.vtp")
        for n in refs:
            if n not in bones:
                raise InputError("--reference %s=...: no --bone %s (bones: %s)"
                                 % (n, n, ", ".join(bones)))
        if bare:
            refs[next(iter(bones))] = bare[0]
        items = []
        for name, path in bones.items():
            target = out if out.lower().endswith(".vtp") else os.path.join(out, name + ".vtp")
            items.append((name, path, target, args.bone_type or preparation.bone_type_of(name),
                          refs.get(name)))
    else:
        path = args.input
        if len(args.reference) > 1:
            raise InputError("one input takes one --reference")
        ref = args.reference[0].partition("=")[2] if args.reference and "=" in args.reference[0] \
            else (args.reference[0] if args.reference else None)
        kind = args.bone_type or preparation.guess_bone_type(path)
        if kind is None:
            raise InputError("the bone type of %s is not known: give --bone-type radius, ulna or "
                             "generic (the file name says neither radius nor ulna)" % path)
        stem = os.path.splitext(os.path.basename(path))[0]
        target = out if out.lower().endswith(".vtp") else os.path.join(out, stem + ".vtp")
        items = [(kind, path, target, kind, ref)]
    for name, path, _, _, ref in items:
        for what, f in (("%s mesh" % name, path), ("%s reference" % name, ref)):
            if f is None:
                continue
            if not os.path.isfile(f):
                raise InputError("%s not found: %s; give the path of a mesh file (%s)"
                                 % (what, f, ", ".join(MESH_EXTENSIONS)))
            if not f.lower().endswith(MESH_EXTENSIONS):
                raise InputError("%s %s: not a readable mesh format; give one of %s"
                                 % (what, f, ", ".join(MESH_EXTENSIONS)))
    if args.landmarks and len(items) > 1:
        raise InputError("--landmarks applies to one bone (give one input)")
    targets = [t for _, _, t, _, _ in items]
    for name, path, target, _, _ in items:
        if os.path.exists(path) and os.path.exists(target) and os.path.samefile(path, target):
            raise InputError("--output would overwrite the input %s: choose another file or "
                             "folder" % path)
        if targets.count(target) > 1:
            raise InputError("two bones would be written to %s" % target)
    return items


def main(argv=None):
    args, status = cli.arguments(parse_args, argv)
    if args is None:
        return status

    def log(message):
        print("[prepare] %s" % message, flush=True)

    def run():
        import ligament_modeling as lm
        from ligament_modeling import files
        items = plan(args)
        props = preparation.properties(args)
        old = lm.install_signal_handlers()   # SIGTERM: no temporary file left behind
        try:
            lm.load_plugin()
            from paraview import simple
            if not hasattr(simple, "PrepareBone"):
                raise lm.LigamentError("the LigamentModeling plugin at %s lacks PrepareBone: "
                                       "rebuild it from this source tree" % lm.plugin_path())
            done = []
            for name, path, target, kind, ref in items:    # all bones first, then the files
                proxy, data, _ = preparation.prepare_bone(
                    simple, path, name, bone_type=kind, side=args.side, props=props,
                    reference=ref, landmarks=args.landmarks, log=log)
                done.append((name, target, proxy, data))
            for folder in sorted({os.path.dirname(t) for _, t, _, _ in done}):
                files.make_output_folder(folder, error=InputError)
            for name, target, proxy, data in done:
                preparation.write_prepared(simple, name, proxy, data, target, log)
        finally:
            lm.restore_signal_handlers(old)
        log("finished: %d bone%s prepared" % (len(items), "" if len(items) == 1 else "s"))

    return cli.run_tool("prepare", run)


if __name__ == "__main__":
    status = main()
    if status:
        sys.exit(status)
