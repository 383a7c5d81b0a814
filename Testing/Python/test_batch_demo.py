"""Runs the main job (Python/ligament_demo.py, ./setup.sh demo) on the built-in demo cohort
(forearms made from the real bones of Data/bones by smooth deformations, each with its own
true insertion sites and widths and truth ligaments of an independent construction:
Data/demo/cohort/README.md) into a temporary folder and checks every output and its numbers:
the atlas, the held-out subjects' ligaments (sheet, solid, tets, FE files) from transferred and
from true landmarks, the leave-one-out table, the evaluation against the truth ligaments and the
report. The former single-subject job is tested by test_batch_single_subject.py.

Bounds (measured 2026-12-16 in brackets; the bounds leave room for other machines, not for
another method):
* ligaments built: at least 16 of the 20 in each arm (17 and 17); every failure recorded with
  the filter's message in run.json (the ones measured: a DOB or POC near the distal radioulnar
  joint "would pass through" a bone within MaxContactShift);
* known insertion sites: every built ligament has a mean Euclidean distance to the truth of at
  most 1 mm (0.38-0.63: the truth is centred on its mid-surface, ours has its sheet on the
  bones and its top one thickness away) and a Hausdorff distance under 7 mm (0.97-5.22, the
  largest where the truth is laid onto a bone); realised widths within 0.5 mm of the subject's
  true widths (mid-point ligaments);
* shape-model landmarks with population widths: worse than the known sites (the paper's
  finding: mean Hausdorff 10.76 vs 1.84 mm) but not absurd (mean Hausdorff under 20 mm);
* leave-one-out (full: an atlas without the subject, its bones alone): 16 x 12 rows, mean
  between 2 and 12 mm (8.00). The lower bound catches a leak: each subject's sites are drawn
  2 % of the length (about 5 mm) from the population sites, which no shape model can predict,
  so an error below 2 mm means the answer was used;
* held-out transferred landmarks: mean between 2 and 12 mm (8.62), with a posterior SD each.
"""

import csv
import glob
import json
import os
import sys
import tempfile

import numpy as np

SRC = os.environ.get("LIGAMENT_SOURCE_DIR",
                     os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "Python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from ligament_testing import check, run_tool, run_main  # noqa: E402
from fe_testing import check_feb, solve_static  # noqa: E402
import ligament_modeling as lm  # noqa: E402
import ligament_demo  # noqa: E402
from ligament_modeling import report  # noqa: E402
from ligament_modeling.definition import load_definition  # noqa: E402


def run(argv):
    return run_tool(ligament_demo.main, argv)


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def hidden_files(folder):
    out = []
    for root, dirs, files in os.walk(folder):
        out += [os.path.join(root, n) for n in dirs + files if n.startswith(".")]
    return out


def main():
    lm.load_plugin()
    definition = load_definition(os.path.join(SRC, "Data", "iom_definition.json"))
    names = definition.names()
    manifest = json.load(open(os.path.join(SRC, "Data", "demo", "cohort", "cohort.json")))
    held = manifest["heldout"]

    rc, text = run(["--help"])
    check(rc == 0 and "--output" in text and "--loo" in text, "--help")
    rc, text = run(["--single-subject", "--help"])
    check(rc == 0 and "--bone-a" in text and "ligament_single_subject.py" in text,
          "--single-subject dispatches to the single-subject job")
    with tempfile.TemporaryDirectory() as tmp:
        # errors first (cheap): exit 2, a clear message
        rc, text = run(["--output", os.path.join(tmp, "x"), "--cohort", os.path.join(tmp, "none")])
        check(rc == 2 and "cohort.json" in text, "missing cohort: %s" % text)
        rc, text = run(["--output", os.path.join(tmp, "x"), "--iterations", "10,a"])
        check(rc == 2 and "--iterations" in text, "bad iterations: %s" % text)

        out = os.path.join(tmp, "out")
        rc, text = run(["--output", out])
        check(rc == 0, "main job failed (%s):\n%s" % (rc, text[-4000:]))
        for k in range(1, 7):
            check("[demo] step %d/6" % k in text, "progress line of step %d" % k)
        check("[demo] finished" in text, "finished line")
        check(not hidden_files(out), "temporary files left: %s" % hidden_files(out))

        # 1. atlas: a model per bone (left and right pooled: the less frequent side mirrored)
        atlas = json.load(open(os.path.join(out, "atlas", "atlas.json")))
        check(sorted(atlas["models"]) == ["radius", "ulna"] and
              all(sorted(v) == ["left", "right"] for v in atlas["models"].values()),
              "atlas models: %s" % atlas["models"].keys())
        for bone, sides in atlas["models"].items():
            for side, m in sides.items():
                check(os.path.isfile(os.path.join(out, "atlas", m["file"])), "%s missing" % m["file"])
                check(len(m["subjects"]) == len(manifest["training"]), "%s %s subjects" % (bone, side))

        # 2./3. every held-out subject, both conditions: the built ligaments' files, the
        # failed ones with their message
        built = {"transferred": 0, "known": 0}
        for s in held:
            for cond in ("transferred", "known"):
                folder = os.path.join(out, "patients", s, cond)
                state = {r["ligament"]: r for r in rows(os.path.join(folder, "metrics.csv"))}
                check(sorted(state) == sorted(names), "%s %s metrics rows" % (s, cond))
                for lig in names:
                    if state[lig]["status"] != "ok":
                        check("Ligament" in state[lig]["note"],
                              "%s %s %s failed without a message: %s" % (s, cond, lig, state[lig]))
                        continue
                    built[cond] += 1
                    suffixes = ["_sheet.vtp", "_solid.vtp"]
                    if cond == "transferred":
                        suffixes += ["_tets.vtu", ".feb", ".inp"]
                    for suffix in suffixes:
                        check(os.path.isfile(os.path.join(folder, lig + suffix)),
                              "%s %s %s%s missing" % (s, cond, lig, suffix))
                check(os.path.isfile(os.path.join(folder, "landmarks.csv")), "landmarks.csv")
        total = len(held) * len(names)
        for cond, n in built.items():
            check(n >= total - 4, "%s: only %d of %d ligaments built" % (cond, n, total))

        # FE models (--fe-model static, the default): CalculiX solves every .inp the main job
        # wrote, wherever it wrote them (found, not named): it converges, the two contact sets'
        # reactions balance, the ligament is in tension, and |F| is of the order of
        # E1 x (V / L) x strain (V / L the mean cross-section): 0.25-1.75 of it. That estimate
        # holds for fibres that span the band from wall to wall (test_fe_models: a slab within
        # 10 %); on the real-derived cohort many bands are oblique ribbons whose insertions run
        # nearly along their fibres, where the pull along the fibres partly shears the band
        # across them (E2, G12): measured 0.35 (a DOAC) to 0.94 (2026-12-16); every .feb passes
        # the FEBio 4.0 structure check.
        from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
        inps = sorted(glob.glob(os.path.join(out, "patients", "*", "*", "*.inp")))
        check(len(inps) == built["transferred"], "%d .inp files for %d built ligaments"
              % (len(inps), built["transferred"]))
        for inp in inps:
            r = vtkXMLUnstructuredGridReader()
            r.SetFileName(inp[:-4] + "_tets.vtu")
            r.Update()
            tets = r.GetOutput()
            check(tets.GetCellData().GetArray("FiberDirection") is not None,
                  "%s_tets.vtu has no FiberDirection" % inp[:-4])
            res = solve_static(inp, 0.75, volume=tets.GetFieldData().GetArray("Volume").GetValue(0))
            print("ccx %s: %d tets, |F| %.2f N, E1 V/L strain %.2f N (ratio %.3f)"
                  % (os.path.relpath(inp, out), tets.GetNumberOfCells(), res["force"],
                     res["expected"], res["ratio"]))
        febs = sorted(glob.glob(os.path.join(out, "patients", "*", "*", "*.feb")))
        check(len(febs) == len(inps), "%d .feb for %d .inp" % (len(febs), len(inps)))
        for feb in febs:
            check_feb(feb)
        run_info = json.load(open(os.path.join(out, "run.json")))
        check(run_info["fe_model"] == "static", "run.json fe_model %s" % run_info.get("fe_model"))
        for s in held:
            q = run_info["tet_quality"][s]
            ok = sorted(n for n in names if os.path.isfile(
                os.path.join(out, "patients", s, "transferred", n + "_tets.vtu")))
            check(sorted(q) == ok, "run.json tet_quality of %s: %s vs %s" % (s, sorted(q), ok))
            for lig, v in q.items():
                # at most 1 % above the bound on every band but the narrowest ribbons: subj020's
                # AB is 0.95 mm wide across its fibres, narrower than thick (3.1 %, measured;
                # remeshing finer does not reach 1 %: 1.5 % at a fifth of the thickness)
                check(v["inverted"] == 0 and 0 <= v["share_above_bound"] <= 0.04 and
                      v["min_dihedral_deg"] > 0, "%s %s tet quality %s" % (s, lig, v))

        # 4. leave-one-out (full) over the training subjects x 12 landmarks
        loo = rows(os.path.join(out, "loo", "loo_landmarks.csv"))
        check(len(loo) == len(manifest["training"]) * 12, "%d leave-one-out rows" % len(loo))
        check({r["subject"] for r in loo} == set(manifest["training"]), "LOO subjects")
        err = np.array([float(r["error_mm"]) for r in loo])
        check(2.0 < err.mean() < 12.0, "LOO mean %.2f mm (below 2: a leak; above 12: broken)"
              % err.mean())

        # 5. evaluation: one row per built ligament and condition
        sim = rows(os.path.join(out, "evaluation", "similarity.csv"))
        check(len(sim) == sum(built.values()), "%d similarity rows for %d built ligaments"
              % (len(sim), sum(built.values())))
        for r in sim:
            h, m, a, q = (float(r[k]) for k in ("hausdorff_mm", "mean_euclidean_mm", "assd_mm",
                                                 "rmssd_mm"))
            msq = float(r["mean_squared_mm2"])
            check(0 < a <= q <= h and m * m <= msq + 1e-3,
                  "%s %s %s: H %.2f mean %.2f ASSD %.2f RMS %.2f" % (r["subject"], r["condition"],
                                                                    r["ligament"], h, m, a, q))
            if r["condition"] == "known":
                check(m <= 1.0 and h < 7.0, "known %s %s: H %.2f mean %.2f" % (
                    r["subject"], r["ligament"], h, m))
        mean_h = {c: np.mean([float(r["hausdorff_mm"]) for r in sim if r["condition"] == c])
                  for c in ("known", "transferred")}
        check(mean_h["known"] < mean_h["transferred"] < 20.0,
              "mean Hausdorff known %.2f, transferred %.2f mm" % (mean_h["known"],
                                                                  mean_h["transferred"]))
        lmk = rows(os.path.join(out, "evaluation", "landmarks.csv"))
        mean_lmk = np.mean([float(r["error_mm"]) for r in lmk])
        check(len(lmk) > 0 and 2.0 < mean_lmk < 12.0,
              "held-out transferred landmark error %.2f mm" % mean_lmk)
        check(all(r["sd_mm"] != "" for r in lmk), "posterior SD of every transferred landmark")
        widths = rows(os.path.join(out, "evaluation", "widths.csv"))
        for r in widths:
            if r["condition"] == "known" and r["mode"] == "mid_point_width":
                for k, t in (("width_a_mm", "true_width_a_mm"), ("width_b_mm", "true_width_b_mm")):
                    check(abs(float(r[k]) - float(r[t])) <= 0.5,
                          "%s %s %s vs true %s" % (r["subject"], r["ligament"], r[k], r[t]))
        md = open(os.path.join(out, "evaluation", "evaluation.md")).read()
        for word in ("6.97", "0.59", "1.25", "1.69", "30.60", "not a validation"):
            check(word in md, "evaluation.md lacks %s" % word)

        # run.json holds the same averages as the table
        info = json.load(open(os.path.join(out, "run.json")))
        check(abs(info["similarity"]["known"]["hausdorff_mm"] - mean_h["known"]) < 1e-3, "run.json")
        check(abs(info["loo"]["all"]["mean"] - err.mean()) < 1e-4, "run.json LOO mean")
        summary = open(os.path.join(out, "summary.md")).read()
        check("not a validation" in summary and "6.97" in summary and "3.00" in summary,
              "summary.md")

        # 6. report: a render per subject and condition, plots, report.md/html
        rep = os.path.join(out, "report")
        for s in held:
            for cond in ("transferred", "known"):
                img = report.read_png(os.path.join(rep, "%s_%s_render.png" % (s, cond)))
                check(img.shape[:2] == (900, 1200) and img[:, :, :3].std() > 10,
                      "render %s %s" % (s, cond))
        for n in ("distances_boxplot.png", "landmark_errors.png", "report.md", "report.html"):
            check(os.path.isfile(os.path.join(rep, n)), "report/%s missing" % n)
        rmd = open(os.path.join(rep, "report.md")).read()
        check("ours: known insertion sites" in rmd and "6.97" in rmd,
              "report.md: ours beside the paper's")
        # the fibre glyphs of every transferred ligament in its subject's render, the FE table
        rinfo = json.load(open(os.path.join(rep, "report.json")))
        for s in held:
            drawn = rinfo["fibres"]["%s_transferred_render.png" % s]
            with_tets = sorted(n for n in names if os.path.isfile(
                os.path.join(out, "patients", s, "transferred", n + "_tets.vtu")))
            check(sorted(drawn) == with_tets, "%s: fibres drawn for %s, not %s"
                  % (s, drawn, with_tets))
        check("## FE meshes" in rmd and rmd.count("| transferred |") >= built["transferred"],
              "report.md: the FE mesh table")
    print("test_batch_demo: OK")


if __name__ == "__main__":
    run_main(main)
