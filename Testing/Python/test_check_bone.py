"""Check Bone (vtkCheckBone) and ligament_modeling.bones.check_bone: the field data MaxExtent
and MainAxisLength against analytic answers (a box, a tilted cylinder), the surface passed
through unchanged, and every refusal with the core's message (no triangles, NaN, 1 km from the
origin, metres, centimetres, micrometres), also as InputError naming the bone and its file.
Run by CTest under pvpython."""

import math

import numpy as np

from ligament_testing import check, close, cylinder, polydata, producer, run_main, setup
import ligament_modeling as lm
from ligament_modeling.bones import check_bone
from ligament_modeling.ligaments import InputError

simple = setup()
from vtkmodules.vtkCommonDataModel import vtkCellArray  # noqa: E402


def box(a, b, c):
    """Closed box [0,a] x [0,b] x [0,c]: 8 corners and 6 face centres, 24 outward triangles
    (each face a fan about its centre, so that the triangles keep the box's symmetry and its
    principal axes are x, y, z)."""
    p = [(x, y, z) for z in (0, c) for y in (0, b) for x in (0, a)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    tris = []
    for q in quads:
        p.append(tuple(np.mean([p[i] for i in q], axis=0)))
        tris += [(q[k], q[(k + 1) % 4], len(p) - 1) for k in range(4)]
    return np.array(p, float), np.array(tris)


def field(data, name):
    a = data.GetFieldData().GetArray(name)
    check(a is not None, "field data %s" % name)
    return a.GetValue(0)


def run(pd, name="Bone"):
    f = simple.CheckBone(Input=producer(pd), BoneName=name)
    return f, lm.fetch(f)


def refused(pd, words, what):
    f = simple.CheckBone(Input=producer(pd), BoneName="BoneA (radius)")
    try:
        lm.update(f)
    except lm.LigamentError:
        msg = lm.status_text(f, "ErrorText")
        for w in ["BoneA (radius)"] + words:
            check(w in msg, "%s: message lacks %r: %s" % (what, w, msg))
        print("ok   refused (%s): %s" % (what, msg))
        return msg
    raise AssertionError("%s: accepted" % what)


def analytic():
    # a 30 x 60 x 240 mm box: largest extent and main axis both 240 mm
    p, t = box(30.0, 60.0, 240.0)
    pd = polydata(p, t)
    pd.GetFieldData().AddArray(lm_array("Side", "right"))
    f, out = run(pd)
    close(field(out, "MaxExtent"), 240.0, 1e-9, "box MaxExtent")
    close(field(out, "MainAxisLength"), 240.0, 1e-6, "box MainAxisLength")
    check(out.GetNumberOfPoints() == 14 and out.GetNumberOfPolys() == 24, "box passed through")
    check(out.GetFieldData().GetAbstractArray("Side").GetValue(0) == "right",
          "the input's field data kept")
    check(lm.status_text(f, "ErrorText") == "", "no error")
    # a cylinder of length 200 mm, radius 10 mm, along (1, 1, 1): MainAxisLength 200; the
    # bounding box side 200/sqrt(3) + 2 r sqrt(2/3) (the rim's extent, 128 vertices)
    p, t = cylinder(0.0, 10.0, 200.0, 128, 20)
    p = p - np.array([0, 0, 100.0])
    d = np.array([1.0, 1.0, 1.0]) / math.sqrt(3.0)
    e1 = np.cross(d, [0, 0, 1.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(d, e1)
    rot = np.stack([e1, e2, d], axis=1)        # columns: x, y, z of the cylinder
    f, out = run(polydata(p @ rot.T + np.array([5.0, -3.0, 40.0]), t))
    close(field(out, "MainAxisLength"), 200.0, 1e-6, "tilted cylinder MainAxisLength")
    close(field(out, "MaxExtent"), 200.0 / math.sqrt(3.0) + 20.0 * math.sqrt(2.0 / 3.0), 0.05,
          "tilted cylinder MaxExtent")
    print("ok   box 240/240 mm, tilted cylinder %.3f / %.3f mm"
          % (field(out, "MainAxisLength"), field(out, "MaxExtent")))
    # through the Python API: a proxy or a vtkPolyData
    size = check_bone(simple, producer(polydata(*box(30.0, 60.0, 240.0))), "radius", "r.vtp")
    check(size == (240.0, size.main_axis_length) and abs(size.main_axis_length - 240) < 1e-6,
          "check_bone %r" % (size,))
    check(abs(check_bone(simple, polydata(*box(20.0, 25.0, 100.0)), "ulna").max_extent - 100)
          < 1e-9, "check_bone of a vtkPolyData")


def lm_array(name, value):
    from vtkmodules.vtkCommonCore import vtkStringArray
    a = vtkStringArray()
    a.SetName(name)
    a.InsertNextValue(value)
    return a


def errors():
    p, t = box(30.0, 60.0, 240.0)
    lines = polydata(p, t)          # the box's points with one line and no triangles
    edge = vtkCellArray()
    edge.InsertNextCell(2, [0, 7])
    lines.SetPolys(vtkCellArray())
    lines.SetLines(edge)
    refused(lines, ["is empty", "0 triangles", "triangle surface"], "lines only")
    nan = p.copy()
    nan[3, 1] = float("nan")
    refused(polydata(nan, t), ["point 3", "non-finite"], "NaN")
    refused(polydata(p + np.array([2e6, 0, 0]), t), ["1 km", "not in millimetres"], "far away")
    m = refused(polydata(p / 1000.0, t), ["only 0.24 units", "scale by 1000",
                                           "Scale the mesh x1000 (metres)"], "metres")
    check("centimetres)" not in m.split("Scale the mesh")[1], "metres: no cm advice: %s" % m)
    refused(polydata(p / 40.0, t), ["only 6 units", "x10 (centimetres) or x1000 (metres)"],
            "centimetres")
    refused(polydata(p * 1000.0, t), ["240000 units", "not a bone in millimetres",
                                      "micrometres (scale by 0.001)"], "micrometres")
    # Python: InputError with the filter's message, naming the bone and its file
    try:
        check_bone(simple, producer(polydata(p / 1000.0, t)), "BoneA (radius)", "/x/bone.vtp")
    except InputError as e:
        check(str(e).startswith("BoneA (radius) /x/bone.vtp: the bone is only 0.24 units"),
              "InputError %s" % e)
        print("ok   check_bone: InputError: %s" % e)
    else:
        raise AssertionError("check_bone accepted a metre-scaled bone")


def main():
    analytic()
    errors()
    print("check bone: OK")


if __name__ == "__main__":
    run_main(main)
