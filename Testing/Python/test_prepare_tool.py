"""The command-line tool Python/ligament_prepare.py (PrepareBone on mesh files), run as a child
process (pvpython) as a user runs it, on real meshes of Data/bones:

- the OpenSim arm_r radius (.vtp, metres; the bone type from the file name): exit 0; the
  output is VTK XML in inline binary mode (not appended), closed and manifold (every edge in
  exactly two triangles, consistently oriented, checked with numpy), in mm (units found: m,
  x1000; its extent along LengthAxis is BoneLength, 190-290 mm), with PrepareBone's field
  data (BoneType, Units, UnitScale, BoneLength, LengthAxis a unit vector, DistalEnd, Side as
  given, PreparationSummary, ...); the same mesh through the PrepareBone filter directly gives
  the same vertices, triangles and field data (names and values); the report and progress
  lines are printed;
- several bones in one call (--bone radius=... --bone ulna=... --output DIR) in other formats
  and units: the openforge pair (binary .stl, arbitrary units) with --scale-factor 50, and the
  same bones written here as .obj in metres and .ply in centimetres with --units auto (found:
  m and cm); each DIR/<name>.vtp has its BoneType and Side;
- --side auto with --reference (the OpenSim r radius, right): Side right, SideMethod reference;
  the option words mapped to PrepareBone properties, and contradicting options refused;
- bad input, each exit status 2 with a message naming the input and what to do, and nothing
  written: a missing file, a web page saved as .stl, a text file as .ply, a truncated .vtp, a bad --bone-type, a file
  name that says no bone type, the openforge radius with --units auto (no unit fits), the
  openforge ulna with --units m (4.7 m long: not a bone in millimetres), an
  --output that is the input, a second bone that fails (the first is not written either);
- no temporary file (.<name>.tmp-<pid>) is left anywhere.
Run by CTest under pvpython (LIGAMENT_PLUGIN, LIGAMENT_BONE_DATA, PYTHONPATH)."""

import os
import shutil
import tempfile

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersGeneral import vtkTransformFilter
from vtkmodules.vtkCommonTransforms import vtkTransform
from vtkmodules.vtkIOGeometry import vtkOBJWriter, vtkSTLReader
from vtkmodules.vtkIOPLY import vtkPLYWriter

import ligament_modeling as lm
from ligament_modeling import preparation
from ligament_testing import BONE_DATA, check, points_of, read_xml, run_main, setup, triangles_of
from pipeline_testing import leftovers, run_tool

TOOL = "ligament_prepare.py"
RADIUS = os.path.join(BONE_DATA, "opensim", "arm_r_radius.vtp")
OF_RADIUS = os.path.join(BONE_DATA, "openforge", "left_radius.stl")
OF_ULNA = os.path.join(BONE_DATA, "openforge", "left_ulna.stl")


def fields(data):
    """{name: str or numpy array} of the field data."""
    fd = data.GetFieldData()
    out = {}
    for i in range(fd.GetNumberOfArrays()):
        a = fd.GetAbstractArray(i)
        out[a.GetName()] = a.GetValue(0) if a.IsA("vtkStringArray") else vtk_to_numpy(a).copy()
    return out


def check_closed(name, data):
    """Every undirected edge in exactly two triangles, every directed edge once (consistent
    orientation), outward (positive signed volume)."""
    pts, tris = points_of(data), triangles_of(data)
    directed = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    _, dcount = np.unique(directed, axis=0, return_counts=True)
    _, ucount = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
    check(dcount.max() == 1, "%s: inconsistent orientation or non-manifold edge" % name)
    check((ucount == 2).all(), "%s: %d edges not shared by exactly two triangles (open or "
          "non-manifold)" % (name, int((ucount != 2).sum())))
    c = pts.mean(axis=0)
    a, b, d = pts[tris[:, 0]] - c, pts[tris[:, 1]] - c, pts[tris[:, 2]] - c
    check(np.einsum("ij,ij->i", a, np.cross(b, d)).sum() > 0, "%s: not outward" % name)


def check_prepared(path, bone_type, side, units, length_range):
    """Read back a prepared file and check it; returns (data, fields)."""
    data = read_xml(path)                 # inline binary, not appended, not empty
    f = fields(data)
    for name in ("BoneType", "Units", "UnitScale", "BoneLength", "LengthAxis", "DistalEnd",
                 "ProximalEnd", "Side", "SideMethod", "Closed", "HausdorffDistance",
                 "PreparationSummary"):
        check(name in f, "%s: field data %s missing (has %s)" % (path, name, ", ".join(f)))
    check(f["BoneType"] == bone_type, "%s: BoneType %s" % (path, f["BoneType"]))
    check(f["Side"] == side, "%s: Side %s, not %s" % (path, f["Side"], side))
    check(f["Units"] == units, "%s: Units %s, not %s" % (path, f["Units"], units))
    check(f["Closed"][0] == 1, "%s: not closed (field data)" % path)
    check_closed(path, data)
    axis = f["LengthAxis"].reshape(3)
    check(abs(np.linalg.norm(axis) - 1) < 1e-9, "%s: LengthAxis not a unit vector" % path)
    s = points_of(data) @ axis
    length = float(f["BoneLength"][0])
    check(abs((s.max() - s.min()) - length) < 1.0, "%s: extent along LengthAxis %.1f mm, "
          "BoneLength %.1f mm" % (path, s.max() - s.min(), length))
    check(length_range[0] <= length <= length_range[1], "%s: length %.1f mm outside %s"
          % (path, length, length_range))
    n = data.GetNumberOfPoints()
    check(2700 <= n <= 3300, "%s: %d vertices (about 3,000 wanted)" % (path, n))
    print("%s: %d vertices, %s, length %.1f mm, Units %s x%g, Side %s"
          % (os.path.basename(path), n, bone_type, length, f["Units"], f["UnitScale"][0],
             f["Side"]))
    return data, f


def expect_refused(args, words, tmp):
    """The tool exits 2 with an error message containing every one of `words`."""
    before = set(os.listdir(tmp))
    rc, out, err = run_tool(TOOL, args)
    check(rc == 2, "exit status %s, not 2, for %s" % (rc, args))
    line = [l for l in err.splitlines() if "error:" in l]
    check(line, "no error message for %s: %s" % (args, err))
    for w in words:
        check(w in line[-1], "error message for %s lacks %r: %s" % (args, w, line[-1]))
    check(set(os.listdir(tmp)) == before, "%s wrote %s" % (args, set(os.listdir(tmp)) - before))


def scaled_copy(path, factor):
    r = vtkSTLReader()
    r.SetFileName(path)
    t = vtkTransform()
    t.Scale(factor, factor, factor)
    f = vtkTransformFilter()
    f.SetTransform(t)
    f.SetInputConnection(r.GetOutputPort())
    f.Update()
    return f.GetOutput()


def main():
    simple = setup()
    tmp = tempfile.mkdtemp(prefix="prepare_tool_")

    # 1. One bone, metres, the bone type from the file name.
    out = os.path.join(tmp, "radius_prepared.vtp")
    rc, text, err = run_tool(TOOL, [RADIUS, "--side", "right", "--output", out])
    check(rc == 0, "ligament_prepare.py on %s: exit %s\n%s" % (RADIUS, rc, err))
    for w in ("[prepare] radius:   units: m, x1000", "[prepare] radius:   repair:",
              "[prepare] radius:   resolution:", "[prepare] radius:   anatomy:",
              "[prepare] radius: warning: the bone was scaled by 1000", "-> %s" % out,
              "[prepare] finished: 1 bone prepared"):
        check(w in text, "progress / report line %r missing" % w)
    check(text.count("units: m, x1000") == 1, "the report is printed more than once")
    data, f = check_prepared(out, "radius", "right", "m", (190.0, 290.0))
    check(f["UnitScale"][0] == 1000.0, "UnitScale %s" % f["UnitScale"])

    # ... the same as the filter directly on the same mesh.
    direct = lm.fetch(simple.PrepareBone(Input=simple.XMLPolyDataReader(FileName=[RADIUS]),
                                         BoneType=0, Side=2), "PrepareBone directly")
    check(direct.GetNumberOfPoints() == data.GetNumberOfPoints() and
          direct.GetNumberOfCells() == data.GetNumberOfCells(),
          "tool %d vertices / %d triangles, filter %d / %d"
          % (data.GetNumberOfPoints(), data.GetNumberOfCells(), direct.GetNumberOfPoints(),
             direct.GetNumberOfCells()))
    check(np.allclose(points_of(direct), points_of(data), rtol=0, atol=1e-9),
          "tool and filter vertices differ")
    check(np.array_equal(triangles_of(direct), triangles_of(data)), "triangles differ")
    fd = fields(direct)
    check(sorted(fd) == sorted(f), "field data names differ: %s"
          % sorted(set(fd) ^ set(f)))
    for k, v in fd.items():
        if isinstance(v, str):
            check(v == f[k], "field %s: %r vs %r" % (k, v, f[k]))
        else:
            check(np.allclose(v, f[k], rtol=1e-12, atol=0), "field %s: %s vs %s" % (k, v, f[k]))
    print("tool output = PrepareBone directly: %d vertices, %d field arrays"
          % (data.GetNumberOfPoints(), len(fd)))

    # 2. Several bones in one call; .stl in arbitrary units with --scale-factor.
    folder = os.path.join(tmp, "openforge")
    rc, text, err = run_tool(TOOL, ["--bone", "radius=" + OF_RADIUS, "--bone", "ulna=" + OF_ULNA,
                                    "--scale-factor", "50", "--side", "left",
                                    "--output", folder])
    check(rc == 0, "two bones: exit %s\n%s" % (rc, err))
    check(sorted(os.listdir(folder)) == ["radius.vtp", "ulna.vtp"], os.listdir(folder))
    check_prepared(os.path.join(folder, "radius.vtp"), "radius", "left", "explicit", (190, 290))
    check_prepared(os.path.join(folder, "ulna.vtp"), "ulna", "left", "explicit", (210, 320))
    check("[prepare] finished: 2 bones prepared" in text, "finished line")

    # ... .obj in metres and .ply in centimetres, units found automatically.
    raw = os.path.join(tmp, "raw")
    os.makedirs(raw)
    w = vtkOBJWriter()
    w.SetInputData(scaled_copy(OF_RADIUS, 50.0 / 1000.0))
    w.SetFileName(os.path.join(raw, "forearm_radius.obj"))
    check(w.Write() == 1, "writing the .obj")
    w = vtkPLYWriter()
    w.SetInputData(scaled_copy(OF_ULNA, 50.0 / 10.0))
    w.SetFileName(os.path.join(raw, "forearm_ulna.ply"))
    check(w.Write() == 1, "writing the .ply")
    folder = os.path.join(tmp, "formats")
    rc, text, err = run_tool(TOOL, ["--bone", "radius=" + os.path.join(raw, "forearm_radius.obj"),
                                    "--bone", "ulna=" + os.path.join(raw, "forearm_ulna.ply"),
                                    "--units", "auto", "--side", "right", "--output", folder])
    check(rc == 0, ".obj / .ply: exit %s\n%s" % (rc, err))
    check_prepared(os.path.join(folder, "radius.vtp"), "radius", "right", "m", (190, 290))
    check_prepared(os.path.join(folder, "ulna.vtp"), "ulna", "right", "cm", (210, 320))

    # ... the side told by a reference bone of known side (--side auto, the default).
    out = os.path.join(tmp, "side_from_reference.vtp")
    ref = os.path.join(BONE_DATA, "opensim", "r_radius.vtp")
    rc, text, err = run_tool(TOOL, [RADIUS, "--reference", ref, "--reference-side", "right",
                                    "--output", out])
    check(rc == 0, "--reference: exit %s\n%s" % (rc, err))
    _, f = check_prepared(out, "radius", "right", "m", (190, 290))
    check(f["SideMethod"].startswith("reference") and f["ReferenceSide"] == "right",
          "SideMethod %s" % f["SideMethod"])

    # The option words -> PrepareBone properties (no filter run).
    props = preparation.properties
    check(props(units="um") == {"Units": 4, "ScaleFactor": 0.001}, "um")
    check(props(units="m", target_vertices=4000) == {"Units": 3, "TargetVertices": 4000}, "m")
    check(props(scale_factor=50.0) == {"Units": 4, "ScaleFactor": 50.0}, "scale")
    check(props(distal_hint=[1, 2, 3]) == {"DistalHint": [1, 2, 3], "DistalEnd": 3}, "hint")
    check(props(keep_spikes=True, fill_holes="holes-and-cuts", resolution="decimate") ==
          {"RemoveSpikes": 0, "FillHoles": 2, "ResolutionMethod": 2}, "enums")
    for bad, words in ((dict(units="m", scale_factor=2.0), "either --units m or --scale-factor"),
                       (dict(distal_end="hint"), "--distal-end hint needs --distal-hint"),
                       (dict(distal_end="minus", distal_landmark="X"), "--distal-landmark needs"),
                       (dict(units="inch"), "--units must be auto, mm, cm, m, um or normalise"),
                       (dict(colour="red"), "unknown preparation option")):
        try:
            props(**bad)
            check(False, "%s accepted" % bad)
        except preparation.InputError as e:
            check(words in str(e), "%s: %s" % (bad, e))

    # 3. Bad input: exit 2, a message naming the input and what to do, nothing written.
    bad = os.path.join(tmp, "bad")
    os.makedirs(bad)
    missing = os.path.join(bad, "no_such_radius.stl")
    expect_refused([missing, "--output", os.path.join(bad, "x.vtp")],
                   ["not found", missing, "give the path of a mesh file"], bad)
    garbage = os.path.join(bad, "download_radius.stl")      # a web page saved as .stl
    with open(garbage, "w") as fh:
        fh.write("<html><body>404 Not Found</body></html>\n")
    expect_refused([garbage, "--output", os.path.join(bad, "x.vtp")],
                   [garbage, "STLReader", "give a complete, readable mesh file"], bad)
    noply = os.path.join(bad, "notes_ulna.ply")
    with open(noply, "w") as fh:
        fh.write("not a PLY file\n")
    expect_refused([noply, "--output", os.path.join(bad, "x.vtp")],
                   ["ParaView cannot read %s" % noply, "give a complete, readable mesh file"],
                   bad)
    truncated = os.path.join(bad, "truncated_radius.vtp")
    with open(RADIUS, "rb") as fh:
        head = fh.read(3000)
    with open(truncated, "wb") as fh:
        fh.write(head)
    expect_refused([truncated, "--output", os.path.join(bad, "x.vtp")],
                   [truncated, "truncated"], bad)
    expect_refused([RADIUS, "--bone-type", "femur", "--output", os.path.join(bad, "x.vtp")],
                   ["--bone-type", "invalid choice: 'femur'"], bad)
    copy = os.path.join(bad, "bone.vtp")
    shutil.copy(RADIUS, copy)
    expect_refused([copy, "--output", os.path.join(bad, "x.vtp")],
                   ["bone type of %s is not known" % copy, "--bone-type radius, ulna or generic"],
                   bad)
    expect_refused([copy, "--bone-type", "radius", "--output", copy],
                   ["would overwrite the input", copy], bad)
    expect_refused([OF_RADIUS, "--output", os.path.join(bad, "x.vtp")],
                   [OF_RADIUS, "cannot tell the units", "--units", "--scale-factor"], bad)
    expect_refused([OF_ULNA, "--units", "m", "--output", os.path.join(bad, "x.vtp")],
                   [OF_ULNA, "not a bone in millimetres", "took the units as m, x1000",
                    "--units"], bad)
    # a failing second bone: the first is not written either
    expect_refused(["--bone", "radius=" + RADIUS, "--bone", "ulna=" + garbage, "--output",
                    os.path.join(bad, "pair")], [garbage, "ulna mesh"], bad)
    expect_refused([RADIUS, "--scale-factor", "-3", "--output", os.path.join(bad, "x.vtp")],
                   ["--scale-factor must be positive"], bad)

    # 4. No temporary or partial file anywhere.
    check(not leftovers(tmp), "left behind: %s" % leftovers(tmp))
    shutil.rmtree(tmp)


run_main(main)
