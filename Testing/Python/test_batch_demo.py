"""Runs the main job (Python/ligament_demo.py, ./setup.sh demo) on the built-in SYNTHETIC demo
cohort into a temporary folder and checks every output and its numbers: the atlas, the
held-out subjects' ligaments (sheet, solid, tets, FE files) from transferred and from true
landmarks, the leave-one-out table, the evaluation against the truth ligaments and the
report. The former single-subject job is tested by test_batch_single_subject.py.

Bounds (the data are synthetic, so they are the construction's own limits, not the paper's):
* ligaments from the known insertion sites: the generated solid has its sheet on the bone
  crests and its other layer one thickness (1.3 mm) away, the truth is centred on the
  crest-to-crest surface (+/- 0.65 mm) and sampled every <= 0.5 mm; the contact points are
  snapped to bone vertices (<= ~1 mm from the crest line at 2 mm spacing). So every generated
  vertex is within 0.65 + 0.35 + 1 = 2 mm of a truth vertex in the interior, the mean
  Euclidean distance is <= 1 mm, and the Hausdorff distance (also truth -> generated, where the
  generated mesh has few vertices: up to half a sheet cell, <= 2.5 mm here, plus 0.65) < 4 mm;
* transferred landmarks on the held-out subjects: mean below 2 mm (the issue's bound for
  transferred landmarks on real bones);
* leave-one-out: a fold whose model is in correspondence puts each landmark vertex within
  half the 2 mm bone-vertex spacing of the labelled landmark, so the median is below 1 mm and
  at least 20 of the 24 left-out bones have a mean error below 1 mm (allowing a few folds
  whose bone lies outside the other five's range: synth002's left radius is 21 mm longer than
  the other left radii, about 4 SD along the length mode, and the landmark-free fit does not
  reach it); the mean is below the paper's 3 mm. Before the builder kept the landmark
  alignment (surface ICP slid bones of different lengths along the shaft) 8 bones failed,
  mean 5.26 mm: these bounds catch that.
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

        # 1. atlas: four sub-models
        atlas = json.load(open(os.path.join(out, "atlas", "atlas.json")))
        check(len(atlas.get("models", atlas.get("entries", []))) == 4 or
              sum(1 for n in os.listdir(os.path.join(out, "atlas")) if n.endswith(".h5")) == 4,
              "atlas with radius/ulna x left/right")

        # 2./3. every held-out subject, both conditions, every ligament
        for s in held:
            for cond in ("transferred", "known"):
                folder = os.path.join(out, "patients", s, cond)
                for lig in names:
                    for suffix in ("_sheet.vtp", "_solid.vtp"):
                        check(os.path.isfile(os.path.join(folder, lig + suffix)),
                              "%s %s %s%s missing" % (s, cond, lig, suffix))
                    if cond == "transferred":
                        for suffix in ("_tets.vtu", ".feb", ".inp"):
                            check(os.path.isfile(os.path.join(folder, lig + suffix)),
                                  "%s %s%s missing" % (s, lig, suffix))
                check(os.path.isfile(os.path.join(folder, "landmarks.csv")), "landmarks.csv")

        # FE models (--fe-model static, the default): CalculiX solves every .inp the main job
        # wrote, wherever it wrote them (found, not named): it converges, the two contact sets'
        # reactions balance, the ligament is in tension, and |F| lies within 25 % of
        # E1 x (V / L) x strain (V / L the mean cross-section; short, wide bands clamped at both
        # walls are stiffer: the CB's ratio is 1.1-1.2); every .feb passes the FEBio 4.0
        # structure check.
        from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
        inps = sorted(glob.glob(os.path.join(out, "patients", "*", "*", "*.inp")))
        check(len(inps) >= len(held) * len(names), "only %d .inp files" % len(inps))
        for inp in inps:
            r = vtkXMLUnstructuredGridReader()
            r.SetFileName(inp[:-4] + "_tets.vtu")
            r.Update()
            tets = r.GetOutput()
            check(tets.GetCellData().GetArray("FiberDirection") is not None,
                  "%s_tets.vtu has no FiberDirection" % inp[:-4])
            res = solve_static(inp, 0.25, volume=tets.GetFieldData().GetArray("Volume").GetValue(0))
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
            check(sorted(q) == sorted(names), "run.json tet_quality of %s: %s" % (s, sorted(q)))
            for lig, v in q.items():
                check(v["inverted"] == 0 and 0 <= v["share_above_bound"] <= 0.02 and
                      v["min_dihedral_deg"] > 0, "%s %s tet quality %s" % (s, lig, v))

        # 4. leave-one-out over the 12 training subjects x 12 landmarks
        loo = rows(os.path.join(out, "loo", "loo_landmarks.csv"))
        check(len(loo) == 12 * 12, "%d leave-one-out rows" % len(loo))
        check({r["subject"] for r in loo} == set(manifest["training"]), "LOO subjects")
        err = np.array([float(r["error_mm"]) for r in loo])
        check(np.median(err) < 1.0, "LOO median %.2f mm" % np.median(err))
        check(err.mean() < 3.0, "LOO mean %.2f mm" % err.mean())
        per_bone = {}
        for r in loo:
            per_bone.setdefault((r["subject"], r["bone"]), []).append(float(r["error_mm"]))
        good = sum(1 for v in per_bone.values() if np.mean(v) < 1.0)
        check(len(per_bone) == 24 and good >= 20,
              "LOO: only %d of %d left-out bones within 1 mm" % (good, len(per_bone)))

        # 5. evaluation: 3 subjects x 5 ligaments x 2 conditions
        sim = rows(os.path.join(out, "evaluation", "similarity.csv"))
        check(len(sim) == len(held) * len(names) * 2, "%d similarity rows" % len(sim))
        for r in sim:
            h, m, a, q = (float(r[k]) for k in ("hausdorff_mm", "mean_euclidean_mm", "assd_mm",
                                                 "rmssd_mm"))
            check(0 < m <= 1.0 and 0 < a <= q <= h < 4.0,
                  "%s %s %s: H %.2f mean %.2f ASSD %.2f RMS %.2f" % (r["subject"], r["condition"],
                                                                    r["ligament"], h, m, a, q))
        lmk = rows(os.path.join(out, "evaluation", "landmarks.csv"))
        check(len(lmk) == len(held) * 12, "held-out landmark rows")
        mean_lmk = np.mean([float(r["error_mm"]) for r in lmk])
        check(mean_lmk < 2.0, "held-out transferred landmark error %.2f mm" % mean_lmk)
        check(all(r["sd_mm"] != "" for r in lmk), "posterior SD of every transferred landmark")
        widths = rows(os.path.join(out, "evaluation", "widths.csv"))
        for r in widths:
            if r["mode"] == "mid_point_width":
                for k, d in (("width_a_mm", "definition_width_a_mm"),
                             ("width_b_mm", "definition_width_b_mm")):
                    check(abs(float(r[k]) - float(r[d])) <= max(0.15 * float(r[d]), 2.2),
                          "%s width %s vs %s" % (r["ligament"], r[k], r[d]))
        md = open(os.path.join(out, "evaluation", "evaluation.md")).read()
        for word in ("6.97", "0.59", "1.25", "1.69", "30.60", "SYNTHETIC"):
            check(word in md, "evaluation.md lacks %s" % word)

        # run.json holds the same averages as the table
        info = json.load(open(os.path.join(out, "run.json")))
        known = [r for r in sim if r["condition"] == "known"]
        check(abs(info["similarity"]["known"]["hausdorff_mm"]
                  - np.mean([float(r["hausdorff_mm"]) for r in known])) < 1e-3, "run.json")
        check(abs(info["loo"]["all"]["mean"] - err.mean()) < 1e-4, "run.json LOO mean")
        summary = open(os.path.join(out, "summary.md")).read()
        check("SYNTHETIC" in summary and "6.97" in summary and "3.00" in summary, "summary.md")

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
        check("SYNTHETIC" in rmd and "ours: known insertion sites" in rmd and "6.97" in rmd,
              "report.md: ours beside the paper's")
        # the fibre glyphs of every transferred ligament in its subject's render, the FE table
        rinfo = json.load(open(os.path.join(rep, "report.json")))
        for s in held:
            drawn = rinfo["fibres"]["%s_transferred_render.png" % s]
            check(sorted(drawn) == sorted(names), "%s: fibres drawn for %s" % (s, drawn))
        check("## FE meshes" in rmd and rmd.count("| transferred |") >= len(held) * len(names),
              "report.md: the FE mesh table")
    print("test_batch_demo: OK")


if __name__ == "__main__":
    run_main(main)
