"""The real radius/ulna pairs shipped in Data/bones, prepared for the pipeline (pvpython).

Each pair is a radius and an ulna of one forearm in one frame (articulated), read from
Data/bones (each source with its licence, Data/bones/README.md), scaled to millimetres and
run through PrepareBone (repair, about 3,000 vertices, anatomy field data, Side)::

    import ligament_modeling as lm
    from ligament_modeling import realbones
    lm.load_plugin()
    pair = realbones.prepared_pair("arm_r")            # {"radius": proxy, "ulna": proxy}
    left = realbones.prepared_pair("arm_r", mirrored=True)

PAIRS lists them. Four are different geometries (SOURCES): the OpenSim upper-extremity model's
arm_r pair, the whole-body models' r pair (l is the same bones mirrored by the model, plain
nearly identical to r: 0.08 mm RMS), their lv pair (a left forearm: PrepareBone against the r
bones as reference gives left, RMS ratio 1.3-1.5), and the openforge left pair. The openforge
bones are laid out for printing (the ulna reversed, not articulated): each is rigidly aligned
(RigidAlign, no scaling) onto the OpenSim l pair, so that the two take the relative pose of
that model's forearm (the alignment RMS is about 1.4-1.6 mm).

Mirroring (mirrored=True) reflects x -> -x and reverses the triangles of the prepared bones,
with their Side and PrepareBone field data mirrored too: the exact mirror image of the same
mesh, a forearm of the other side.
"""

import os
from collections import namedtuple

from . import project_root

__all__ = ["RealPair", "PAIRS", "SOURCES", "bone_data_dir", "pair", "prepared_pair",
           "mirror_x", "mirrored_polydata"]

RealPair = namedtuple("RealPair", "name radius ulna scale side note articulate_onto")

PAIRS = [
    RealPair("arm_r", "opensim/arm_r_radius.vtp", "opensim/arm_r_ulna.vtp", 1000.0, "right",
             "OpenSim upper-extremity arm model", None),
    RealPair("r", "opensim/r_radius.vtp", "opensim/r_ulna.vtp", 1000.0, "right",
             "OpenSim whole-body models", None),
    RealPair("l", "opensim/l_radius.vtp", "opensim/l_ulna.vtp", 1000.0, "left",
             "OpenSim whole-body models: the r bones mirrored", None),
    RealPair("plain", "opensim/radius.vtp", "opensim/ulna.vtp", 1000.0, "right",
             "OpenSim whole-body models: nearly the r bones", None),
    RealPair("lv", "opensim/radius_lv.vtp", "opensim/ulna_lv.vtp", 1000.0, "left",
             "OpenSim whole-body models (lv variant)", None),
    RealPair("openforge", "openforge/left_radius.stl", "openforge/left_ulna.stl", 50.0, "left",
             "openforge / HandOT low-poly left bones, articulated onto the OpenSim l pair", "l"),
]
SOURCES = ("arm_r", "r", "lv", "openforge")
BONE_TYPES = {"radius": 0, "ulna": 1}
SIDE_CODES = {"left": 1, "right": 2}


def bone_data_dir():
    """Data/bones of the project (or $LIGAMENT_BONE_DATA)."""
    return os.environ.get("LIGAMENT_BONE_DATA", os.path.join(project_root(), "Data", "bones"))


def pair(name):
    """The RealPair called `name` (KeyError listing the names otherwise)."""
    for p in PAIRS:
        if p.name == name:
            return p
    raise KeyError("no real pair %r (there are %s)" % (name, ", ".join(p.name for p in PAIRS)))


def _raw_mm(simple, path, scale):
    src = simple.OpenDataFile(os.path.join(bone_data_dir(), path))
    if src is None:
        raise FileNotFoundError(os.path.join(bone_data_dir(), path))
    mesh = simple.Clean(Input=simple.Triangulate(Input=simple.ExtractSurface(Input=src)),
                        Tolerance=0.0)
    t = simple.Transform(Input=mesh)
    t.Transform.Scale = [scale, scale, scale]
    return t


def mirror_x(data):
    """`data` mirrored x -> -x by vtkTransformFilter (points, normals, vectors); the cells keep
    their order, so a closed surface then faces inward."""
    from vtkmodules.vtkCommonTransforms import vtkTransform
    from vtkmodules.vtkFiltersGeneral import vtkTransformFilter
    t = vtkTransform()
    t.Scale(-1, 1, 1)
    f = vtkTransformFilter()
    f.SetTransform(t)
    f.SetInputData(data)
    f.Update()
    return f.GetOutput()


def mirrored_polydata(data):
    """`data` (a prepared bone) mirrored x -> -x, triangles reversed (still outward), its field
    data Side swapped and LengthAxis, DistalEnd, ProximalEnd mirrored."""
    from vtkmodules.vtkFiltersCore import vtkReverseSense
    r = vtkReverseSense()
    r.SetInputData(mirror_x(data))
    r.ReverseCellsOn()
    r.ReverseNormalsOff()
    r.Update()
    out = r.GetOutput().NewInstance()
    out.DeepCopy(r.GetOutput())
    fd = out.GetFieldData()
    fd.DeepCopy(data.GetFieldData())
    side = fd.GetAbstractArray("Side")
    if side is not None and side.IsA("vtkStringArray"):
        side.SetValue(0, {"left": "right", "right": "left"}.get(side.GetValue(0), side.GetValue(0)))
    for name in ("LengthAxis", "DistalEnd", "ProximalEnd"):
        a = fd.GetArray(name)
        if a is not None and a.GetNumberOfComponents() == 3:
            a.SetComponent(0, 0, -a.GetComponent(0, 0))
    return out


def prepared_pair(name, mirrored=False, simple=None, **prepare):
    """{"radius": proxy, "ulna": proxy, "side": "left"/"right"} of a real pair, prepared by
    PrepareBone (BoneType, Side, mm; `prepare`: further PrepareBone properties), in one frame;
    mirrored=True: its mirror image (the other side). The proxies serve vtkPolyData."""
    if simple is None:
        from paraview import simple
    from . import fetch
    from .ligaments import producer
    p = pair(name)
    out = {}
    for bone in ("radius", "ulna"):
        raw = _raw_mm(simple, getattr(p, bone), p.scale)
        if p.articulate_onto:
            onto = pair(p.articulate_onto)
            fixed = _raw_mm(simple, getattr(onto, bone), onto.scale)
            raw = simple.RigidAlign(Moving=raw, Fixed=fixed, Mirror=0, AllowScaling=0,
                                    MaximumIterations=200)
        props = dict(BoneType=BONE_TYPES[bone], Side=SIDE_CODES[p.side], Units=1)
        props.update(prepare)
        prepared = simple.PrepareBone(Input=raw, **props)
        if mirrored:
            prepared = producer(simple, mirrored_polydata(fetch(prepared, "PrepareBone %s %s"
                                                               % (name, bone))))
        out[bone] = prepared
    out["side"] = {"left": "right", "right": "left"}[p.side] if mirrored else p.side
    return out
