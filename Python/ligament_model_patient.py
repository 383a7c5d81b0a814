"""Model a patient (or a cohort): atlas landmarks onto the patient's bones, then every ligament.

    pvpython Python/ligament_model_patient.py --atlas DIR --bone radius=R.stl --bone ulna=U.stl \\
        --side right --output DIR [options]
    mpirun -np N pvbatch --symmetric Python/ligament_model_patient.py --atlas DIR \\
        --patients DIR --output DIR [options]                  (a cohort, subjects over ranks)

One patient: TransferLandmarks (the atlas model of each bone and side) -> every ligament of the
definition (LigamentSheet -> ExtrudeLigament -> TetrahedralizeLigament -> .feb/.inp) into
--output: <LIG>_sheet.vtp, <LIG>_solid.vtp, <LIG>_tets.vtu, <LIG>.feb, <LIG>.inp (static FE
models unless --fe-model mesh),
landmarks.csv, landmarks.mrk.json, metrics.csv, metrics.md, run.json (written as a hidden
partial folder, renamed into place when complete). With --prepare the bones are raw meshes (any
readable format and units): each is run through PrepareBone first (BoneType from its name, Side
from --side), written as prepared/<bone>.vtp in the output folder and used.

Cohort (--patients): files <subject>_[<side>_]<bone>.<ext> or <subject>/[<side>_]<bone>.<ext>;
one folder per subject in --output plus cohort.csv / cohort.md; finished subjects are skipped
on a re-run. See docs/Pipeline.md.

Exit status: 0 ok; 1 a step failed (cohort: a subject failed); 2 bad arguments or input;
130 interrupted. Messages on stderr.
"""

import argparse
import json
import os
import sys

from ligament_modeling import cli, pipeline, preparation
from ligament_modeling.ligaments import CONTACT_MODES, InputError


def parse_args(argv):
    ap = cli.parser(
        "ligament_model_patient",
        "Transfer the atlas landmarks to a patient's two bones and build every ligament of the "
        "definition (surface, solid, tetrahedra, FE files); or do it for a folder of patients "
        "(--patients, MPI ranks share the subjects).",
        "Exit status: 0 ok, 1 a step (or cohort subject) failed, 2 bad arguments or input, 130 "
        "interrupted.")
    ap.add_argument("--atlas", required=True, help="atlas folder (ligament_build_atlas.py)")
    ap.add_argument("--bone", action="append", default=[], metavar="NAME=PATH",
                    help="a bone of the patient, e.g. radius=p01_radius.stl (both bones of the "
                         "definition)")
    ap.add_argument("--patients", help="folder of patients instead of --bone (cohort mode)")
    ap.add_argument("--side", help="the patient's side, left or right (one patient: may be left "
                                   "out when the bone files carry PrepareBone's field data Side, "
                                   "which a given side must agree with; cohort: for subjects "
                                   "whose file names do not say it)")
    ap.add_argument("--output", required=True,
                    help="output folder (one patient: its files; cohort: one folder each)")
    ap.add_argument("--definition", help="ligament definition JSON (default: the atlas's)")
    ap.add_argument("--ligaments", help="comma-separated subset, e.g. CB,AB (default all)")
    ap.add_argument("--no-tets", action="store_true", help="no tetrahedral meshes / FE files")
    ap.add_argument("--fe-formats", default="feb,inp",
                    help="FE files written from the tetrahedra: feb, inp, both, or none")
    ap.add_argument("--fe-model", choices=("mesh", "static"), default="static",
                    help="FE files: static = ready-to-run static models (material with the "
                         "fibre direction per element, the radius contact nodes fixed, the ulna "
                         "contact nodes pulled along the fibres, a step, output requests; "
                         "CalculiX / FEBio run them as they are), mesh = the mesh, node sets "
                         "and surface only")
    ap.add_argument("--mirror", choices=("on", "off"),
                    help="force TransferLandmarks' mirroring of the model (skips the side check)")
    ap.add_argument("--no-bone-check", action="store_true",
                    help="do not check whether the bones were given swapped")
    ap.add_argument("--no-side-check", action="store_true",
                    help="do not check the side (saves two quick model fits)")
    ap.add_argument("--subject", help="subject name in the tables (default the output name)")
    ap.add_argument("--iterations", type=cli.numbers, default=None,
                    help="TransferLandmarks IterationCounts per fitting stage (default the "
                         "filter's)")
    ap.add_argument("--observation-noise", type=float, default=None,
                    help="TransferLandmarks ObservationNoise in mm (0 = the fit RMS)")
    cli.add_threads_argument(ap)
    ap.add_argument("--max-radius-edge-ratio", type=float, default=None,
                    help="TetGen quality bound (default the filter's)")
    ap.add_argument("--contact", choices=tuple(CONTACT_MODES), default="insert",
                    help="how the ligaments' contact points become bone vertices (LigamentSheet "
                         "ContactVertices): inserted into the bones, written as "
                         "<bone>_refined.vtp (default), snapped to existing bone vertices (the "
                         "paper), or projected only")
    ap.add_argument("--refine-landmarks", choices=("crest", "none"), default="crest",
                    help="crest (default): each transferred landmark moved onto its bone's "
                         "crest facing the other bone at its transferred height "
                         "(PlaceLandmarksByPercentage); none: the nearest bone vertex only "
                         "(the paper)")
    ap.add_argument("--force", action="store_true",
                    help="cohort: rebuild subjects whose folder is already complete")
    ap.add_argument("--isolate", action="store_true",
                    help="cohort: each subject in a child process of its own (a crash then "
                         "loses only that subject; default: every rank runs its subjects "
                         "in its own process)")
    cli.add_server_argument(ap)
    ap.add_argument("--options-json", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--only", default=None, metavar="S1,S2",
                    help="cohort: run only these subjects (comma-separated names)")
    prep = ap.add_argument_group(
        "raw bones", "--prepare runs PrepareBone on each bone first (as ligament_prepare.py "
        "does; BoneType from the bone's name, Side from --side) and writes the prepared bones as "
        "OUTPUT/prepared/<bone>.vtp (cohort: in each subject's folder); the --prepare-* options "
        "are PrepareBone's (defaults: the filter's)")
    prep.add_argument("--prepare", action="store_true",
                      help="the bone files are raw meshes (any readable format, mm/cm/m/um): "
                           "prepare them first")
    preparation.add_arguments(prep, only=preparation.PATIENT_OPTIONS, prefix="prepare-")
    return ap.parse_args(argv)


def options_of(args):
    opts = {}
    if args.options_json:
        opts.update(json.loads(args.options_json))
    if args.iterations:
        opts["IterationCounts"] = args.iterations
    if args.observation_noise is not None:
        opts["ObservationNoise"] = args.observation_noise
    if args.threads is not None:
        opts["NumberOfThreads"] = args.threads
    if args.max_radius_edge_ratio is not None:
        opts["max_radius_edge_ratio"] = args.max_radius_edge_ratio
    if args.contact != "insert":
        opts["contact"] = args.contact
    if args.refine_landmarks != "crest":
        opts["refine_landmarks"] = args.refine_landmarks
    if args.mirror:
        opts["mirror"] = args.mirror == "on"
    if args.no_bone_check:
        opts["check_bones"] = False
    if args.no_side_check:
        opts["check_side"] = False
    props = preparation.properties(args, prefix="prepare-")
    if args.prepare:
        opts["prepare"] = props
    elif props:
        raise InputError("the --prepare-* options need --prepare (they set PrepareBone for raw "
                         "bones)")
    return opts


def main(argv=None):
    args, status = cli.arguments(parse_args, argv)
    if args is None:
        return status
    state = {}

    def run():
        fe = [f.strip().lstrip(".") for f in args.fe_formats.split(",") if f.strip()]
        if fe in (["none"], []):
            fe = []
        elif fe == ["both"]:
            fe = ["feb", "inp"]
        bad = [f for f in fe if f not in ("feb", "inp")]
        if bad:
            raise InputError("--fe-formats: unknown %s (feb, inp, both or none)" % ", ".join(bad))
        opts = options_of(args)
        common = dict(definition=args.definition, ligaments=args.ligaments,
                      tetrahedralize=not args.no_tets, fe_formats=fe, fe_model=args.fe_model)
        if args.server:
            if args.patients:
                raise InputError("--server runs one patient (--bone); a cohort (--patients) "
                                 "runs in pvpython / pvbatch itself (MPI: its ranks)")
            cli.connect(args.server)
            print("[patient] pipelines on the pvserver %s" % args.server, flush=True)
        if args.patients:
            if args.bone:
                raise InputError("give either --bone (one patient) or --patients (a cohort)")
            summary = pipeline.model_cohort(args.atlas, args.patients, args.output,
                                            side=args.side, force=args.force,
                                            isolate=args.isolate, only=args.only,
                                            **common, **opts)
            state["failed"] = summary["failed"]
            return
        if not args.bone:
            raise InputError("give the patient's bones (--bone radius=PATH --bone ulna=PATH) "
                             "or a folder of patients (--patients DIR)")
        bones = {}
        for b in args.bone:
            name, sep, path = b.partition("=")
            if not sep or not name.strip() or not path.strip():
                raise InputError("--bone expects NAME=PATH, e.g. radius=p01_radius.stl, got %r"
                                 % b)
            if name.strip().lower() in bones:
                raise InputError("--bone %s given twice" % name.strip())
            bones[name.strip().lower()] = path.strip()
        pipeline.model_patient(args.atlas, bones, args.side, args.output, subject=args.subject,
                               **common, **opts)
        print("[patient] finished", flush=True)

    status = cli.run_tool("patient", run)
    if status == 0 and state.get("failed"):
        print("[patient] error: %d subject(s) failed (see %s)"
              % (state["failed"], os.path.join(args.output, "cohort.md")),
              file=sys.stderr, flush=True)
        return cli.EXIT_FAILED
    return status


if __name__ == "__main__":
    status = main()
    if status:  # no sys.exit on success: pvbatch under MPI must finalize
        sys.exit(status)
