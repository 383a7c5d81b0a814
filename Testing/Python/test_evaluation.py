"""ligament_modeling.evaluation and Python/ligament_evaluate.py: metrics against analytic
answers and VTK's vtkHausdorffDistancePointSetFilter, landmark and mid-point errors of known
displacements, the tables and the tool's errors (exit codes, messages, no partial files)."""

import csv
import json
import os
import shutil
import tempfile

import numpy as np

from ligament_testing import (SOURCE_DIR, check, run_tool, close, run_main, setup, points_of,
                              polydata, read_vtp, with_points, write_vtp)
from ligament_modeling import evaluation as ev
from ligament_modeling.definition import load_definition
import ligament_evaluate

COHORT = os.path.join(SOURCE_DIR, "Data", "demo", "cohort")


def shifted(pd, v):
    return with_points(pd, points_of(pd) + np.asarray(v, float))


def grid(n, h, z=0.0):
    xs = np.arange(n) * h
    pts = np.array([(x, y, z) for y in xs for x in xs])
    tris = []
    for j in range(n - 1):
        for i in range(n - 1):
            a = j * n + i
            tris += [(a, a + 1, a + n + 1), (a, a + n + 1, a + n)]
    return pts, tris


def run(argv):
    return run_tool(ligament_evaluate.main, argv)


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    setup()
    definition = load_definition(os.path.join(SOURCE_DIR, "Data", "iom_definition.json"))
    tmp = tempfile.mkdtemp(prefix="test_evaluation-")
    try:
        # 1. two grids offset by d along their normal: every metric is exactly d
        d = 0.75
        pts, tris = grid(12, 2.0)
        a = write_vtp(polydata(pts, tris), os.path.join(tmp, "a.vtp"))
        b = write_vtp(polydata(pts + [0, 0, d], tris), os.path.join(tmp, "b.vtp"))
        s = ev.similarity(b, a)
        for key, _, _ in ev.METRICS:
            want = d * d if key == "mean_squared_mm2" else d
            close(s[key], want, 1e-9, "offset grids %s" % key)
        close(float(s["distances"].max()), d, 1e-9, "Distance array")
        check(len(s["distances"]) == len(pts), "one distance per mesh vertex")

        # 2. the reference has one extra vertex D away: Hausdorff D, mean (M -> GT) 0, the
        #    symmetric ones pooled over |M| + |GT| vertices
        D = 7.0
        far = np.vstack([pts, [[pts[:, 0].max() + D, 0.0, 0.0]]])
        c = write_vtp(polydata(far, tris), os.path.join(tmp, "c.vtp"))
        s = ev.similarity(a, c)
        nm, nr = len(pts), len(far)
        close(s["hausdorff_mm"], D, 1e-9, "Hausdorff")
        close(s["mean_euclidean_mm"], 0.0, 1e-12, "mean Euclidean M -> GT")
        close(s["assd_mm"], D / (nm + nr), 1e-9, "ASSD")
        close(s["rmssd_mm"], np.sqrt(D * D / (nm + nr)), 1e-9, "RMS")
        close(s["mean_squared_mm2"], 0.0, 1e-12, "mean squared M -> GT")

        # 3. against VTK's own point-to-point Hausdorff filter on a truth ligament and a
        #    perturbed copy
        from vtkmodules.vtkFiltersModeling import vtkHausdorffDistancePointSetFilter
        from vtkmodules.util.numpy_support import vtk_to_numpy
        truth = os.path.join(COHORT, "truth", "subj018_truth_AB_solid.vtp")
        tpd = read_vtp(truth)
        rng = np.random.default_rng(4)
        noisy = shifted(tpd, [0.4, -0.2, 0.9])
        p = vtk_to_numpy(noisy.GetPoints().GetData())
        p += rng.normal(scale=0.3, size=p.shape)
        noisy.GetPoints().Modified()
        m = write_vtp(noisy, os.path.join(tmp, "noisy.vtp"))
        s = ev.similarity(m, truth)
        h = vtkHausdorffDistancePointSetFilter()
        h.SetInputData(0, read_vtp(m))
        h.SetInputData(1, tpd)
        h.SetTargetDistanceMethodToPointToPoint()
        h.Update()
        close(s["hausdorff_mm"], h.GetHausdorffDistance(), 1e-9, "Hausdorff vs VTK")
        dm = vtk_to_numpy(h.GetOutput(0).GetPointData().GetArray("Distance"))
        dr = vtk_to_numpy(h.GetOutput(1).GetPointData().GetArray("Distance"))
        close(s["mean_euclidean_mm"], float(dm.mean()), 1e-9, "mean Euclidean vs VTK")
        close(s["mean_squared_mm2"], float((dm ** 2).mean()), 1e-9, "mean squared vs VTK")
        close(s["assd_mm"], float((dm.sum() + dr.sum()) / (len(dm) + len(dr))), 1e-9, "ASSD vs VTK")
        close(s["rmssd_mm"], float(np.sqrt(((dm ** 2).sum() + (dr ** 2).sum()) / (len(dm) + len(dr)))),
              1e-9, "RMS vs VTK")
        check(np.allclose(np.sort(s["distances"]), np.sort(dm), atol=1e-9), "Distance array vs VTK")

        # 4. landmark and mid-point errors of known displacements
        lms = {}
        for f in ("subj018_R_radius_landmarks.csv", "subj018_R_ulna_landmarks.csv"):
            lms.update(ev.read_generated_landmarks(os.path.join(COHORT, "heldout", f))[0])
        gen = {k: np.array(v, float) for k, v in lms.items()}
        gen["CBP_R"] = gen["CBP_R"] + [0, 0, 3.0]     # along the bone, opposite
        gen["CBD_R"] = gen["CBD_R"] - [0, 0, 3.0]     # -> CB radius mid-point unchanged
        gen["CBP_U"] = gen["CBP_U"] + [3.0, 4.0, 0]   # both ulnar ends by (3, 4, 0)
        gen["CBD_U"] = gen["CBD_U"] + [3.0, 4.0, 0]   # -> mid-point error 5
        gen["AB_R"] = gen["AB_R"] + [0, 1.0, 0]
        errs = ev.landmark_errors(gen, lms)
        close(errs["CBP_R"], 3.0, 1e-9, "CBP_R error")
        close(errs["CBP_U"], 5.0, 1e-9, "CBP_U error")
        close(errs["AB_R"], 1.0, 1e-9, "AB_R error")
        close(errs["POC_U"], 0.0, 1e-12, "POC_U error")
        mids = {(r["ligament"], r["bone"]): r["error_mm"]
                for r in ev.midpoint_errors(definition, gen, lms)}
        close(mids[("CB", "radius")], 0.0, 1e-9, "CB radius mid-point")
        close(mids[("CB", "ulna")], 5.0, 1e-9, "CB ulna mid-point")
        close(mids[("AB", "radius")], 1.0, 1e-9, "AB radius mid-point")
        check(len(mids) == 10, "two ends per ligament")
        try:
            ev.landmark_errors({k: v for k, v in gen.items() if k != "DOB_U"}, lms)
            check(False, "a missing label must raise")
        except ev.EvaluationError as e:
            check("DOB_U" in str(e) and "lack" in str(e), "missing-label message: %s" % e)

        # 5. the tool on one subject: solids = truth shifted by s (below half the smallest
        #    vertex spacing, so every nearest vertex is the vertex's own twin: every metric s)
        gdir = os.path.join(tmp, "subj018")
        os.makedirs(gdir)
        tdir = os.path.join(tmp, "truth")
        os.makedirs(tdir)
        shifts = {}
        for name in ("CB", "AB"):
            src = os.path.join(COHORT, "truth", "subj018_truth_%s_solid.vtp" % name)
            shutil.copy(src, tdir)
            pd = read_vtp(src)
            p = vtk_to_numpy(pd.GetPoints().GetData()).astype(float)
            t = vtk_to_numpy(pd.GetPolys().GetConnectivityArray()).reshape(-1, 3)
            # the smallest distance between two vertices (VTK's point locator)
            from vtkmodules.vtkCommonDataModel import vtkStaticPointLocator
            from vtkmodules.vtkCommonCore import vtkIdList
            loc = vtkStaticPointLocator()
            loc.SetDataSet(pd)
            loc.BuildLocator()
            ids = vtkIdList()
            dmin = np.inf
            for i in range(len(p)):
                loc.FindClosestNPoints(2, p[i], ids)
                j = ids.GetId(0) if ids.GetId(0) != i else ids.GetId(1)
                dmin = min(dmin, float(np.linalg.norm(p[j] - p[i])))
            sft = 0.4 * dmin
            shifts[name] = sft
            write_vtp(shifted(pd, [0, sft, 0]), os.path.join(gdir, "%s_solid.vtp" % name))
        with open(os.path.join(gdir, "landmarks.csv"), "w") as f:
            f.write("label,x,y,z,bone,sd_mm\n")
            for k, v in gen.items():
                f.write("%s,%r,%r,%r,x,0.5\n" % (k, v[0], v[1], v[2]))
        for f in ("subj018_R_radius_landmarks.csv", "subj018_R_ulna_landmarks.csv"):
            shutil.copy(os.path.join(COHORT, "heldout", f), tdir)
        out = os.path.join(tmp, "eval")
        rc, text = run(["--help"])
        check(rc == 0 and "--generated" in text and "--cohort" in text, "--help")
        rc, text = run(["--generated", gdir, "--truth", tdir, "--ligaments", "CB,AB",
                        "--condition", "known", "--output", out])
        check(rc == 0, "evaluate failed (%s): %s" % (rc, text))
        check("[evaluate] subj018 CB (known)" in text, "progress lines")
        rows = {r["ligament"]: r for r in read_csv(os.path.join(out, "similarity.csv"))}
        check(sorted(rows) == ["AB", "CB"], "similarity rows %s" % sorted(rows))
        for name, r in rows.items():
            for key, _, _ in ev.METRICS:
                want = shifts[name] ** 2 if key == "mean_squared_mm2" else shifts[name]
                close(float(r[key]), want, 1e-4, "%s %s" % (name, key))
        lrows = {r["label"]: r for r in read_csv(os.path.join(out, "landmarks.csv"))}
        close(float(lrows["CBP_U"]["error_mm"]), 5.0, 1e-4, "table CBP_U")
        close(float(lrows["CBP_U"]["sd_mm"]), 0.5, 1e-9, "table sd")
        check(len(lrows) == 6, "landmarks of CB and AB only: %s" % sorted(lrows))
        mrows = {(r["ligament"], r["bone"]): r for r in read_csv(os.path.join(out, "midpoints.csv"))}
        close(float(mrows[("CB", "ulna")]["error_mm"]), 5.0, 1e-4, "table mid-point")
        md = open(os.path.join(out, "evaluation.md")).read()
        check("paper: with known insertion sites" in md and "6.97" in md and "0.59" in md,
              "the paper's values beside ours")
        check("| Hausdorff (mm) | %.2f +/- " % np.mean(list(shifts.values())) in md,
              "dataset mean in evaluation.md")
        info = json.load(open(os.path.join(out, "results.json")))
        check(info["summary"]["similarity"]["known"]["hausdorff_mm"]["n"] == 2, "results.json")
        dist = [f for f in os.listdir(os.path.join(out, "distances"))]
        check(sorted(dist) == ["subj018_known_AB_distance.vtp", "subj018_known_CB_distance.vtp"],
              "distance meshes %s" % dist)
        check(read_vtp(os.path.join(out, "distances", dist[0])).GetPointData().GetArray("Distance")
              is not None, "Distance array written")
        check(not [n for n in os.listdir(out) if n.startswith(".")], "temporary files left")
        # widths table: the sheets are missing here, so widths are empty, not invented
        w = read_csv(os.path.join(out, "widths.csv"))
        check(all(r["width_a_mm"] == "" for r in w) and w[0]["paper_width_mm"] == "9.7000",
              "widths without sheets: %s" % w[0])

        # 6. errors: exit 2 with a message naming the problem, nothing written
        bad = os.path.join(tmp, "bad")
        rc, text = run(["--generated", gdir, "--truth", tdir, "--output", bad])
        check(rc == 2 and "no truth mesh for DOAC" in text, "missing truth: %s" % text)
        rc, text = run(["--generated", gdir, "--truth", tdir, "--ligaments", "CB,XYZ",
                        "--output", bad])
        check(rc == 2 and "XYZ" in text, "unknown ligament: %s" % text)
        rc, text = run(["--generated", os.path.join(tmp, "nope"), "--truth", tdir,
                        "--output", bad])
        check(rc == 2 and "generated folder not found" in text, "missing generated: %s" % text)
        os.remove(os.path.join(gdir, "AB_solid.vtp"))
        rc, text = run(["--generated", gdir, "--truth", tdir, "--ligaments", "CB,AB",
                        "--output", bad])
        check(rc == 2 and "AB_solid.vtp" in text and "missing" in text, "missing solid: %s" % text)
        with open(os.path.join(gdir, "landmarks.csv"), "w") as f:
            f.write("label,x,y,z\nCBP_R,0,0,0\n")
        rc, text = run(["--generated", gdir, "--truth", tdir, "--ligaments", "CB",
                        "--output", bad])
        check(rc == 2 and "labels do not match" in text and "CBD_R" in text,
              "labels not matching: %s" % text)
        rc, text = run(["--generated", gdir, "--output", bad])
        check(rc == 2 and "--truth" in text, "no truth given: %s" % text)
        check(not os.path.exists(bad) or not os.listdir(bad), "partial outputs: %s"
              % (os.listdir(bad) if os.path.exists(bad) else ""))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("test_evaluation: OK")


if __name__ == "__main__":
    run_main(main)
