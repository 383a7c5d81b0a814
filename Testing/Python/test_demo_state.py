"""Data/iom_demo.pvsm loads in pvpython from this checkout (data directory = Data/) and
produces the expected sources: the three demo readers reading this checkout's files, IOM
Ligaments with the five named ligaments equal to a fresh IOM Ligaments on the demo, and the
glyphs of their fibre direction (cell array FiberDirection: FiberGlyphs)."""

import os

import numpy as np

import ligament_testing as lt
import ligament_modeling as lm

simple = lt.setup()
check = lt.check
DATA = os.path.join(lm.project_root(), "Data")


def main():
    state = os.path.join(DATA, "iom_demo.pvsm")
    text = open(state).read()
    check(lm.project_root() not in text, "the state holds an absolute path")
    simple.LoadState(state, data_directory=DATA)
    sources = {k[0]: v for k, v in simple.GetSources().items()}
    check(sorted(sources) == sorted(["demo01_radius.vtp", "demo01_ulna.vtp", "demo01_landmarks.vtp",
                                     "IOMLigaments", "FiberGlyphsCentres", "FiberGlyphs"]),
          "sources: %s" % sorted(sources))
    for name in ("demo01_radius.vtp", "demo01_ulna.vtp", "demo01_landmarks.vtp"):
        fn = sources[name].FileName[0]
        check(os.path.realpath(fn) == os.path.realpath(os.path.join(DATA, "demo", name)),
              "%s reads %s" % (name, fn))
        check(lm.fetch(sources[name]).GetNumberOfPoints() > 0, "%s is empty" % name)
    data = lm.fetch(sources["IOMLigaments"], "IOMLigaments from the state")
    names = [data.GetMetaData(i).Get(data.NAME()) for i in range(data.GetNumberOfBlocks())]
    check(names == ["CB", "AB", "DOAC", "DOB", "POC"], "blocks: %s" % names)
    fresh = simple.IOMLigaments(Radius=sources["demo01_radius.vtp"], Ulna=sources["demo01_ulna.vtp"],
                                Landmarks=sources["demo01_landmarks.vtp"])
    ref = lm.fetch(fresh)
    for i, n in enumerate(names):
        check(np.array_equal(lt.points_of(data.GetBlock(i)), lt.points_of(ref.GetBlock(i))),
              "%s differs from a fresh IOM Ligaments" % n)
    view = simple.GetActiveView()
    shown = [r for r in view.Representations if r.Visibility and r.Input is not None]
    check(len(shown) >= 4, "only %d visible representations" % len(shown))
    iom_rep = simple.GetDisplayProperties(sources["IOMLigaments"], view)
    check(list(iom_rep.DiffuseColor) == [0.1, 0.35, 0.9] and iom_rep.Representation == "Surface With Edges",
          "ligaments shown as %s in %s" % (iom_rep.Representation, list(iom_rep.DiffuseColor)))
    # The fibres: every tetrahedron of every ligament has a unit FiberDirection; the glyphs
    # are oriented by it and shown.
    for i, n in enumerate(names):
        fib = data.GetBlock(i).GetCellData().GetArray("FiberDirection")
        check(fib is not None and fib.GetNumberOfTuples() == data.GetBlock(i).GetNumberOfCells(),
              "%s: no FiberDirection per tetrahedron" % n)
        v = np.array([fib.GetTuple3(k) for k in range(fib.GetNumberOfTuples())])
        check(np.allclose(np.linalg.norm(v, axis=1), 1.0), "%s: FiberDirection not unit" % n)
    glyphs = sources["FiberGlyphs"]
    check(list(glyphs.OrientationArray) == ["POINTS", "FiberDirection"],
          "glyphs oriented by %s" % list(glyphs.OrientationArray))
    check(lm.fetch(glyphs).GetNumberOfPoints() > 0, "no fibre glyphs")
    check(simple.GetDisplayProperties(glyphs, view).Visibility == 1, "fibre glyphs hidden")
    print("state loaded: %s; ligaments %s" % (sorted(sources), names))


lt.run_main(main)
