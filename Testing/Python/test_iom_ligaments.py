"""IOM Ligaments (vtkIOMLigaments): the whole IOM in one filter on the demo data.

Checks that every block equals what the separate filters (Ligament Sheet -> Extrude Ligament
with the sheet's bones -> Tetrahedralize Ligament, configured from the definition with the
Python reader, each ligament on the bones refined by the ones before) give, and the refined
bones (outputs 2 and 3) hold every contact node as a vertex:
same names, point and cell counts, coordinates, cell connectivity; the ligament list comes
from the definition file (the property's domain); progress runs across the ligaments and
Abort stops the run; an unknown ligament, a missing landmark, a bad definition file and
missing landmarks are refused with messages.
"""

import json
import os
import shutil
import tempfile

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkStringArray

import ligament_testing as lt
import ligament_modeling as lm
from ligament_modeling.definition import default_path, load_definition

simple = lt.setup()
check = lt.check
DEMO = os.path.join(lm.project_root(), "Data", "demo")


def read(name):
    return simple.XMLPolyDataReader(FileName=[os.path.join(DEMO, name)])


def expect_error(fn, words, what):
    try:
        fn()
    except lm.LigamentError as e:
        msg = str(e)
        for w in words:
            check(w in msg, "%s: message lacks %r: %s" % (what, w, msg))
        print("refused as expected (%s): %s" % (what, msg))
        return
    raise AssertionError("%s: no error" % what)


def blocks(data):
    out = {}
    for i in range(data.GetNumberOfBlocks()):
        out[data.GetMetaData(i).Get(data.NAME())] = data.GetBlock(i)
    return out


def same(a, b, what):
    check(a.GetClassName() == b.GetClassName(), "%s: %s vs %s" % (what, a.GetClassName(), b.GetClassName()))
    check(a.GetNumberOfPoints() == b.GetNumberOfPoints(),
          "%s: %d vs %d points" % (what, a.GetNumberOfPoints(), b.GetNumberOfPoints()))
    check(a.GetNumberOfCells() == b.GetNumberOfCells(),
          "%s: %d vs %d cells" % (what, a.GetNumberOfCells(), b.GetNumberOfCells()))
    check(np.array_equal(lt.points_of(a), lt.points_of(b)), "%s: coordinates differ" % what)
    ca = vtk_to_numpy(a.GetPolys().GetConnectivityArray() if a.IsA("vtkPolyData")
                      else a.GetCells().GetConnectivityArray())
    cb = vtk_to_numpy(b.GetPolys().GetConnectivityArray() if b.IsA("vtkPolyData")
                      else b.GetCells().GetConnectivityArray())
    check(np.array_equal(ca, cb), "%s: connectivity differs" % what)
    for name in ("BoneContact", "BoneVertexId"):
        check(np.array_equal(vtk_to_numpy(a.GetPointData().GetArray(name)),
                             vtk_to_numpy(b.GetPointData().GetArray(name))),
              "%s: point array %s differs" % (what, name))


def main():
    definition = load_definition()
    radius, ulna = read("demo01_radius.vtp"), read("demo01_ulna.vtp")
    marks = read("demo01_landmarks.vtp")

    iom = simple.IOMLigaments(Radius=radius, Ulna=ulna, Landmarks=marks)
    # The ligament list is the definition's (the property's domain, from the C++ reader).
    check(list(iom.Ligaments.Available) == definition.names(),
          "Ligaments domain %s != definition %s" % (list(iom.Ligaments.Available), definition.names()))
    check(list(iom.Ligaments) == definition.names(), "all ligaments on by default: %s" % list(iom.Ligaments))

    # Progress across the ligaments: observe the VTK object.
    algo = iom.GetClientSideObject()
    progress = []
    tag = algo.AddObserver("ProgressEvent", lambda o, e: progress.append(o.GetProgress()))
    data = lm.fetch(iom, "IOMLigaments")
    algo.RemoveObserver(tag)
    got = blocks(data)
    check(list(got) == definition.names(), "block names %s" % list(got))
    check(data.GetFieldData().GetAbstractArray("DefinitionFile").GetValue(0)
          == os.path.realpath(default_path()), "the shipped definition is the default")
    check(len(progress) >= 3 * len(got), "only %d progress events" % len(progress))
    drops = [(i, progress[i - 1], progress[i]) for i in range(1, len(progress)) if progress[i] < progress[i - 1] - 1e-12]
    check(not drops, "progress goes back: %s" % drops[:5])
    check(progress[-1] == 1.0 and 0.0 < progress[len(progress) // 2] < 1.0,
          "progress is not monotone from 0 to 1: %s" % progress[:20])
    print("progress events: %d" % len(progress))

    # The separate filters, chained as IOM Ligaments chains them: every ligament's sheet takes
    # the bones refined by the ligaments before it (Extrude Ligament's outputs 1 and 2).
    bone_a, bone_b = radius, ulna
    made = []
    for lig in definition.ligaments:
        props = lig.sheet_properties()
        sheet = simple.LigamentSheet(BoneA=bone_a, BoneB=bone_b, Landmarks=marks, **props)
        solid = simple.ExtrudeLigament(Input=sheet, BoneA=simple.OutputPort(sheet, 1),
                                       BoneB=simple.OutputPort(sheet, 2), Thickness=lig.thickness)
        tets = simple.TetrahedralizeLigament(Input=solid)
        direct = lm.fetch(tets, "separate filters %s" % lig.name)
        same(got[lig.name], direct, lig.name)
        check(got[lig.name].GetNumberOfCells() > 50, "%s: too few tetrahedra" % lig.name)
        print("%-5s %5d nodes %6d tets: equal to the separate filters"
              % (lig.name, direct.GetNumberOfPoints(), direct.GetNumberOfCells()))
        if lig.name == "CB":
            cb_solid = lm.fetch(solid, "ExtrudeLigament CB")
        bone_a, bone_b = simple.OutputPort(solid, 1), simple.OutputPort(solid, 2)
        made += [tets, solid, sheet]
    # Outputs 2 and 3: the bones with every ligament's contact vertices, the separate chain's.
    for port, mine, what in ((2, bone_a, "radius"), (3, bone_b, "ulna")):
        ref = lm.fetch(iom, "IOMLigaments %s" % what, port=port)
        sep = lm.fetch(mine, "the chained %s" % what)
        check(np.array_equal(lt.points_of(ref), lt.points_of(sep)), "refined %s differs" % what)
        n0 = lm.fetch(radius if port == 2 else ulna).GetNumberOfPoints()
        contact = vtk_to_numpy(ref.GetPointData().GetArray("LigamentContact"))
        check(ref.GetNumberOfPoints() > n0 and contact.sum() > 0,
              "refined %s: %d of %d points, %d contact vertices"
              % (what, ref.GetNumberOfPoints(), n0, contact.sum()))
        # every contact node of every ligament is a vertex of the refined bone
        pts = lt.points_of(ref)
        for lig in definition.ligaments:
            d = got[lig.name]
            ids = vtk_to_numpy(d.GetPointData().GetArray("BoneVertexId"))
            bc = vtk_to_numpy(d.GetPointData().GetArray("BoneContact"))
            on = (bc == port - 1) & (ids >= 0)
            steiner = int(((bc == port - 1) & (ids < 0)).sum())
            print("   %s %s: %d contact nodes on bone vertices, %d TetGen Steiner points on the "
                  "contact faces" % (lig.name, what, int(on.sum()), steiner))
            check(np.array_equal(pts[ids[on]], lt.points_of(d)[on]),
                  "%s: its %s contact nodes are not vertices of the refined %s"
                  % (lig.name, what, what))
        print("refined %s: %d points (%d inserted), %d contact vertices"
              % (what, ref.GetNumberOfPoints(), ref.GetNumberOfPoints() - n0, contact.sum()))
    for p in reversed(made):
        simple.Delete(p)

    # Surfaces only, two ligaments.
    iom.Tetrahedralize = 0
    iom.Ligaments = ["CB", "POC"]
    two = blocks(lm.fetch(iom, "IOMLigaments CB, POC"))
    check(list(two) == ["CB", "POC"], "selected blocks: %s" % list(two))
    same(two["CB"], cb_solid, "CB solid (Tetrahedralize off)")
    # The same choice given when the filter is created (the property is set before its list
    # of names is known): exactly the named ligaments, in the definition's order.
    made = simple.IOMLigaments(Radius=radius, Ulna=ulna, Landmarks=marks, Tetrahedralize=0,
                               Ligaments=["POC", "CB"])
    two_kw = blocks(lm.fetch(made, "IOMLigaments(Ligaments=[POC, CB])"))
    check(list(two_kw) == ["CB", "POC"], "constructor keyword Ligaments: blocks %s" % list(two_kw))
    same(two_kw["CB"], cb_solid, "CB solid (constructor keyword)")
    check(list(made.Ligaments.Available) == definition.names(),
          "the check list still offers every ligament: %s" % list(made.Ligaments.Available))
    simple.Delete(made)

    # Abort from a progress observer: the run stops before the last ligament.
    iom.Ligaments = definition.names()
    iom.Tetrahedralize = 1
    seen, aborted = [], []

    def abort(o, e):
        seen.append(o.GetProgress())
        if o.GetProgress() > 0.3 and not aborted:
            aborted.append(o.GetProgress())
            o.SetAbortExecute(1)  # what ParaView's Abort button does
    tag = algo.AddObserver("ProgressEvent", abort)
    expect_error(lambda: lm.update(iom, "IOMLigaments"), ["aborted"], "abort")
    algo.RemoveObserver(tag)
    before_end = [p for p in seen if p < 1.0]  # the executive reports 1.0 when RequestData returns
    check(max(before_end) < 0.7, "the run went on after Abort (progress %g)" % max(before_end))

    # Errors.
    tmp = tempfile.mkdtemp(prefix="iom_")
    try:
        raw = json.load(open(default_path()))
        bad = dict(raw)
        bad["ligaments"] = [dict(raw["ligaments"][0], name="CB2", landmarks=[
            dict(l, label=l["label"] + "_X") for l in raw["ligaments"][0]["landmarks"]])]
        path = os.path.join(tmp, "missing_label.json")
        json.dump(bad, open(path, "w"))
        iom.DefinitionFile = path
        check(list(iom.Ligaments.Available) == ["CB2"], "domain follows the definition file: %s"
              % list(iom.Ligaments.Available))
        iom.Ligaments = ["CB2"]
        expect_error(lambda: lm.update(iom), ["ligament CB2", "CBP_R_X", "not in the Landmarks"],
                     "missing landmark")
        iom.DefinitionFile = os.path.join(tmp, "nowhere.json")
        expect_error(lambda: lm.update(iom), ["nowhere.json", "cannot read"], "missing definition")
        broken = os.path.join(tmp, "broken.json")
        open(broken, "w").write('{"format_version": 1, "name": "x", ')
        iom.DefinitionFile = broken
        expect_error(lambda: lm.update(iom), ["broken.json", "not valid JSON"], "broken definition")
        iom.DefinitionFile = ""
        # A ligament not in the definition (the raw property, as an old state or trace could
        # hold it; paraview.simple's list assignment only takes known names).
        raw = iom.GetProperty("Ligaments").SMProperty
        raw.SetNumberOfElements(2)
        raw.SetElement(0, "XYZ")
        raw.SetElement(1, "1")
        iom.UpdateVTKObjects()
        expect_error(lambda: lm.update(iom), ["no ligament 'XYZ'", "CB, AB, DOAC, DOB, POC"],
                     "unknown ligament")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    no_marks = simple.IOMLigaments(Radius=radius, Ulna=ulna)
    expect_error(lambda: lm.update(no_marks), ["no landmarks", "RadiusModel"], "no landmarks")
    # A landmark set without one label of the CB.
    lmk = lm.fetch(marks)
    labels = lmk.GetPointData().GetAbstractArray("Label")
    kept = {labels.GetValue(i): lmk.GetPoint(i) for i in range(lmk.GetNumberOfPoints())
            if labels.GetValue(i) != "CBD_U"}
    partial = simple.IOMLigaments(Radius=radius, Ulna=ulna, Landmarks=lt.producer(lt.landmarks(kept)))
    expect_error(lambda: lm.update(partial), ["ligament CB", "CBD_U", "BoneBLandmark2"],
                 "landmark missing from the input")


lt.run_main(main)
