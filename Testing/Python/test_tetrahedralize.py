"""Plane -> Triangulate -> ExtrudeLigament -> TetrahedralizeLigament through paraview.simple,
then SaveData to .feb and .inp and read the files back. Run by CTest under pvpython."""
import os
import re
import shutil
import tempfile
import time
import xml.etree.ElementTree as ET

import numpy as np

import ligament_modeling as lm
from ligament_testing import tet_quality

lm.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

W, H, T = 9.7, 30.0, 1.3
RATIO = 1.5


def field(data, name):
    return data.GetFieldData().GetAbstractArray(name).GetVariantValue(0).ToDouble()


def tets_of(grid):
    pts = vtk_to_numpy(grid.GetPoints().GetData()).astype(float)
    conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4)
    types = vtk_to_numpy(grid.GetCellTypesArray())
    assert (types == 10).all(), "non-tetra cells in the output"
    return pts, conn


def expect_error(make, what):
    try:
        lm.fetch(make())
    except lm.LigamentError as e:
        print("refused as expected (%s): %s" % (what, e))
        return
    raise AssertionError("no LigamentError for " + what)


plane = Plane(Origin=[0, 0, 0], Point1=[W, 0, 0], Point2=[0, H, 0], XResolution=10,
              YResolution=12)
sheet = Triangulate(Input=plane)
# Bone contact labels as LigamentSheet makes them: 1 along x=0 (bone A), 2 along x=W (bone B).
labelled = Calculator(Input=sheet, ResultArrayName="BoneContact", ResultArrayType="Int",
                      Function="(coordsX < 0.001) + 2*(coordsX > %g)" % (W - 0.001))
solid = ExtrudeLigament(Input=labelled, Thickness=T)
lm.fetch(solid)
t0 = time.time()
tet = TetrahedralizeLigament(Input=solid, MaxRadiusEdgeRatio=RATIO)
grid = lm.fetch(tet)
print("TetrahedralizeLigament (10x12 sheet, 1.3 mm): %.3f s, %d tets, %d nodes"
      % (time.time() - t0, grid.GetNumberOfCells(), grid.GetNumberOfPoints()))

pts, conn = tets_of(grid)
vol, ratio = tet_quality(grid)
assert (vol > 0).all(), "%d inverted tetrahedra" % int((vol <= 0).sum())
assert field(grid, "InvertedTetrahedra") == 0
assert ratio.max() <= RATIO + 1e-9, "radius-edge ratio %g above %g" % (ratio.max(), RATIO)
assert abs(field(grid, "MaxRadiusEdgeRatio") - ratio.max()) < 1e-9
assert abs(vol.sum() - W * H * T) <= 1e-6 * W * H * T, (vol.sum(), W * H * T)
assert abs(field(grid, "Volume") - W * H * T) <= 1e-6 * W * H * T
assert int(field(grid, "NumberOfTetrahedra")) == len(conn)
# The surface points keep their ids: SurfacePointId is the identity on them.
sid = vtk_to_numpy(grid.GetPointData().GetArray("SurfacePointId"))
nsurf = lm.fetch(solid).GetNumberOfPoints()
assert (sid[:nsurf] == np.arange(nsurf)).all()
# Bone contact labels: exactly the nodes on the walls x=0 (1) and x=W (2), Steiner points too.
contact = vtk_to_numpy(grid.GetPointData().GetArray("BoneContact"))
xmax = pts[:, 0].max()
expected = np.where(pts[:, 0] == 0, 1, np.where(np.abs(pts[:, 0] - xmax) < 1e-9, 2, 0))
assert (contact == expected).all(), np.nonzero(contact != expected)
surface_contact = vtk_to_numpy(lm.fetch(solid).GetPointData().GetArray("BoneContact"))
# Other integer arrays: the common value of the simplex, else -1 (Layer: 0 bottom, 1 top).
layer = vtk_to_numpy(grid.GetPointData().GetArray("Layer"))
expected_layer = np.where(np.abs(pts[:, 2]) < 1e-9, 0, np.where(np.abs(pts[:, 2] - T) < 1e-9, 1, -1))
assert (layer == expected_layer).all(), np.nonzero(layer != expected_layer)
assert (contact[:nsurf] == surface_contact).all()

# Surface remeshing (CGAL) + preserved boundary: the contact nodes stay, the mesh is finer.
t0 = time.time()
fine = lm.fetch(TetrahedralizeLigament(Input=solid, TargetEdgeLength=0.65, PreserveBoundary=1))
print("TargetEdgeLength 0.65 + PreserveBoundary: %.3f s, %d tets, radius-edge max %.3f"
      % (time.time() - t0, fine.GetNumberOfCells(), field(fine, "MaxRadiusEdgeRatio")))
fpts, fconn = tets_of(fine)
fvol, _ = tet_quality(fine)
assert (fvol > 0).all() and field(fine, "InvertedTetrahedra") == 0
assert abs(fvol.sum() - W * H * T) <= 1e-6 * W * H * T, fvol.sum()
assert fine.GetNumberOfCells() > 2 * grid.GetNumberOfCells()
fsid = vtk_to_numpy(fine.GetPointData().GetArray("SurfacePointId"))
kept = set(fsid[fsid >= 0].tolist())
assert set(np.nonzero(surface_contact)[0].tolist()) <= kept, "contact vertices moved"

# FE export through SaveData, read back.
folder = tempfile.mkdtemp(prefix="ligament_tet_")
try:
    feb = os.path.join(folder, "ligament.feb")
    inp = os.path.join(folder, "ligament.inp")
    SaveData(feb, proxy=tet, BoneAName="Radius", BoneBName="Ulna")
    SaveData(inp, proxy=tet)
    assert sorted(os.listdir(folder)) == ["ligament.feb", "ligament.inp"], os.listdir(folder)

    root = ET.parse(feb).getroot()
    assert root.tag == "febio_spec" and root.get("version") == "4.0"
    nodes = root.findall("./Mesh/Nodes/node")
    elems = root.findall("./Mesh/Elements[@type='tet4']/elem")
    tris = root.findall("./Mesh/Surface/tri3")
    assert len(nodes) == grid.GetNumberOfPoints(), (len(nodes), grid.GetNumberOfPoints())
    assert len(elems) == grid.GetNumberOfCells()
    xyz = np.array([[float(v) for v in n.text.split(",")] for n in nodes])
    assert (xyz == pts).all(), "coordinates do not read back exactly"
    tri = np.array([[int(v) for v in t.text.split(",")] for t in tris]) - 1
    # Outward closed surface: the divergence theorem gives the mesh volume.
    enclosed = np.einsum("ij,ij->i", xyz[tri[:, 0]], np.cross(xyz[tri[:, 1]], xyz[tri[:, 2]])).sum() / 6
    assert abs(enclosed - W * H * T) < 1e-6 * W * H * T, enclosed
    sets = {n.get("name"): [int(v) - 1 for v in n.text.split(",")]
            for n in root.findall("./Mesh/NodeSet")}
    assert sorted(sets) == ["Radius_contact", "Ulna_contact"], sorted(sets)
    assert sets["Radius_contact"] == list(np.nonzero(expected == 1)[0])
    assert sets["Ulna_contact"] == list(np.nonzero(expected == 2)[0])

    text = open(inp).read()
    blocks = re.split(r"^\*(?!\*)", text, flags=re.M)
    def data_lines(keyword):
        out = []
        for b in blocks:
            head, _, body = b.partition("\n")
            if head.upper().startswith(keyword):
                out += [l for l in body.splitlines() if l.strip() and not l.startswith("**")]
        return out
    assert len(data_lines("NODE")) == grid.GetNumberOfPoints()
    assert len(data_lines("ELEMENT, TYPE=C3D4")) == grid.GetNumberOfCells()
    faces = 0
    for b in blocks:
        head, _, body = b.partition("\n")
        if head.startswith("ELSET, ELSET=OuterSurface_S"):
            faces += sum(len(l.split(",")) for l in body.splitlines() if l.strip())
    assert faces == len(tris), (faces, len(tris))
    nsets = {}
    for b in blocks:
        head, _, body = b.partition("\n")
        if head.startswith("NSET, NSET="):
            nsets[head.split("=")[1].strip()] = [int(v) - 1 for v in body.replace("\n", ",").split(",")
                                                 if v.strip()]
    assert sorted(nsets) == ["BoneA_contact", "BoneB_contact"], sorted(nsets)
    assert nsets["BoneB_contact"] == list(np.nonzero(expected == 2)[0])
    print("SaveData: %d nodes, %d tets, %d surface facets in .feb and .inp"
          % (len(nodes), len(elems), len(tris)))

    # A writer error (missing folder) raises through lm.update.
    try:
        lm.update(CreateWriter(os.path.join(folder, "missing", "x.feb"), tet))
        raise AssertionError("writing into a missing folder did not fail")
    except lm.LigamentError as e:
        print("refused as expected (missing folder):", e)
    assert sorted(os.listdir(folder)) == ["ligament.feb", "ligament.inp"]
finally:
    shutil.rmtree(folder)

# Errors raise LigamentError with the filter's message.
expect_error(lambda: TetrahedralizeLigament(Input=PolyLineSource()), "no triangles")
expect_error(lambda: TetrahedralizeLigament(Input=sheet), "open sheet")
expect_error(lambda: TetrahedralizeLigament(Input=ExtrudeLigament(Input=sheet, Thickness=0)),
             "zero thickness")
expect_error(lambda: TetrahedralizeLigament(Input=solid, MaxRadiusEdgeRatio=0.5), "ratio 0.5")
expect_error(lambda: TetrahedralizeLigament(Input=solid, MaxRadiusEdgeRatio=-1), "ratio -1")
expect_error(lambda: TetrahedralizeLigament(Input=solid, MinDihedralAngle=-5), "angle -5")
expect_error(lambda: TetrahedralizeLigament(Input=solid, MaxVolume=-1), "volume -1")
expect_error(lambda: TetrahedralizeLigament(Input=solid, TargetEdgeLength=-1), "edge -1")
print("test_tetrahedralize: OK")
