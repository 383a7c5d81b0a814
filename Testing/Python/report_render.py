"""ligament_modeling.report and Python/ligament_report.py (run by CTest as py.report_render
under xvfb-run pvbatch: ParaView renders need an X display here).

An evaluation of a held-out demo subject whose "generated" ligaments are the truth moved by
known offsets; the report's renders must be PNGs of the requested size that are not blank,
their colour range must equal the range of the Distance arrays (0 to the largest distance),
the plots must exist at their size, and report.md / report.html must embed them and the
paper's values."""

import json
import os
import shutil
import tempfile

import numpy as np

from ligament_testing import (SOURCE_DIR, check, run_tool, close, run_main, read_vtp, setup,
                              write_vtp)
from ligament_modeling import report
import ligament_evaluate
import ligament_report

COHORT = os.path.join(SOURCE_DIR, "Data", "demo", "cohort")


def run(tool, argv):
    return run_tool(tool.main, argv)


def moved_copy(src, dst, offset, noise, seed):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    pd = read_vtp(src)
    p = vtk_to_numpy(pd.GetPoints().GetData())
    p += np.asarray(offset) + np.random.default_rng(seed).normal(scale=noise, size=p.shape)
    pd.GetPoints().Modified()
    write_vtp(pd, dst)


def check_png(path, size, what):
    img = report.read_png(path)
    check(img.shape[0] == size[1] and img.shape[1] == size[0],
          "%s: %dx%d, expected %dx%d" % (what, img.shape[1], img.shape[0], size[0], size[1]))
    rgb = img[:, :, :3].astype(float)
    check(rgb.std() > 10, "%s looks blank (pixel SD %.2f)" % (what, rgb.std()))
    background = np.all(rgb > 245, axis=2)
    check(0.01 < 1 - background.mean(), "%s: only %.2f%% drawn" % (what, 100 * (1 - background.mean())))
    return img


def check_view_direction():
    # two bands spanning from bone to bone along (1, 1, 0) (a forearm turned 45 degrees about
    # z), one a narrow oblique ribbon thinner across its fibres than through its thickness: the
    # camera looks across (1, 1, 0) from the anterior (-y) side; no band: across the line
    # between the bone centres; nothing: from anterior
    u, v = np.meshgrid(np.linspace(0, 14, 8), np.linspace(0, 80, 9))
    band = np.column_stack([u.ravel(), u.ravel(), v.ravel()])
    ribbon = np.column_stack([u.ravel() * 0.5, u.ravel() * 0.5, v.ravel() + 3 * u.ravel()])
    ribbon[(np.arange(len(ribbon)) // 8) % 2 == 0] += [0.9, -0.9, 0.0]  # its 1.3 mm thickness
    d = report.view_direction([band, ribbon])
    check(np.allclose(d, np.array([-1.0, 1.0, 0.0]) / np.sqrt(2), atol=1e-9), "view %s" % d)
    d = report.view_direction([], [[0.0, 0.0, 0.0], [-20.0, 0.0, 5.0]])   # bones side by side in x
    check(np.allclose(d, [0.0, 1.0, 0.0], atol=1e-12), "view %s" % d)
    check(np.allclose(report.view_direction([], [[1.0, 2.0, 3.0]]), [0, 1, 0]), "view of 1 bone")


def main():
    check_view_direction()
    check(os.environ.get("DISPLAY"), "run under xvfb-run (DISPLAY is not set)")
    setup()
    tmp = tempfile.mkdtemp(prefix="report_render-")
    try:
        with open(os.path.join(COHORT, "cohort.json")) as f:
            manifest = json.load(f)
        s = [x for x in manifest["subjects"] if x["split"] == "heldout"][1]   # a left arm
        gen = os.path.join(tmp, "gen", s["subject"])
        os.makedirs(gen)
        for i, name in enumerate(("CB", "DOB")):
            moved_copy(os.path.join(COHORT, s["truth"][name]["file"]),
                       os.path.join(gen, "%s_solid.vtp" % name), [0.5 + i, 0, 0], 0.2, i)
        lms = {}
        for b in ("radius", "ulna"):
            with open(os.path.join(COHORT, s["files"][b + "_landmarks"])) as f:
                next(f)
                for line in f:
                    k, x, y, z = line.strip().split(",")
                    lms[k] = (float(x) + 1.5, float(y), float(z))
        with open(os.path.join(gen, "landmarks.csv"), "w") as f:
            f.write("label,x,y,z\n" + "".join("%s,%r,%r,%r\n" % (k, *v) for k, v in lms.items()))
        ev_dir = os.path.join(tmp, "eval")
        rc, text = run(ligament_evaluate, ["--cohort", COHORT, "--generated", os.path.join(tmp, "gen"),
                                           "--ligaments", "CB,DOB", "--condition", "transferred",
                                           "--output", ev_dir])
        check(rc == 0, "evaluation failed: %s" % text)

        size = (640, 480)
        out = os.path.join(tmp, "report")
        res = report.make_report(ev_dir, out, title="test report",
                                 notes=["The data are SYNTHETIC."], size=size)
        files = res["files"]
        render = os.path.join(out, "%s_transferred_render.png" % s["subject"])
        check(render in files.values(), "render missing: %s" % sorted(files))
        check_png(render, size, "render")
        # the colour range is [0, the largest Distance of the generated meshes]
        from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
        hi = 0.0
        for n in os.listdir(os.path.join(ev_dir, "distances")):
            r = vtkXMLPolyDataReader()
            r.SetFileName(os.path.join(ev_dir, "distances", n))
            r.Update()
            hi = max(hi, r.GetOutput().GetPointData().GetArray("Distance").GetRange()[1])
        check(hi > 1.5, "distances as moved: %.3f" % hi)
        close(res["color_range"][0], 0.0, 1e-12, "colour range low")
        close(res["color_range"][1], hi, 1e-9, "colour range high")
        info = json.load(open(os.path.join(out, "report.json")))
        close(info["color_range"][1], hi, 1e-9, "report.json colour range")
        # the bar's colours: the render has the low (viridis purple) and high (yellow) ends
        img = report.read_png(render)[:, :, :3].astype(int)
        for rgb, what in (((68, 1, 84), "low"), ((253, 231, 37), "high")):
            d = np.abs(img - np.array(rgb)).sum(axis=2)
            check((d < 40).sum() > 20, "no pixels of the colour bar's %s end" % what)
        check_png(files["distances_boxplot.png"], (1000, 600), "box plot")
        check_png(files["landmark_errors.png"], (1000, 600), "histogram")
        md = open(files["report.md"]).read()
        for word in ("SYNTHETIC", "%s_transferred_render.png" % s["subject"],
                     "distances_boxplot.png", "landmark_errors.png", "30.60", "408.82"):
            check(word in md, "report.md lacks %s" % word)
        html = open(files["report.html"]).read()
        check("<img src=\"distances_boxplot.png\"" in html and "<table>" in html, "report.html")
        check(not [n for n in os.listdir(out) if n.startswith(".")], "temporary files left")

        # the tool: errors and the no-render mode
        rc, text = run(ligament_report, ["--evaluation", os.path.join(tmp, "nope"),
                                         "--output", os.path.join(tmp, "r2")])
        check(rc == 2 and "not found" in text, "missing evaluation: %s" % text)
        rc, text = run(ligament_report, ["--evaluation", ev_dir, "--output",
                                         os.path.join(tmp, "r3"), "--no-render"])
        check(rc == 0 and os.path.isfile(os.path.join(tmp, "r3", "report.md")) and
              not [n for n in os.listdir(os.path.join(tmp, "r3")) if n.endswith("_render.png")],
              "--no-render: %s" % text)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("report_render: OK")


if __name__ == "__main__":
    run_main(main)
