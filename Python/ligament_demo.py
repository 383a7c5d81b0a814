"""LigamentModeling main job: the paper's protocol on the built-in demo cohort.

    pvbatch Python/ligament_demo.py --output DIR [options]          (or ./setup.sh demo)
    pvbatch Python/ligament_demo.py --single-subject --output DIR   (the former single-subject
                                                                     job, ligament_single_subject.py)

On the demo cohort Data/demo/cohort (12 training + 3 held-out forearms, right and left, made
from the real radius/ulna pairs of Data/bones by smooth deformations, with true insertion sites
and truth ligaments; ligament_modeling.cohort):

 1. atlas: pipeline.build_atlas on the training subjects (one PCA model per bone and side);
 2. held-out subjects: pipeline.model_patient (landmark transfer, all five ligaments as
    sheet, solid, tetrahedra, FEBio and Abaqus files) -> DIR/patients/<subject>/transferred;
 3. the same ligaments from the subject's true insertion sites and widths (the paper's known
    insertion sites) -> DIR/patients/<subject>/known;
 4. leave-one-out landmark error over the training subjects (protocol.loo_full by default: an
    atlas without subject i and model_patient on its bones alone, as a patient; --loo fast:
    CrossValidateShapeModel, which poses the left-out shape from its own true landmarks)
    -> DIR/loo/;
 5. evaluation of both ligament sets against the truth ligaments and of the transferred
    landmarks against the true ones (MeshSimilarity: Hausdorff, mean Euclidean, average
    symmetric, RMS; mid-point errors; widths) -> DIR/evaluation/;
 6. report (renders, plots, report.md/html; Python/ligament_report.py, under a private Xvfb when
    there is no display) -> DIR/report/; summary.md and run.json in DIR.

Every file is written atomically. Progress lines start with [demo]. Exit status: 0 done;
1 a step failed; 2 bad arguments or inputs.
"""

import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

import ligament_modeling as lm  # noqa: E402
from ligament_modeling import evaluation as ev  # noqa: E402
from ligament_modeling import protocol  # noqa: E402
from ligament_modeling.definition import DefinitionError, load_definition  # noqa: E402
from ligament_modeling.files import make_output_folder, write_text  # noqa: E402
from ligament_modeling.ligaments import InputError  # noqa: E402

ROOT = lm.project_root()
STEPS = 6


def log(message):
    print("[demo] %s" % message, flush=True)


def sublog(prefix):
    return lambda m: log("  %s%s" % (prefix, m))


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="pvbatch Python/ligament_demo.py",
        description="The paper's protocol on the built-in demo cohort (deformed real bones): atlas from "
                    "the training subjects, IOM ligaments of the held-out subjects, "
                    "leave-one-out landmark error, ligaments from known insertion sites and "
                    "from transferred landmarks against the truth, report. "
                    "--single-subject runs the former single-subject job instead "
                    "(see pvbatch Python/ligament_single_subject.py --help).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--output", required=True, help="folder for the results (created)")
    ap.add_argument("--cohort", default=os.path.join(ROOT, "Data", "demo", "cohort"),
                    help="cohort folder with cohort.json, training/, heldout/, truth/")
    ap.add_argument("--definition", default=os.path.join(ROOT, "Data", "iom_definition.json"))
    ap.add_argument("--rank", type=int, default=40,
                    help="GP rank of the shape models (BuildShapeModel Rank)")
    ap.add_argument("--iterations", default="10,15,20,30",
                    help="L-BFGS iterations of the four fitting stages (IterationCounts)")
    ap.add_argument("--loo", choices=("full", "fast", "off"), default="full",
                    help="leave-one-out: full = an atlas without each subject + model_patient "
                         "on its bones alone (the paper's protocol, about 12 atlases); fast = "
                         "CrossValidateShapeModel per bone and side (the left-out shape posed "
                         "from its own true landmarks: easier than a patient); off")
    ap.add_argument("--no-tets", action="store_true",
                    help="no tetrahedral meshes / FE files for the held-out subjects")
    ap.add_argument("--fe-model", choices=("mesh", "static"), default="static",
                    help="FE files of the held-out subjects: static = ready-to-run static "
                         "models (CalculiX / FEBio run them as they are), mesh = the mesh only")
    ap.add_argument("--no-report", action="store_true", help="skip the renders and plots")
    ap.add_argument("--threads", type=int, default=2, help="MeshSimilarity threads")
    return ap.parse_args(argv)


class Job:
    def __init__(self, args):
        self.args = args
        self.out = os.path.abspath(args.output)
        self.times = {}
        self.failed = {}  # (subject, condition): ligaments not built
        self.t0 = time.time()

    def step(self, k, what):
        log("step %d/%d: %s (%.0f s so far)" % (k, STEPS, what, time.time() - self.t0))

    def setup(self):
        a = self.args
        try:
            self.definition = load_definition(a.definition)
        except DefinitionError as e:
            raise InputError(str(e))
        try:
            self.iterations = [int(x) for x in a.iterations.split(",")]
        except ValueError:
            raise InputError("--iterations: give integers separated by commas, e.g. 10,15,20,30")
        if a.rank < 1 or any(i < 1 for i in self.iterations):
            raise InputError("--rank and --iterations must be positive")
        from ligament_modeling.cohort import load_manifest
        try:
            self.manifest = load_manifest(a.cohort)
        except lm.LigamentError as e:
            raise InputError(str(e))
        self.cohort = os.path.abspath(a.cohort)
        self.heldout = [s for s in self.manifest["subjects"] if s["split"] == "heldout"]
        for s in self.manifest["subjects"]:
            for rel in list(s["files"].values()) + [t["file"] for t in s["truth"].values()]:
                if not os.path.isfile(os.path.join(self.cohort, rel)):
                    raise InputError("cohort %s: missing %s (regenerate it: see %s/README.md)"
                                     % (a.cohort, rel, a.cohort))
        make_output_folder(self.out, InputError)
        lm.load_plugin()
        from paraview import simple
        self.simple = simple
        self.model_options = {"Rank": a.rank, "IterationCounts": self.iterations}
        log("plugin %s" % lm.plugin_path())
        log("cohort %s (from the real pairs %s): %d training, %d held-out subjects; "
            "definition %s: %s"
            % (self.cohort, ", ".join(self.manifest.get("sources", {})) or "?",
               len(self.manifest["training"]), len(self.heldout),
               os.path.basename(self.definition.path), ", ".join(self.definition.names())))

    def bone_paths(self, s):
        return {b: os.path.join(self.cohort, s["files"][b]) for b in self.definition.bones.values()}

    def truth_landmarks(self, s):
        pts = {}
        for b in self.definition.bones.values():
            pts.update(lmio_read(os.path.join(self.cohort, s["files"][b + "_landmarks"])))
        return pts

    def true_widths(self, s):
        """{LIG: (width on the radius, on the ulna)}: the subject's true widths (mid-point
        ligaments) and the distances of its true end sites (four-landmark ligaments)."""
        import numpy as np
        marks = self.truth_landmarks(s)
        out = {}
        for lig in self.definition.ligaments:
            if lig.mode == "four_landmarks":
                role = {l.role: l.label for l in lig.landmarks}
                out[lig.name] = tuple(float(np.linalg.norm(np.subtract(marks[role[a]], marks[role[b]])))
                                      for a, b in (("BoneA1", "BoneA2"), ("BoneB1", "BoneB2")))
            else:
                out[lig.name] = tuple(s["true_widths_mm"][lig.name])
        return out

    def run(self):
        from ligament_modeling import pipeline
        from ligament_modeling.cohort import subject_definition
        a = self.args
        self.setup()
        # 1. atlas
        self.step(1, "atlas from the %d training subjects" % len(self.manifest["training"]))
        t = time.time()
        atlas_path = pipeline.build_atlas(os.path.join(self.cohort, "training"),
                                          os.path.join(self.out, "atlas"), self.definition,
                                          progress=sublog(""), pool_sides=True,
                                          **self.model_options)
        atlas = pipeline.load_atlas(atlas_path)
        self.times["atlas"] = time.time() - t
        # 2. held-out subjects: transferred landmarks
        self.step(2, "held-out subjects %s: landmark transfer and ligaments"
                  % ", ".join(s["subject"] for s in self.heldout))
        t = time.time()
        patients = os.path.join(self.out, "patients")
        self.transferred = {}
        for s in self.heldout:
            out = os.path.join(patients, s["subject"], "transferred")
            os.makedirs(os.path.dirname(out), exist_ok=True)
            try:
                res = pipeline.model_patient(atlas, self.bone_paths(s), s["side"], out,
                                             self.definition, tetrahedralize=not a.no_tets,
                                             fe_model=a.fe_model,
                                             progress=sublog("%s: " % s["subject"]),
                                             subject=s["subject"])
            except lm.LigamentError as e:
                # Ligaments that fail from the transferred landmarks (for example a sheet that
                # would pass through a bone) are a result too: reported, not the end of the job.
                res = getattr(e, "result", None)
                if res is None:
                    raise
                log("  %s: %s" % (s["subject"], e))
            self.transferred[s["subject"]] = res
            self.failed[(s["subject"], "transferred")] = list(res.get("failed", []))
        self.times["patients"] = time.time() - t
        # 3. known insertion sites
        self.step(3, "ligaments from the known insertion sites (true sites and widths)")
        t = time.time()
        for s in self.heldout:
            rows, failed = protocol.known_site_ligaments(
                self.simple, self.bone_paths(s), self.truth_landmarks(s),
                subject_definition(self.definition, self.true_widths(s)),
                os.path.join(patients, s["subject"], "known"),
                progress=sublog("%s known: " % s["subject"]), fe_model=a.fe_model)
            self.failed[(s["subject"], "known")] = list(failed)
            if failed:
                log("  %s: from the true sites, %s failed" % (s["subject"], ", ".join(failed)))
        self.times["known"] = time.time() - t
        # 4. leave-one-out
        self.step(4, "leave-one-out landmark error (%s)" % a.loo)
        t = time.time()
        self.loo_rows, self.loo_csv = [], None
        if a.loo != "off":
            training = os.path.join(self.cohort, "training")
            if a.loo == "fast":
                self.loo_rows = protocol.loo_fast(training, self.definition, self.model_options,
                                                  sublog(""))
                self.loo_method = ("fast: CrossValidateShapeModel per bone and side, the "
                                   "left-out shape posed from its own true landmarks, Rank %d"
                                   % a.rank)
            else:
                self.loo_rows = protocol.loo_full(training, os.path.join(self.out, "loo", "folds"),
                                                  self.definition, self.model_options, sublog(""))
                self.loo_method = ("full: an atlas without the subject, model_patient on its "
                                   "bones alone, Rank %d" % a.rank)
            os.makedirs(os.path.join(self.out, "loo"), exist_ok=True)
            self.loo_csv = os.path.join(self.out, "loo", "loo_landmarks.csv")
            write_text(self.loo_csv, ",".join(protocol.LOO_COLUMNS) + "\n" + "".join(
                "%s,%s,%s,%s,%.6f\n" % tuple(r[c] for c in protocol.LOO_COLUMNS)
                for r in self.loo_rows))
            write_text(os.path.join(self.out, "loo", "loo.md"), "\n".join(
                ["# Leave-one-out landmark error (demo cohort)", ""] +
                protocol.loo_markdown(self.loo_rows, self.loo_method,
                                      ev.PAPER["loo_landmark_error_mm"])) + "\n")
        self.times["loo"] = time.time() - t
        # 5. evaluation
        self.step(5, "evaluation against the truth")
        t = time.time()
        results = []
        for s in self.heldout:
            truth = {k: os.path.join(self.cohort, v["file"]) for k, v in s["truth"].items()}
            for cond in ("known", "transferred"):
                gen = os.path.join(patients, s["subject"], cond)
                built = [n for n in self.definition.names()
                         if n not in self.failed.get((s["subject"], cond), [])]
                if not built:
                    continue
                res = ev.evaluate_subject(
                    gen, truth, self.truth_landmarks(s) if cond == "transferred" else None,
                    self.definition, built, s["subject"], cond, a.threads, sublog(""),
                    distance_dir=os.path.join(self.out, "evaluation", "distances"),
                    true_widths=self.true_widths(s))
                res["bones"] = self.bone_paths(s)
                res["generated"] = gen
                res["truth_landmark_files"] = [
                    os.path.join(self.cohort, s["files"][b + "_landmarks"])
                    for b in self.definition.bones.values()]
                res["side"] = s["side"]
                res["failed"] = self.failed.get((s["subject"], cond), [])
                results.append(res)
        self.results = results
        self.summary = ev.summarise(results)
        notes = self.notes()
        ev.write_results(os.path.join(self.out, "evaluation"), results, vars(a), notes)
        self.times["evaluation"] = time.time() - t
        # 6. report
        t = time.time()
        if a.no_report:
            self.step(6, "report skipped (--no-report)")
        else:
            self.step(6, "report (renders, plots)")
            self.report()
        self.times["report"] = time.time() - t
        self.write_summary()

    # ------------------------------------------------------------------------------------
    def notes(self):
        return ["**The data**: the demo cohort of `ligament_modeling.cohort`: forearms made "
                "from four real radius/ulna pairs (OpenSim models and openforge, Data/bones) "
                "by a statistical family of smooth deformations; each subject's true insertion "
                "sites and widths are drawn from published variation and its truth ligaments "
                "made by a construction of their own (curved fibres along the crests, varying "
                "thickness), not by the method. The paper's numbers are from cadaver specimens "
                "against manual segmentations: the comparison shows how the method behaves, not "
                "a validation.", ""]

    def protocol_table(self):
        sim = self.summary["similarity"]
        paper = ev.PAPER["similarity"]
        lines = ["| quantity | ours: known insertion sites | paper: known insertion sites "
                 "| ours: shape-model landmarks | paper: shape-model landmarks |",
                 "|---|---|---|---|---|"]

        def num(v):
            return "%.2f" % v if v is not None else "(none)"
        for key, _, title in ev.METRICS:
            lines.append("| %s | %s | %s | %s | %s |"
                         % (title, num(sim["known"][key]["mean"]), num(paper["known"].get(key)),
                            num(sim["transferred"][key]["mean"]),
                            num(paper["transferred"].get(key))))
        if self.loo_rows:
            m = protocol.loo_summary(self.loo_rows)["all"]
            lines.append("| leave-one-out landmark error, mean (median) mm, %s | | | %.2f (%.2f) "
                         "| %.2f |" % (self.loo_method.split(":")[0], m["mean"], m["median"],
                                       ev.PAPER["loo_landmark_error_mm"]))
        total = len(self.heldout) * len(self.definition.ligaments)
        built = {c: total - sum(len(v) for (subj, cond), v in self.failed.items() if cond == c)
                 for c in ("known", "transferred")}
        lines.append("| ligaments built (of %d) | %d | | %d | |"
                     % (total, built["known"], built["transferred"]))
        lmk = self.summary["landmarks"].get("transferred")
        if lmk:
            lines.append("| held-out transferred landmark error, mean (mm) | | | %.2f | |"
                         % lmk["mean"])
        n = sim["known"]["hausdorff_mm"]["n"]
        return ["## The paper's protocol: ours beside theirs", "",
                "Similarity: averages over %d ligaments of %d held-out subjects (paper: 15 "
                "ligaments in 5 specimens); leave-one-out (%s): %d training subjects (paper: 18 "
                "forearms). Known insertion sites: the subject's true sites and widths; "
                "shape-model landmarks: transferred from the atlas, with the definition's "
                "(population) widths. The paper's d_ME is in the mean squared distance row "
                "(mm^2): %s." % (n, len(self.heldout), getattr(self, "loo_method", "off"),
                                  len(self.manifest["training"]), ev.PAPER["d_ME_note"]),
                ""] + lines

    def report(self):
        tool = os.path.join(HERE, "ligament_report.py")
        notes = os.path.join(self.out, "evaluation", "protocol.md")
        write_text(notes, "\n".join(self.notes() + self.protocol_table() + [""] + (
            ["## Leave-one-out", ""] + protocol.loo_markdown(self.loo_rows, self.loo_method,
                                                             ev.PAPER["loo_landmark_error_mm"])
            if self.loo_rows else [])) + "\n")
        cmd = ["pvbatch", tool, "--evaluation", os.path.join(self.out, "evaluation"),
               "--output", os.path.join(self.out, "report"), "--notes-file", notes,
               "--title", "IOM modelling on the demo cohort (deformed real bones)"]
        if self.loo_csv:
            cmd += ["--loo", self.loo_csv]
        env = dict(os.environ)
        env.setdefault("LIGAMENT_PLUGIN", lm.plugin_path())
        env["PYTHONPATH"] = HERE + os.pathsep + env.get("PYTHONPATH", "")
        proc = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              text=True)
        for line in proc.stdout.splitlines():
            if line.startswith("[report]"):
                log("  " + line)
        if proc.returncode != 0:
            raise lm.LigamentError("the report failed (exit %d):\n%s"
                                   % (proc.returncode, proc.stdout[-3000:]))

    def write_summary(self):
        total = time.time() - self.t0
        lines = ["# Main job: the paper's protocol on the demo cohort", ""]
        lines += self.notes() + self.protocol_table()
        lines += ["", "Times (s): " + ", ".join("%s %.1f" % kv for kv in self.times.items())
                  + ", total %.1f." % total, "",
                  "Files: `atlas/`, `patients/<subject>/{transferred,known}/`, `loo/`, "
                  "`evaluation/` (tables: evaluation.md), `report/` (report.md, report.html)."]
        write_text(os.path.join(self.out, "summary.md"), "\n".join(lines) + "\n")
        sim = self.summary["similarity"]
        info = {"cohort": self.cohort, "seed": self.manifest["seed"],
                "options": vars(self.args), "plugin": lm.plugin_path(),
                "times_s": {k: round(v, 2) for k, v in self.times.items()},
                "total_s": round(total, 2),
                "similarity": {c: {k: sim[c][k]["mean"] for k, _, _ in ev.METRICS}
                               for c in sim},
                "transferred_landmark_error_mm": self.summary["landmarks"].get("transferred"),
                "loo": protocol.loo_summary(self.loo_rows) if self.loo_rows else None,
                "loo_method": getattr(self, "loo_method", None),
                "fe_model": self.args.fe_model,
                "tet_quality": {subject: {lig: v["tet_quality"] for lig, v in
                                          res.get("ligaments", {}).items() if "tet_quality" in v}
                                for subject, res in getattr(self, "transferred", {}).items()},
                "paper": ev.PAPER}
        write_text(os.path.join(self.out, "run.json"), json.dumps(info, indent=1) + "\n")
        for line in self.protocol_table()[4:]:  # the table rows
            log(line)
        log("wrote summary.md, run.json, evaluation/, report/ in %s (%.1f s)" % (self.out, total))


def lmio_read(path):
    from ligament_modeling import landmarks as lmio
    try:
        return lmio.read_landmarks(path)
    except lmio.LandmarkError as e:
        raise InputError(str(e))


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    import ligament_single_subject
    if "--single-subject" in argv:
        return ligament_single_subject.main([x for x in argv if x != "--single-subject"])
    return ligament_single_subject.run_job(Job(parse_args(argv)))


if __name__ == "__main__":
    status = main()
    if status:  # no sys.exit on success: pvbatch under MPI must finalize
        sys.exit(status)
