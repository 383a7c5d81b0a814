"""Runs the single-subject job (Python/ligament_single_subject.py, also
`ligament_demo.py --single-subject`; the main job before the cohort protocol) on the built-in
SYNTHETIC demo subject demo01 into a temporary folder and checks its files and metrics; also
its failure exits. Run by pvbatch."""
import csv
import os
import sys
import tempfile

import numpy as np

SRC = os.environ.get("LIGAMENT_SOURCE_DIR",
                     os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "Python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from ligament_testing import check, read_mesh, read_xml, run_tool  # noqa: E402
import ligament_modeling as lm  # noqa: E402
import ligament_single_subject as ligament_demo  # noqa: E402
from ligament_modeling.definition import load_definition  # noqa: E402


def axial_spacing(mesh, near, radius=6.0):
    """Largest extent along the bone's principal axis of a bone edge near a point."""
    pts, tris = mesh
    c = pts - pts.mean(axis=0)
    axis = np.linalg.svd(c, full_matrices=False)[2][0]
    edges = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    close_ = np.linalg.norm(pts - near, axis=1) < radius
    e = edges[close_[edges[:, 0]] & close_[edges[:, 1]]]
    return float(np.abs((pts[e[:, 1]] - pts[e[:, 0]]) @ axis).max())


def num(row, key):
    v = row.get(key, "")
    return float(v) if v != "" else None


def run(argv):
    """ligament_single_subject.main in this process: (exit status, output)."""
    return run_tool(ligament_demo.main, argv)


def main():
    lm.load_plugin()
    from paraview import simple
    # Both are part of the plugin: the main job must use them (no silent skipping).
    has_tets = hasattr(simple, "TetrahedralizeLigament")
    has_sim = hasattr(simple, "MeshSimilarity")
    check(has_tets and has_sim, "the plugin lacks TetrahedralizeLigament or MeshSimilarity")
    definition = load_definition(os.path.join(SRC, "Data", "iom_definition.json"))
    landmarks = {}
    with open(os.path.join(SRC, "Data", "demo", "demo01_landmarks.csv")) as f:
        for row in csv.DictReader(f):
            landmarks[row["label"]] = np.array([float(row[k]) for k in "xyz"])

    bones = {role: read_mesh(os.path.join(SRC, "Data", "demo", "demo01_%s.vtp" % name))
             for role, name in definition.bones.items()}

    rc, text = run(["--help"])
    check(rc == 0 and "--output" in text, "--help")

    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out")
        rc, text = run(["--output", out])
        check(rc == 0, "main job failed (%s):\n%s" % (rc, text))
        check("[demo] CB:" in text and "finished" in text, "progress lines missing")
        names = sorted(os.listdir(out))
        check(not [n for n in names if n.startswith(".")], "temporary files left: %s" % names)
        for f in ("metrics.csv", "metrics.md", "run.json"):
            check(f in names, "%s missing" % f)
        with open(os.path.join(out, "metrics.csv")) as f:
            rows = {r["ligament"]: r for r in csv.DictReader(f)}
        check(sorted(rows) == sorted(definition.names()), "metrics rows %s" % sorted(rows))
        md = open(os.path.join(out, "metrics.md")).read()
        for lig in definition.ligaments:
            check("| %s |" % lig.name in md, "metrics.md lacks %s" % lig.name)
            r = rows[lig.name]
            check(r["status"] == "ok", "%s: %s" % (lig.name, r["note"]))
            sheet = read_xml(os.path.join(out, "%s_sheet.vtp" % lig.name))
            solid = read_xml(os.path.join(out, "%s_solid.vtp" % lig.name))
            check(sheet.GetPointData().GetArray("BoneContact") is not None, "BoneContact")
            # The samples used: 10 x 12 for the CB; fewer along the narrow bundles on these
            # ~2 mm bones, each contact sample on a bone vertex of its own.
            used = int(sheet.GetFieldData().GetArray("IntraBoneSamples").GetValue(0))
            check(r["samples"] == "%dx12" % used, "%s: samples %s vs %d" % (lig.name, r["samples"], used))
            check(used == 10 if lig.name == "CB" else 2 <= used < 10, "%s: %d samples" % (lig.name, used))
            vid = [sheet.GetPointData().GetArray("BoneVertexId").GetValue(i)
                   for i in range(sheet.GetNumberOfPoints())]
            bc = [sheet.GetPointData().GetArray("BoneContact").GetValue(i)
                  for i in range(sheet.GetNumberOfPoints())]
            for code in (1, 2):
                ids = [v for v, c in zip(vid, bc) if c == code]
                check(len(ids) == used == len(set(ids)), "%s: contact vertices %s" % (lig.name, ids))
            wa, wb, length = num(r, "width_a_mm"), num(r, "width_b_mm"), num(r, "length_mm")
            if lig.mode == "four_landmarks":
                ea = np.linalg.norm(landmarks[lig.landmark("BoneA1").label]
                                    - landmarks[lig.landmark("BoneA2").label])
                eb = np.linalg.norm(landmarks[lig.landmark("BoneB1").label]
                                    - landmarks[lig.landmark("BoneB2").label])
            else:
                ea, eb = lig.width_a, lig.width_b
            # LigamentSheet snaps the contact ends to bone vertices, so a width can be off by
            # up to one vertex spacing along the bone (~2 mm at 3K vertices): the tolerance is
            # 15% or that local spacing, whichever is larger.
            for role, w, e in (("BoneA", wa, ea), ("BoneB", wb, eb)):
                mids = [landmarks[l.label] for l in lig.landmarks if l.bone == role]
                h = axial_spacing(bones[role], np.mean(mids, axis=0))
                tol = max(0.15 * e, h)
                check(abs(w - e) <= tol, "%s width on %s %.2f, expected %.2f +/- %.2f"
                      % (lig.name, definition.bones[role], w, e, tol))
            check(5 < length < 80, "%s length %.2f" % (lig.name, length))
            if lig.name == "CB":
                check(20 <= length <= 60, "CB length %.2f not in 20..60 mm" % length)
            area, vol = num(r, "sheet_area_mm2"), num(r, "solid_volume_mm3")
            check(area > 0 and vol > 0, "%s area/volume" % lig.name)
            check(abs(vol - area * lig.thickness) <= 0.15 * area * lig.thickness,
                  "%s volume %.1f vs area x thickness %.1f" % (lig.name, vol, area * lig.thickness))
            check(abs(num(r, "thickness_mm") - lig.thickness) < 1e-6, "thickness")
            check(solid.GetNumberOfPoints() == 2 * sheet.GetNumberOfPoints(), "solid layers")
            if has_tets:
                tets = read_xml(os.path.join(out, "%s_tets.vtu" % lig.name))
                nt = num(r, "tetrahedra")
                check(nt and nt == tets.GetNumberOfCells(), "%s tetrahedra %s" % (lig.name, nt))
                rmin, rmax = num(r, "min_radius_edge_ratio"), num(r, "max_radius_edge_ratio")
                check(0.6 <= rmin <= rmax < 20, "%s radius-edge %s..%s" % (lig.name, rmin, rmax))
                reader = simple.XMLUnstructuredGridReader(
                    FileName=[os.path.join(out, "%s_tets.vtu" % lig.name)])
                for ext, word in ((".feb", b"febio_spec"), (".inp", b"*NODE")):
                    if ligament_demo.writer_for(reader, "x" + ext):
                        fe = os.path.join(out, lig.name + ext)
                        check(os.path.exists(fe), "%s missing" % fe)
                        with open(fe, "rb") as f:
                            check(word.lower() in f.read().lower(), "%s lacks %s" % (fe, word))
                simple.Delete(reader)
            else:
                check(r["tetrahedra"] == "", "tetrahedra without the filter")
            if has_sim:
                h, m = num(r, "hausdorff_mm"), num(r, "mean_euclidean_mm")
                a, q = num(r, "assd_mm"), num(r, "rmssd_mm")
                check(None not in (h, m, a, q), "%s similarity missing: %s" % (lig.name, r["note"]))
                check(0 < a <= q <= h < 25, "%s similarity %s %s %s" % (lig.name, a, q, h))
                check(0 < m <= h, "%s mean distance %s" % (lig.name, m))
                read_xml(os.path.join(out, "%s_perturbed_solid.vtp" % lig.name))
            else:
                check(r["hausdorff_mm"] == "", "similarity without the filter")
        if has_sim:
            with open(os.path.join(out, "perturbed_landmarks.csv")) as f:
                disp = [float(r["displacement_mm"]) for r in csv.DictReader(f)]
            check(len(disp) == 12 and all(1.2 < d < 2.3 for d in disp),
                  "perturbation displacements %s" % disp)

        # failures: clear message and non-zero status, nothing half-written
        bad = os.path.join(tmp, "bad")
        rc, text = run(["--output", bad, "--landmarks", os.path.join(tmp, "nope.vtp")])
        check(rc == 2 and "landmarks not found" in text, "missing landmarks: %s %s" % (rc, text))
        rc, text = run(["--output", bad, "--ligaments", "CB,XYZ"])
        check(rc == 2 and "XYZ" in text, "unknown ligament: %s" % text)
        broken = os.path.join(tmp, "broken.json")
        with open(os.path.join(SRC, "Data", "iom_definition.json")) as f:
            text_def = f.read().replace('"percent_of_length": 64,', '"percent_of_length": "64",', 1)
        with open(broken, "w") as f:
            f.write(text_def)
        rc, text = run(["--output", bad, "--definition", broken])
        check(rc == 2 and "broken.json" in text and "percent_of_length" in text,
              "broken definition: %s" % text)
        # a landmark file whose CB landmark sits far off the bone: the ligament fails, exit 1
        far = os.path.join(tmp, "far.csv")
        with open(far, "w") as f:
            f.write("label,x,y,z\n")
            for k, p in landmarks.items():
                if k == "CBP_R":
                    p = p + np.array([40.0, 0, 0])
                f.write("%s,%f,%f,%f\n" % (k, p[0], p[1], p[2]))
        rc, text = run(["--output", bad, "--landmarks", far, "--ligaments", "CB,DOB",
                        "--labelling-error", "0"])
        check(rc == 1 and "CBP_R" in text and "CB" in text, "far landmark: %s %s" % (rc, text))
        with open(os.path.join(bad, "metrics.csv")) as f:
            rows = {r["ligament"]: r for r in csv.DictReader(f)}
        check(rows["CB"]["status"] == "failed" and rows["DOB"]["status"] == "ok",
              "partial failure rows %s" % rows)
    print("test_batch_single_subject: OK")


if __name__ == "__main__":
    main()
