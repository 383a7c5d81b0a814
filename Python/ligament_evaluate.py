"""Evaluate generated ligaments and landmarks against a ground truth (the paper's tables).

One subject:
    pvpython Python/ligament_evaluate.py --generated OUT/subj018 --truth TRUTHDIR \\
        [--truth-landmarks FILE ...] --output EVAL
A cohort (every held-out subject of a cohort.json that has a folder GENERATED/<subject>):
    pvpython Python/ligament_evaluate.py --cohort Data/demo/cohort --generated OUT --output EVAL

The generated folder is a patient folder of the pipeline: <LIG>_solid.vtp, <LIG>_sheet.vtp and
landmarks.csv (label,x,y,z[,bone,sd_mm]). Truth ligaments in TRUTHDIR are found as
<subject>_truth_<LIG>_solid.vtp, truth_<LIG>_solid.vtp or <LIG>_solid.vtp; truth landmarks
from --truth-landmarks (any landmark file format), else the *_landmarks.csv files of
TRUTHDIR whose name starts with the subject (or landmarks.csv).

Writes into EVAL (atomically): similarity.csv, landmarks.csv, midpoints.csv, widths.csv,
evaluation.md (ours beside the paper's values), results.json and distances/ (every generated
solid with its per-vertex Distance to the truth, for ligament_report.py).

Exit status: 0 done; 1 a computation failed; 2 bad arguments or missing / inconsistent inputs
(missing files, labels that do not match).
"""

import glob
import os
import shutil
import sys

import ligament_modeling as lm
from ligament_modeling import cli, evaluation as ev
from ligament_modeling.definition import DefinitionError, load_definition
from ligament_modeling.files import make_output_folder
from ligament_modeling.ligaments import InputError

ROOT = lm.project_root()


def log(message):
    print("[evaluate] %s" % message, flush=True)


class UsageError(InputError):
    """Bad arguments: exit status 2."""


def parse_args(argv):
    ap = cli.parser("ligament_evaluate",
                    "Compare generated ligament meshes and landmarks with the ground truth: "
                    "Hausdorff, mean Euclidean, average symmetric and RMS symmetric surface "
                    "distances per ligament and dataset, landmark and mid-point errors, "
                    "realised widths; CSV and Markdown tables beside the paper's values.")
    ap.add_argument("--generated", required=True,
                    help="generated subject folder; with --cohort, the folder holding one "
                         "subfolder per subject")
    ap.add_argument("--truth", help="folder of the truth ligaments (one subject)")
    ap.add_argument("--truth-landmarks", nargs="+", default=None,
                    help="truth landmark files (merged; any supported format)")
    ap.add_argument("--subject", help="subject name (default: the generated folder's name)")
    ap.add_argument("--cohort", help="cohort folder with cohort.json (cohort mode)")
    ap.add_argument("--condition", default="",
                    help="name of the condition, e.g. 'known' (ligaments from the known "
                         "insertion sites) or 'transferred' (from the shape-model landmarks): "
                         "these two are set beside the paper's columns")
    ap.add_argument("--no-landmarks", action="store_true", help="skip the landmark errors")
    ap.add_argument("--definition", default=os.path.join(ROOT, "Data", "iom_definition.json"))
    ap.add_argument("--ligaments", help="comma-separated subset (default all)")
    ap.add_argument("--threads", type=int, default=2, help="MeshSimilarity threads")
    ap.add_argument("--output", required=True, help="folder for the tables (created)")
    return ap.parse_args(argv)


def merge_landmark_files(paths):
    from ligament_modeling.landmarks import LandmarkError
    out = {}
    for p in paths:
        try:
            pts = ev.read_generated_landmarks(p)[0]
        except LandmarkError as e:
            raise ev.EvaluationError(str(e))
        dup = [l for l in pts if l in out]
        if dup:
            raise ev.EvaluationError("truth landmark %s given twice (again in %s)"
                                     % (", ".join(dup), p))
        out.update(pts)
    return out


def truth_landmark_files(folder, subject):
    files = sorted(glob.glob(os.path.join(folder, "%s_*landmarks.csv" % glob.escape(subject))))
    if not files and os.path.isfile(os.path.join(folder, "landmarks.csv")):
        files = [os.path.join(folder, "landmarks.csv")]
    return files


def cohort_jobs(args, definition, names):
    from ligament_modeling.cohort import load_manifest
    manifest = load_manifest(args.cohort)
    jobs = []
    for s in manifest["subjects"]:
        if s["split"] != "heldout":
            continue
        gen = os.path.join(args.generated, s["subject"])
        if not os.path.isdir(gen):
            log("%s: no folder %s, skipped" % (s["subject"], gen))
            continue
        truth = {k: os.path.join(args.cohort, v["file"]) for k, v in s["truth"].items()}
        lms = [os.path.join(args.cohort, v) for k, v in s["files"].items()
               if k.endswith("_landmarks")]
        bones = {k: os.path.join(args.cohort, v) for k, v in s["files"].items()
                 if not k.endswith("_landmarks")}
        jobs.append({"subject": s["subject"], "generated": gen, "truth": truth,
                     "truth_landmark_files": lms, "bones": bones, "side": s["side"]})
    if not jobs:
        raise ev.EvaluationError("no held-out subject of %s has a folder in %s (expected "
                                 "%s/<subject>)" % (args.cohort, args.generated, args.generated))
    return jobs


def single_job(args, names):
    if not args.truth:
        raise UsageError("give --truth DIR (one subject) or --cohort DIR")
    if not os.path.isdir(args.truth):
        raise ev.EvaluationError("truth folder not found: %s" % args.truth)
    subject = args.subject or os.path.basename(os.path.normpath(args.generated))
    truth = ev.find_truth_ligaments(args.truth, names, subject)
    missing = [n for n in names if n not in truth]
    if missing:
        raise ev.EvaluationError("%s: no truth mesh for %s (looked for %s_truth_<LIG>_solid.vtp, "
                                 "truth_<LIG>_solid.vtp, <LIG>_solid.vtp)"
                                 % (args.truth, ", ".join(missing), subject))
    files = args.truth_landmarks
    if files is None and not args.no_landmarks:
        files = truth_landmark_files(args.truth, subject)
        if not files:
            raise ev.EvaluationError("%s: no truth landmarks (%s_*landmarks.csv or landmarks.csv); "
                                     "give --truth-landmarks or --no-landmarks"
                                     % (args.truth, subject))
    return [{"subject": subject, "generated": args.generated, "truth": truth,
             "truth_landmark_files": files or [], "bones": {}, "side": None}]


def run(args):
    try:
        definition = load_definition(args.definition)
    except DefinitionError as e:
        raise ev.EvaluationError(str(e))
    names = definition.names()
    if args.ligaments:
        wanted = [s.strip() for s in args.ligaments.split(",") if s.strip()]
        unknown = [w for w in wanted if w not in names]
        if unknown:
            raise UsageError("--ligaments: unknown %s (the definition has %s)"
                             % (", ".join(unknown), ", ".join(names)))
        names = wanted
    if not os.path.isdir(args.generated):
        raise ev.EvaluationError("generated folder not found: %s" % args.generated)
    jobs = cohort_jobs(args, definition, names) if args.cohort else single_job(args, names)
    out = os.path.abspath(args.output)
    created = not os.path.exists(out)
    make_output_folder(out, UsageError)
    # distances go to a hidden partial folder, renamed to distances/ when everything worked
    partial = os.path.join(out, ".distances.partial-%d" % os.getpid())
    try:
        lm.load_plugin()
        results = []
        for i, job in enumerate(jobs):
            log("subject %d/%d: %s (%s)" % (i + 1, len(jobs), job["subject"], job["generated"]))
            truth_lms = None
            if not args.no_landmarks:
                truth_lms = merge_landmark_files(job["truth_landmark_files"])
            res = ev.evaluate_subject(job["generated"], job["truth"], truth_lms, definition,
                                      names, job["subject"], args.condition, args.threads, log,
                                      distance_dir=partial)
            res["bones"] = job["bones"]
            res["generated"] = os.path.abspath(job["generated"])
            res["truth_landmark_files"] = job["truth_landmark_files"]
            res["side"] = job["side"]
            results.append(res)
        final = os.path.join(out, "distances")
        for r in results:
            for x in r["ligaments"]:
                if x.get("distance_file"):
                    x["distance_file"] = os.path.join(final, os.path.basename(x["distance_file"]))
        if os.path.isdir(final):
            shutil.rmtree(final)
        os.replace(partial, final)
        write_results(out, results, args)
    finally:
        if os.path.exists(partial):
            shutil.rmtree(partial, ignore_errors=True)
        if created and os.path.isdir(out) and not os.listdir(out):
            os.rmdir(out)
    return results


def write_results(out, results, args=None, notes=()):
    paths = ev.write_results(out, results, vars(args) if args is not None else {}, notes)
    summary = ev.summarise(results)
    for cond, sims in summary["similarity"].items():
        log("dataset%s: Hausdorff %.2f, mean Euclidean %.2f, ASSD %.2f, RMS %.2f mm "
            "(n = %d ligaments)" % (" (%s)" % cond if cond else "",
                                    sims["hausdorff_mm"]["mean"],
                                    sims["mean_euclidean_mm"]["mean"], sims["assd_mm"]["mean"],
                                    sims["rmssd_mm"]["mean"], sims["hausdorff_mm"]["n"]))
    log("wrote %s in %s" % (", ".join(sorted(paths)), out))
    return paths


def main(argv=None):
    from ligament_modeling.cli import run_tool
    args = parse_args(sys.argv[1:] if argv is None else argv)
    status = run_tool("evaluate", run, args)
    if status == 0:
        log("finished")
    return status


if __name__ == "__main__":
    status = main()
    if status:
        sys.exit(status)
