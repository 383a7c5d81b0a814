"""IOM Ligaments (vtkIOMLigaments): the whole IOM in one filter on the demo data.

Checks that every block equals what the separate filters (Ligament Sheet -> Extrude Ligament
with the sheet's bones -> Tetrahedralize Ligament, configured from the definition with the
Python reader, each ligament on the bones refined by the ones before) give, and the refined
bones (outputs 2 and 3) hold every contact node as a vertex:
same names, point and cell counts, coordinates, cell connectivity; the ligament list comes
from the definition file (the property's domain); progress runs across the ligaments and
Abort stops the run; an unknown ligament, a missing landmark, a bad definition file and
missing landmarks are refused with messages. The Sheets and Solids outputs (4, 5) equal the
separate Ligament Sheet and Extrude Ligament outputs with their field data, and the Summary
table (6) holds their numbers; ContinueOnFailure turns a failed ligament into a failed row
while the others are built; the progress text names each ligament and an Abort set when it
changes stops the run between ligaments.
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
import ligament_modeling.ligaments  # noqa: F401  (lm.ligaments.field)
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


def table_rows(table):
    """{Name: {column: value}} of the Summary table."""
    out = {}
    cols = [table.GetColumn(c) for c in range(table.GetNumberOfColumns())]
    for r in range(table.GetNumberOfRows()):
        row = {c.GetName(): (c.GetValue(r) if c.IsA("vtkStringArray") else c.GetTuple1(r))
               for c in cols}
        out[row["Name"]] = row
    return out


def blocks_field(bl, name, field):
    return lm.ligaments.field(bl[name], field)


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

    # Outputs 4 to 6: the sheets, the solids, the summary table.
    sheets = blocks(lm.fetch(iom, "IOMLigaments Sheets", port=4))
    solids = blocks(lm.fetch(iom, "IOMLigaments Solids", port=5))
    summary = table_rows(lm.fetch(iom, "IOMLigaments Summary", port=6))
    check(list(sheets) == list(solids) == list(summary) == definition.names(),
          "Sheets %s, Solids %s, Summary %s" % (list(sheets), list(solids), list(summary)))

    # The separate filters, chained as IOM Ligaments chains them: every ligament's sheet takes
    # the bones refined by the ligaments before it (Extrude Ligament's outputs 1 and 2).
    bone_a, bone_b = radius, ulna
    made = []
    for lig in definition.ligaments:
        sheet, solid, tets = lt.ligament_chain(bone_a, bone_b, marks, lig)
        direct = lm.fetch(tets, "separate filters %s" % lig.name)
        same(got[lig.name], direct, lig.name)
        d_sheet = lm.fetch(sheet, "separate LigamentSheet %s" % lig.name)
        d_solid = lm.fetch(solid, "separate ExtrudeLigament %s" % lig.name)
        same(sheets[lig.name], d_sheet, "%s sheet (output 4)" % lig.name)
        same(solids[lig.name], d_solid, "%s solid (output 5)" % lig.name)
        row = summary[lig.name]
        check(row["Status"] == "ok" and row["Error"] == "" and row["Seconds"] > 0,
              "%s summary row %s" % (lig.name, row))
        check(row["SheetPoints"] == d_sheet.GetNumberOfPoints()
              and row["SheetCells"] == d_sheet.GetNumberOfCells(), "%s sheet size" % lig.name)
        for data, names in ((d_sheet, ("WidthA", "WidthB", "Length", "IntraBoneSamples")),
                            (d_solid, ("SheetArea", "Volume", "MeasuredThickness")),
                            (direct, ("NumberOfTetrahedra", "MinRadiusEdgeRatio",
                                      "MaxRadiusEdgeRatio", "ShareAboveRadiusEdgeBound",
                                      "TetrahedraAboveRadiusEdgeBound", "MinDihedralAngle",
                                      "InvertedTetrahedra", "SurfaceRemeshed",
                                      "RemeshEdgeLength", "FirstPassShareAboveBound",
                                      "FiberLength"))):
            for n in names:
                want = lm.ligaments.field(data, n)
                check(want is not None and row[n] == want and blocks_field(
                    sheets if data is d_sheet else solids if data is d_solid else got,
                    lig.name, n) == want,
                      "%s: %s summary %r, block %r, separate filter %r"
                      % (lig.name, n, row[n], blocks_field(
                          sheets if data is d_sheet else solids if data is d_solid else got,
                          lig.name, n), want))
        check(row["RadiusEdgeBound"] == 1.5, "%s RadiusEdgeBound %r" % (lig.name, row["RadiusEdgeBound"]))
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

    # The stop point between ligaments: an Abort set when the progress text names the second
    # ligament stops the run before it is built.
    texts = []

    def stop_at_second(o, e):
        t = o.GetProgressText() or ""
        if not texts or texts[-1] != t:
            texts.append(t)
        if t.startswith("ligament AB "):
            o.SetAbortExecute(1)
    algo.Modified()   # run again (the aborted run above left the pipeline as it was)
    iom.SMProxy.MarkModified(iom.SMProxy)
    tag = algo.AddObserver("ProgressEvent", stop_at_second)
    expect_error(lambda: lm.update(iom, "IOMLigaments"), ["aborted", "after 1 of 5 ligaments"],
                 "abort between ligaments")
    algo.RemoveObserver(tag)
    named = [t for t in texts if t.startswith("ligament ")]
    check(named == ["ligament CB (1 of 5)", "ligament AB (2 of 5)"], "progress texts %s" % texts)

    # The Python stop point (LigamentBuilder, as the tools run it): a SIGTERM sent by the
    # on_ligament hook after the first ligament is deferred inside the progress observer and
    # aborts the filter before the second; Interrupted, no files.
    import signal
    from ligament_modeling.ligaments import LigamentBuilder
    out = tempfile.mkdtemp(prefix="iom_stop_")
    calls = []

    def hook():
        calls.append(1)
        if len(calls) == 1:
            os.kill(os.getpid(), signal.SIGTERM)
    old = lm.install_signal_handlers()
    try:
        builder = LigamentBuilder(simple, {"BoneA": radius, "BoneB": ulna}, marks, definition,
                                  out, tetrahedralize=False, on_ligament=hook)
        builder.build_all(definition.ligaments)
        raise AssertionError("LigamentBuilder: not interrupted")
    except lm.Interrupted as e:
        print("LigamentBuilder interrupted as expected: %s" % e)
    finally:
        lm.restore_signal_handlers(old)
    check(calls == [1], "on_ligament after the interruption: %d calls" % len(calls))
    check(os.listdir(out) == [], "files after the interruption: %s" % os.listdir(out))
    status = lm.status_text(builder.iom, "ErrorText")
    check("after 1 of 5 ligaments" in status, "the filter stopped between ligaments: %r" % status)
    shutil.rmtree(out)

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
        # ContinueOnFailure: the failing CB2 first, then the real CB (on the bones as they
        # were: CB2 refined nothing), equal to the chain's CB.
        both = dict(bad, ligaments=bad["ligaments"] + [raw["ligaments"][0]])
        path2 = os.path.join(tmp, "one_bad.json")
        json.dump(both, open(path2, "w"))
        iom.DefinitionFile = path2
        iom.Ligaments = ["CB2", "CB"]
        iom.ContinueOnFailure = 1
        warned = []
        data = lm.fetch(iom, "IOMLigaments ContinueOnFailure", warnings=warned)
        rows = table_rows(lm.fetch(iom, "IOMLigaments Summary", port=6))
        check(rows["CB2"]["Status"] == "failed" and "CBP_R_X" in rows["CB2"]["Error"]
              and rows["CB"]["Status"] == "ok" and rows["CB"]["Error"] == "",
              "ContinueOnFailure rows %s" % rows)
        check(np.isnan(rows["CB2"]["WidthA"]) and rows["CB"]["WidthA"] == summary["CB"]["WidthA"],
              "failed row numbers %s" % rows["CB2"])
        check(any("CBP_R_X" in w and "ContinueOnFailure" in w for w in warned),
              "the failure is a warning: %s" % warned)
        out = blocks(data)
        check(list(out) == ["CB2", "CB"] and out["CB2"] is None, "blocks %s" % out)
        for port in (4, 5):
            check(blocks(lm.fetch(iom, port=port))["CB2"] is None, "port %d CB2 block" % port)
        same(out["CB"], got["CB"], "CB after a failed ligament (ContinueOnFailure)")
        iom.ContinueOnFailure = 0
        print("ContinueOnFailure: CB2 failed (%s), CB built" % rows["CB2"]["Error"])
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
