"""The bad-input catalogue (docs/Robustness.md): malformed and hostile inputs, each generated in
a temporary folder and fed to the filter, reader, writer or command-line tool it targets.
Every case states what must happen:

  error    the step fails with a message matching the case's pattern (what is wrong, which
           input, what to do), through lm.update/fetch (a LigamentError) or, for the command
           line, a non-zero exit status with the message on stderr;
  warning  the input is legitimate but unusual (open bone, ...): the step succeeds and warns;

and, for every case, no crash, no hang (a time limit per case) and no partial output (the
case's output folder holds no file afterwards, temporary files included).

The filter cases run in worker processes (pvpython, plugin loaded once per worker): a case
that crashes its worker fails with its name and the worker is restarted for the rest; a case
that hangs is killed after CASE_TIMEOUT seconds. The command-line cases run pvbatch
Python/ligament_single_subject.py one process each. Prints "bad-input catalogue: N cases, N passed".

Run by CTest under pvpython; alone: ctest --test-dir build -R bad_input_catalogue
--output-on-failure (or pvpython Testing/Python/test_bad_input_catalogue.py with
LIGAMENT_PLUGIN and PYTHONPATH=Python set; one case: ... --case NAME)."""

import json
import os
import random
import re
import select
import shutil
import struct
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.environ.get("LIGAMENT_SOURCE_DIR", os.path.dirname(os.path.dirname(HERE)))
DEMO = os.path.join(ROOT, "Data", "demo")
DEMO_A = os.path.join(DEMO, "demo01_radius.vtp")
DEMO_B = os.path.join(DEMO, "demo01_ulna.vtp")
DEMO_LANDMARKS = os.path.join(DEMO, "demo01_landmarks.vtp")
DEMO_CSV = os.path.join(DEMO, "demo01_landmarks.csv")
CASE_TIMEOUT = 120.0   # seconds per case (a hang fails the case)
CB = dict(BoneALandmark1="CBP_R", BoneALandmark2="CBD_R",
          BoneBLandmark1="CBP_U", BoneBLandmark2="CBD_U")

CASES = []   # (name, kind, function, expected, pattern)


def garbage(n, seed):
    """n bytes of fixed pseudo-random garbage: the same in every run, so that a case cannot
    pass or fail by chance (random bytes once made VTK's STL reader abort)."""
    return random.Random(seed).randbytes(n)

def case(expected, pattern, kind="filter"):
    """Register a case. expected: 'error' or 'warning'; pattern: regex the message must
    match (case-insensitive)."""
    def register(fn):
        CASES.append((fn.__name__, kind, fn, expected, pattern))
        return fn
    return register


def table_cases(make, rows, expected="error", kind="filter"):
    """Register one case per row (name, pattern, *args): the case runs make(tmp, *args) and
    expects `expected` with a message matching the pattern."""
    for name, pattern, *args in rows:
        CASES.append((name, kind, lambda tmp, a=tuple(args): make(tmp, *a), expected, pattern))


def write_file(tmp, name, content):
    """tmp/name holding `content` (bytes, text, or a function giving them); returns its path."""
    if callable(content):
        content = content()
    p = os.path.join(tmp, name)
    with open(p, "wb") as f:
        f.write(content.encode("utf-8") if isinstance(content, str) else content)
    return p


# ----------------------------------------------------------------------------------------
# inputs (worker side: paraview.simple and the plugin are loaded)

def simple():
    from paraview import simple as s
    return s


def lt():
    import ligament_testing
    return ligament_testing


def demo_bone(path=DEMO_A):
    return lt().read_vtp(path)


def demo_landmarks():
    return lt().read_vtp(DEMO_LANDMARKS)


def with_points(data, fn):
    """Copy of a polydata with its points array replaced by fn(numpy points)."""
    return lt().with_points(data, fn(lt().points_of(data).copy()))


def sheet(bone_a=None, bone_b=None, landmarks=None, **props):
    """LigamentSheet (CB of the demo subject) on the given data objects (defaults: demo)."""
    s = simple()
    P = lt().producer
    args = dict(CB)
    args.update(props)
    inputs = {}
    for name, data, default in (("BoneA", bone_a, DEMO_A), ("BoneB", bone_b, DEMO_B),
                                ("Landmarks", landmarks, None)):
        if data is False:
            continue   # input left unconnected
        if data is None:
            data = demo_landmarks() if default is None else demo_bone(default)
        inputs[name] = P(data)
    return s.LigamentSheet(LigamentName="CB", **inputs, **args)


def run(proxy, what):
    """Update; returns the output and the filter's warnings (raises LigamentError)."""
    import ligament_modeling as lm
    from vtkmodules.util.vtkConstants import VTK_STRING
    warnings = []

    def on_warning(obj, event, data=None):
        warnings.append(str(data))

    on_warning.CallDataType = VTK_STRING
    obj = proxy.GetClientSideObject()
    tag = obj.AddObserver("WarningEvent", on_warning)
    try:
        data = lm.fetch(proxy, what)
    finally:
        obj.RemoveObserver(tag)
    return data, warnings


def good_solid():
    s = simple()
    return s.ExtrudeLigament(Input=sheet(), Thickness=1.3)


def tets_proxy():
    return simple().TetrahedralizeLigament(Input=good_solid())


def polydata(points, triangles):
    return lt().polydata(points, triangles)


def cylinder(open_ends=False, scale=1.0):
    pts, tris = lt().cylinder(0.0, 5.0, 60.0, 24, 12)
    if open_ends:
        n = 24 * 13
        tris = [t for t in tris if max(t) < n]
        pts = pts[:n]
    return polydata(pts * scale, tris)


# ----------------------------------------------------------------------------------------
# bone geometry (LigamentSheet)

def with_value(index, value):
    """A points transform (for with_points) that sets the coordinate p[index] to value."""
    def f(p):
        p[index] = value
        return p
    return f


table_cases(lambda tmp, fn: run(sheet(bone_a=with_points(demo_bone(), fn)), "LigamentSheet"), [
    # (name, pattern, the transform of BoneA's points)
    ("bone_nan_coordinate", r"BoneA.*(NaN|finite)", with_value((5, 1), float("nan"))),
    ("bone_inf_coordinate", r"BoneA.*(NaN|Inf|finite)", with_value((0, 2), float("inf"))),
    ("bone_huge_coordinates", r"BoneA.*(1e\+?0?6|too far|coordinates).*mm", lambda p: p + 1e30),
    ("bone_metre_scaled_with_mm_landmarks", r"BoneA.*(metre|centimetre).*scale",
     lambda p: p / 1000.0),
    ("bone_micrometre_scaled", r"BoneA.*(larger|extent|too large).*(scale|unit|mm)",
     lambda p: p * 1000.0),
])


@case("error", r"BoneA.*(empty|no points|no triangles)")
def bone_empty(tmp):
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    return run(sheet(bone_a=vtkPolyData()), "LigamentSheet")


def polys_of(d):
    """The polygons of a vtkPolyData as lists of point ids."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    conn = vtk_to_numpy(d.GetPolys().GetConnectivityArray())
    offsets = vtk_to_numpy(d.GetPolys().GetOffsetsArray())
    return [list(conn[a:b]) for a, b in zip(offsets[:-1], offsets[1:])]


def sheet_on_cells(d, **cells):
    """LigamentSheet on the bone `d` (BoneA) with its cells replaced: Polys=, Verts=, Lines=
    lists of point-id lists."""
    from vtkmodules.vtkCommonDataModel import vtkCellArray
    for kind, lists in cells.items():
        a = vtkCellArray()
        for c in lists:
            a.InsertNextCell(len(c), [int(i) for i in c])
        getattr(d, "Set" + kind)(a)
    return run(sheet(bone_a=d), "LigamentSheet")


@case("error", r"BoneA.*(no triangles|triangle surface|empty)")
def bone_points_only(tmp):
    d = demo_bone()
    return sheet_on_cells(d, Polys=[], Verts=[[i] for i in range(d.GetNumberOfPoints())])


@case("error", r"BoneA.*(no triangles|triangle surface|lines|empty)")
def bone_lines_only(tmp):
    d = demo_bone()
    return sheet_on_cells(d, Polys=[], Lines=[[i, i + 1] for i in range(d.GetNumberOfPoints() - 1)])


@case("error", r"BoneA.*degenerate")
def bone_all_degenerate_triangles(tmp):
    import numpy as np
    pts = np.array([[0, 0, 0], [50, 0, 0], [100, 0, 0], [0, 0, 0.0]])
    return run(sheet(bone_a=polydata(pts, [(0, 1, 2), (0, 3, 1), (1, 1, 2)])), "LigamentSheet")


@case("error", r"BoneA.*point id outside")
def bone_triangle_index_out_of_range(tmp):
    d = demo_bone()
    return sheet_on_cells(d, Polys=polys_of(d) + [[0, 1, d.GetNumberOfPoints() + 1000]])


@case("warning", r"(duplicate|non-manifold)")
def bone_duplicate_triangles(tmp):
    d = demo_bone()
    return sheet_on_cells(d, Polys=2 * polys_of(d))   # every triangle twice


@case("warning", r"open")
def bone_open_surface(tmp):
    d = demo_bone()
    # punch holes: every 50th triangle removed
    return sheet_on_cells(d, Polys=[c for i, c in enumerate(polys_of(d)) if i % 50 != 7])


@case("warning", r"non-manifold")
def bone_non_manifold(tmp):
    import numpy as np
    d = demo_bone()
    # a fin: a triangle on an existing edge of the bone (three triangles on one edge)
    n = d.GetNumberOfPoints()
    pts = d.GetPoints()
    polys = polys_of(d)
    a, b = int(polys[0][0]), int(polys[0][1])
    pa, pb = np.array(pts.GetPoint(a)), np.array(pts.GetPoint(b))
    pts.InsertNextPoint(*((pa + pb) / 2 + np.array([0.0, 0.0, 3.0])))
    return sheet_on_cells(d, Polys=polys + [[a, b, n]])


@case("error", r"CBP_U is [0-9.]+ mm from BoneB.*same frame")
def bone_a_equals_bone_b(tmp):
    return run(sheet(bone_b=demo_bone(DEMO_A)), "LigamentSheet")


# ----------------------------------------------------------------------------------------
# landmarks (LigamentSheet)

def landmark_dict():
    d = demo_landmarks()
    arr = d.GetPointData().GetAbstractArray("Label")
    return {arr.GetValue(i): d.GetPoint(i) for i in range(d.GetNumberOfPoints())}


table_cases(lambda tmp, props: run(sheet(**props), "LigamentSheet"), [
    # (name, pattern, the LigamentSheet landmark properties)
    # the ulna's landmarks given for the radius and the other way round
    ("landmarks_wrong_side", r"(CBP_U|CBD_U).*(farther|distance|not on|from its bone)",
     dict(BoneALandmark1="CBP_U", BoneALandmark2="CBD_U",
          BoneBLandmark1="CBP_R", BoneBLandmark2="CBD_R")),
    # B1 and B2 swapped: the quadrilateral A1-A2-B2-B1 is a bow tie, the sheet crosses itself
    ("landmarks_crossed_sheet", r"landmarks of CB cross.*swap CBD_U and CBP_U",
     dict(BoneBLandmark1="CBD_U", BoneBLandmark2="CBP_U")),
    # both ends of the attachment on bone A are the same landmark: a sheet of zero width
    ("landmarks_coincident_ends",
     r"end vertices of CB on BoneA coincide \(CBP_R and CBP_R.*needs a width",
     dict(BoneALandmark1="CBP_R", BoneALandmark2="CBP_R")),
    ("landmarks_missing_label",
     r"'NOPE' \(BoneALandmark1\) is not in the Landmarks input; it has: .*CBP_R",
     dict(BoneALandmark1="NOPE")),
])


@case("error", r"(duplicate|more than once|twice)")
def landmarks_duplicate_label(tmp):
    lm = landmark_dict()
    items = list(lm.items()) + [("CBP_R", lm["CBP_R"])]
    from vtkmodules.vtkCommonCore import vtkPoints, vtkStringArray
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    pd, pts, arr, verts = vtkPolyData(), vtkPoints(), vtkStringArray(), vtkCellArray()
    arr.SetName("Label")
    for i, (l, p) in enumerate(items):
        pts.InsertNextPoint(*p)
        arr.InsertNextValue(l)
        verts.InsertNextCell(1, [i])
    pd.SetPoints(pts)
    pd.SetVerts(verts)
    pd.GetPointData().AddArray(arr)
    return run(sheet(landmarks=pd), "LigamentSheet")


@case("error", r"Label")
def landmarks_without_label_array(tmp):
    d = demo_landmarks()
    d.GetPointData().RemoveArray("Label")
    return run(sheet(landmarks=d), "LigamentSheet")


@case("error", r"'CBP_R' \(BoneALandmark1\) is not in the Landmarks input; it has: 0 1")
def landmarks_numeric_label_array(tmp):
    from vtkmodules.vtkCommonCore import vtkIntArray
    d = demo_landmarks()
    d.GetPointData().RemoveArray("Label")
    a = vtkIntArray()
    a.SetName("Label")
    for i in range(d.GetNumberOfPoints()):
        a.InsertNextValue(i)
    d.GetPointData().AddArray(a)
    return run(sheet(landmarks=d), "LigamentSheet")


@case("error", r"(NaN|Inf|finite)")
def landmarks_nan_position(tmp):
    f = with_value((slice(None), 0), float("nan"))
    return run(sheet(landmarks=with_points(demo_landmarks(), f)), "LigamentSheet")


@case("error", r"(BoneB|input port 1|port 1).*(missing|connect|connection)")
def sheet_missing_input_port(tmp):
    return run(sheet(bone_b=False), "LigamentSheet")


@case("error", r"(vtkPolyData|triangle surface|polydata|type)")
def sheet_wrong_input_type(tmp):
    from vtkmodules.vtkCommonDataModel import vtkImageData
    img = vtkImageData()
    img.SetDimensions(4, 4, 4)
    img.AllocateScalars(10, 1)
    return run(sheet(bone_a=img), "LigamentSheet")


# ----------------------------------------------------------------------------------------
# other filters

@case("error", r"[Tt]hickness")
def extrude_nan_thickness(tmp):
    return run(simple().ExtrudeLigament(Input=sheet(), Thickness=float("nan")), "Extrude")


@case("error", r"(closed|boundary|open sheet)")
def extrude_closed_surface(tmp):
    return run(simple().ExtrudeLigament(Input=lt().producer(cylinder()), Thickness=1.0),
               "Extrude")


@case("error", r"(closed|watertight|open|boundary)")
def tetrahedralize_open_surface(tmp):
    return run(simple().TetrahedralizeLigament(Input=lt().producer(cylinder(open_ends=True))),
               "Tetrahedralize")


@case("error", r"self-intersect")
def tetrahedralize_self_intersecting_surface(tmp):
    import numpy as np
    from vtkmodules.vtkFiltersCore import vtkAppendPolyData
    # two closed cylinders that pass through each other: one closed, oriented surface that
    # intersects itself
    a = cylinder()
    b = with_points(cylinder(), lambda p: p @ np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]])
                    + np.array([0, 30.0, 30.0]))
    ap = vtkAppendPolyData()
    ap.AddInputData(a)
    ap.AddInputData(b)
    ap.Update()
    return run(simple().TetrahedralizeLigament(Input=lt().producer(ap.GetOutput())),
               "Tetrahedralize")


@case("error", r"(Reference|Mesh).*(empty|no points)")
def similarity_empty_reference(tmp):
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    P = lt().producer
    return run(simple().MeshSimilarity(Mesh=P(demo_bone()), Reference=P(vtkPolyData())),
               "MeshSimilarity")


@case("error", r"(NaN|Inf|finite)")
def similarity_nan_mesh(tmp):
    P = lt().producer
    f = with_value(3, float("nan"))
    return run(simple().MeshSimilarity(Mesh=P(with_points(demo_bone(), f)),
                                       Reference=P(demo_bone())), "MeshSimilarity")


@case("error", r"(NaN|Inf|finite)")
def rigid_align_nan_fixed(tmp):
    P = lt().producer
    f = with_value(0, float("inf"))
    return run(simple().RigidAlign(Moving=P(demo_bone()), Fixed=P(with_points(demo_bone(), f))),
               "RigidAlign")


# ----------------------------------------------------------------------------------------
# files: bones (readers -> LigamentSheet), landmarks (LandmarkReader), models (ShapeModelReader)

def bone_file_sheet(path):
    import ligament_modeling as lm
    s = simple()
    try:
        reader = s.OpenDataFile(path)   # raises RuntimeError when no reader takes the file
    except RuntimeError as e:
        raise lm.LigamentError(str(e))
    if reader is None:
        raise lm.LigamentError("no reader for %s" % path)
    surf = s.ExtractSurface(Input=reader)
    return run(s.LigamentSheet(BoneA=surf, BoneB=lt().producer(demo_bone(DEMO_B)),
                               Landmarks=lt().producer(demo_landmarks()), LigamentName="CB",
                               **CB), "LigamentSheet on " + os.path.basename(path))


def binary_stl(path, tris, declared=None, cut=None):
    data = bytearray(b"LigamentModeling catalogue".ljust(80, b" "))
    data += struct.pack("<I", len(tris) if declared is None else declared)
    for t in tris:
        data += struct.pack("<12fH", 0, 0, 1, *t[0], *t[1], *t[2], 0)
    if cut:
        data = data[:cut]
    with open(path, "wb") as f:
        f.write(bytes(data))


def demo_triangles():
    d = demo_bone()
    p = lt().points_of(d)
    return [tuple(map(tuple, p[t])) for t in lt().triangles_of(d)]


@case("error", r"landmark CBP_R is [0-9.]+ mm from BoneA")
def stl_truncated(tmp):
    # VTK's STL reader reads a truncated binary STL silently (the triangles before the cut;
    # a VTK limitation, docs/Robustness.md): here the cut removes the attachment region, and
    # LigamentSheet refuses the landmarks that are no longer on the bone.
    p = os.path.join(tmp, "bone.stl")
    tris = demo_triangles()
    binary_stl(p, tris, cut=84 + 50 * (len(tris) // 2) + 17)
    return bone_file_sheet(p)


@case("known-crash", r"vtkPLY::ascii_get_element")
def ply_truncated(tmp):
    # A known third-party crash: VTK 9.1's vtkPLY aborts (SIGABRT in ascii_get_element) on an
    # ASCII PLY file that ends inside its vertex list (docs/Robustness.md). The case checks
    # that the crash stays what it is, isolated in its worker; when VTK is fixed it fails
    # here, and becomes an "error" case.
    d = demo_bone()
    n, m = d.GetNumberOfPoints(), d.GetNumberOfCells()
    lines = ["ply", "format ascii 1.0", "element vertex %d" % n, "property float x",
             "property float y", "property float z", "element face %d" % m,
             "property list uchar int vertex_indices", "end_header"]
    lines += ["%g %g %g" % d.GetPoint(i) for i in range(n // 2)]   # cut in the vertices
    p = os.path.join(tmp, "bone.ply")
    with open(p, "w") as f:
        f.write("\n".join(lines) + "\n")
    return bone_file_sheet(p)


def bone_file(tmp, name, content):
    """The bone mesh file `name` holding `content` (see write_file) as the sheet's BoneA."""
    return bone_file_sheet(write_file(tmp, name, content))


def first_half(path):
    with open(path, "rb") as f:
        data = f.read()
    return data[: len(data) // 2]


table_cases(bone_file, [   # (name, pattern, file name, content)
    ("stl_garbage", r"(STL|stl|BoneA).*", "bone.stl", garbage(3000, 1)),
    ("stl_empty_file", r"(STL|stl|BoneA|empty)", "bone.stl", b""),
    ("ply_garbage", r"(PLY|ply|BoneA)", "bone.ply",
     b"ply\nformat binary_little_endian 1.0\n" + garbage(2000, 2)),
    ("vtp_truncated", r"(XML|vtp|parse|BoneA|premature|read)", "bone.vtp",
     lambda: first_half(DEMO_A)),
    ("vtp_garbage", r"(XML|vtp|parse|BoneA)", "bone.vtp",
     b"<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\">" + garbage(1500, 3)),
    ("vtp_empty_file", r"(File not readable|No reader found).*bone.vtp", "bone.vtp", b""),
])


def landmark_file(tmp, name, text):
    return run(simple().LandmarkReader(FileName=write_file(tmp, name, text)), "LandmarkReader")


table_cases(landmark_file, [   # (name, pattern, file name, content)
    ("landmarks_mrk_json_syntax_error", r"lm\.mrk\.json.*(line|column|syntax|JSON)",
     "lm.mrk.json", '{"markups": [{"controlPoints": [{"label": "A", '),
    ("landmarks_mrk_json_missing_position", r"lm\.mrk\.json.*position",
     "lm.mrk.json", json.dumps(
         {"markups": [{"coordinateSystem": "LPS", "controlPoints": [{"label": "A"}]}]})),
    ("landmarks_fcsv_non_numeric", r"lm\.fcsv.*(line 4|number|numeric)",
     "lm.fcsv", "# Markups fiducial file version = 4.11\n"
                "# CoordinateSystem = LPS\n"
                "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,"
                "associatedNodeID\n1,abc,2,3,0,0,0,1,1,1,0,A,,\n"),
    ("landmarks_scalismo_not_a_list", r"lm\.json.*(list|array|entry|id)",
     "lm.json", '{"id": "A", "coordinates": [1, 2, 3]}'),
    ("landmarks_pp_bad_xml", r"lm\.pp.*(XML|line|parse|mismatched|not well-formed)",
     "lm.pp", "<PickedPoints><point x=\"1\" y=\"2\" z=\"3\" name=\"A\"></PickedPoints>"),
    ("landmarks_csv_wrong_header", r"lm\.csv.*header",
     "lm.csv", "name;x;y;z\nA;1;2;3\n"),
    ("landmarks_csv_duplicate_label", r"lm\.csv.*'A'.*more than once",
     "lm.csv", "label,x,y,z\nA,1,2,3\nB,4,5,6\nA,7,8,9\n"),
    ("landmarks_csv_nan_coordinate", r"lm\.csv.*(NaN|finite|number)",
     "lm.csv", "label,x,y,z\nA,nan,2,3\n"),
    ("landmarks_empty_file", r"lm\.csv.*(empty|no landmarks)",
     "lm.csv", ""),
    ("landmarks_csv_header_only", r"lm\.csv.*(header|no landmarks|empty)",
     "lm.csv", "label,x,y,z\n"),
])


@case("error", r"(not found|No such file|does not exist|missing)")
def landmarks_missing_file(tmp):
    return run(simple().LandmarkReader(FileName=os.path.join(tmp, "none.csv")),
               "LandmarkReader")


def model_file(tmp, name, content):
    return run(simple().ShapeModelReader(FileName=write_file(tmp, name, content)),
               "ShapeModelReader")


def valid_model_bytes(tmp):
    import numpy as np
    from shape_model_testing import save_model
    p = os.path.join(tmp, "valid.h5")
    pts, tris = lt().cylinder(0.0, 5.0, 60.0, 12, 6)
    n = len(pts)
    basis = np.zeros((3 * n, 2))
    basis[0, 0] = basis[4, 1] = 1.0
    save_model(p, pts, tris, basis, np.array([4.0, 1.0]))
    data = open(p, "rb").read()
    os.remove(p)
    return data


@case("error", r"model.h5.*(truncated|incomplete|corrupt)")
def model_h5_truncated(tmp):
    data = valid_model_bytes(tmp)
    return model_file(tmp, "model.h5", data[: len(data) * 2 // 3])


@case("error", r"model.h5.*(not an HDF5|corrupt|truncated)")
def model_h5_header_only(tmp):
    data = valid_model_bytes(tmp)
    return model_file(tmp, "model.h5", data[:600])


@case("error", r"model.h5.*not an HDF5")
def model_h5_garbage(tmp):
    return model_file(tmp, "model.h5", garbage(4096, 4))


@case("error", r"model.h5.*(not an HDF5|empty)")
def model_h5_empty_file(tmp):
    return model_file(tmp, "model.h5", b"")


@case("error", r"model.h5.*(corrupt|cannot read|truncated|checksum|incomplete|is missing|not a)")
def model_h5_flipped_bytes(tmp):
    data = bytearray(valid_model_bytes(tmp))
    # corrupt the second half (the raw data and later object headers), keep the superblock
    for i in range(len(data) // 2, len(data), 7):
        data[i] ^= 0x5A
    return model_file(tmp, "model.h5", bytes(data))


# ----------------------------------------------------------------------------------------
# writers: unwritable folders and zero-size outputs (nothing may be left behind)

def out_dir(tmp):
    d = os.path.join(tmp, "out")
    os.makedirs(d, exist_ok=True)
    return d


def no_folder(tmp):
    """A path whose folder cannot be written: its parent is a regular file (root ignores
    permission bits, so a read-only folder would not be refused for root)."""
    f = os.path.join(out_dir(tmp), "not_a_folder")
    open(f, "w").close()
    return f


def write_with(name, proxy, path, **props):
    """Writes with the named writer (FEBio and Abaqus through CreateWriter, which picks them
    by the extension; the others by name: .csv and .h5 have other ParaView writers too)."""
    from paraview import servermanager as sm
    if name in ("FEBioWriter", "AbaqusWriter"):
        writer = simple().CreateWriter(path, proxy, **props)
        assert writer.GetXMLName() == name, writer.GetXMLName()
    else:
        writer = getattr(sm.writers, name)(FileName=path, Input=proxy, **props)
    try:
        import ligament_modeling as lm
        lm.update(writer, name)
    finally:
        simple().Delete(writer)
    return None, []


def unwritable_folder_case(tmp, writer, make_input, filename):
    """`writer` asked to write `filename` into a folder that cannot be created (no_folder)."""
    no_folder(tmp)
    return write_with(writer, make_input(), os.path.join(tmp, "out", "not_a_folder", filename))


def empty_mesh_case(tmp, writer, filename):
    from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
    return write_with(writer, lt().producer(vtkUnstructuredGrid()),
                      os.path.join(out_dir(tmp), filename))


table_cases(unwritable_folder_case, [   # (name, pattern, writer, its input, file name)
    ("febio_writer_unwritable_folder", r"(folder|directory).*(does not exist|cannot write|create)",
     "FEBioWriter", tets_proxy, "m.feb"),
    ("abaqus_writer_unwritable_folder", r"(folder|directory).*(does not exist|cannot write|create)",
     "AbaqusWriter", tets_proxy, "m.inp"),
])
table_cases(empty_mesh_case, [   # (name, pattern, writer, file name)
    ("febio_writer_empty_mesh", r"empty", "FEBioWriter", "m.feb"),
    ("abaqus_writer_empty_mesh", r"empty", "AbaqusWriter", "m.inp"),
])


def unlabelled_tets(labels=None):
    """Tets of an extruded 10 x 5 mm plate: without a BoneContact array, or with the
    Calculator expression `labels` as BoneContact."""
    s = simple()
    plate = s.Triangulate(Input=s.Plane(Origin=[0, 0, 0], Point1=[10, 0, 0], Point2=[0, 5, 0],
                                        XResolution=5, YResolution=3))
    if labels:
        plate = s.Calculator(Input=plate, ResultArrayName="BoneContact", ResultArrayType="Int",
                             Function=labels)
    return s.TetrahedralizeLigament(Input=s.ExtrudeLigament(Input=plate, Thickness=1.0))


@case("error", r"no point array 'BoneContact'.*set FEModel to Mesh")
def febio_static_model_without_contact_labels(tmp):
    return write_with("FEBioWriter", unlabelled_tets(), os.path.join(out_dir(tmp), "m.feb"),
                      FEModel=1)


@case("error", r"no nodes in contact with bone B.*export the mesh only")
def abaqus_static_model_with_one_contact_set(tmp):
    return write_with("AbaqusWriter", unlabelled_tets("(coordsX < 0.001)"),
                      os.path.join(out_dir(tmp), "m.inp"), FEModel=1)


def static_model_case(tmp, writer, props):
    """The good ligament's tets written as a static FE model (FEModel 1) with `props`."""
    ext = {"FEBioWriter": "feb", "AbaqusWriter": "inp"}[writer]
    return write_with(writer, tets_proxy(), os.path.join(out_dir(tmp), "m." + ext), FEModel=1,
                      **props)


table_cases(static_model_case, [   # (name, pattern, writer, material properties)
    ("abaqus_static_model_fibres_softer_than_matrix",
     r"FiberModulus .* must exceed TransverseModulus", "AbaqusWriter", dict(FiberModulus=5.0)),
    ("febio_static_model_transverse_poisson_ratio_one",
     r"TransversePoissonRatio is 1; it must lie in \(-1, 1\)", "FEBioWriter",
     dict(TransversePoissonRatio=1.0)),
    ("abaqus_static_model_transverse_poisson_ratio_minus_one",
     r"TransversePoissonRatio is -1; it must lie in \(-1, 1\)", "AbaqusWriter",
     dict(TransversePoissonRatio=-1.0)),
    ("febio_static_model_negative_bulk_modulus",
     r"BulkModulus is -5 MPa; give 0 \(50 x the matrix shear modulus\) or a positive value",
     "FEBioWriter", dict(BulkModulus=-5.0)),
    ("febio_static_model_nan_bulk_modulus", r"BulkModulus is not a number; set a finite value",
     "FEBioWriter", dict(BulkModulus=float("nan"))),
    ("abaqus_static_model_zero_strain", r"Strain is 0; give a fibre strain", "AbaqusWriter",
     dict(Strain=0.0)),
])


def model_proxy():
    import numpy as np
    from shape_model_testing import model_polydata
    pts, tris = lt().cylinder(0.0, 5.0, 60.0, 12, 6)
    n = len(pts)
    basis = np.zeros((3 * n, 1))
    basis[0, 0] = 1.0
    return lt().producer(model_polydata(pts, tris, basis, np.array([4.0])))


table_cases(unwritable_folder_case, [
    ("shape_model_writer_unwritable_folder",
     r"(folder|directory|cannot (create|write|open)|No such file)", "ShapeModelWriter",
     model_proxy, "m.h5"),
    ("landmark_writer_unwritable_folder",
     r"(folder|directory|cannot (create|write|open)|No such file)", "LandmarkWriter",
     lambda: lt().producer(demo_landmarks()), "lm.csv"),
])


@case("error", r"(Mode0|mode|Variance|empty)")
def shape_model_writer_no_modes(tmp):
    return write_with("ShapeModelWriter", lt().producer(demo_bone()),
                      os.path.join(out_dir(tmp), "m.h5"))


@case("error", r"(no landmarks|empty|at least one)")
def landmark_writer_no_points(tmp):
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    from vtkmodules.vtkCommonCore import vtkStringArray
    d = vtkPolyData()
    a = vtkStringArray()
    a.SetName("Label")
    d.GetPointData().AddArray(a)
    return write_with("LandmarkWriter", lt().producer(d), os.path.join(out_dir(tmp), "lm.csv"))


# ----------------------------------------------------------------------------------------
# the command line: pvbatch Python/ligament_single_subject.py (exit status, message, no output files)

def cli_case(pattern, status=2):
    def register(fn):
        CASES.append((fn.__name__, "cli", fn, ("exit", status), pattern))
        return fn
    return register


def cli_bone(tmp, fn):
    """A modified demo BoneA written to tmp/bone.vtp (needs VTK: made in the parent, which
    runs under pvpython)."""
    p = os.path.join(tmp, "bone.vtp")
    lt().write_vtp(with_points(demo_bone(), fn), p)
    return ["--bone-a", p, "--ligaments", "CB"]


@cli_case(r"BoneA.*not found")
def cli_bone_missing_file(tmp):
    return ["--bone-a", os.path.join(tmp, "none.vtp")]




@cli_case(r"BoneA.*(NaN|finite)")
def cli_bone_nan(tmp):
    return cli_bone(tmp, with_value(10, float("nan")))


@cli_case(r"BoneA.*(metre|centimetre).*scale")
def cli_bone_metre_scaled(tmp):
    return cli_bone(tmp, lambda p: p / 1000.0)


def demo_csv_without(label):
    with open(DEMO_CSV) as f:
        lines = [l for l in f.read().splitlines() if not l.startswith(label + ",")]
    return "\n".join(lines) + "\n"


table_cases(lambda tmp, option, name, content: [option, write_file(tmp, name, content)], [
    # (name, pattern, the option, its file's name and content)
    ("cli_bone_garbage_vtp", r"BoneA \(radius\).*(XML|parse).*complete .*\.vtp", "--bone-a",
     "bone.vtp", b"<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\">" + garbage(800, 5)),
    ("cli_landmarks_bad_json", r"lm\.mrk\.json.*(line|column|syntax)", "--landmarks",
     "lm.mrk.json", '{"markups": ['),
    ("cli_landmarks_missing_label", r"lacks the landmarks.*CBP_R", "--landmarks", "lm.csv",
     lambda: demo_csv_without("CBP_R")),
    ("cli_definition_bad_json", r"def\.json: not valid JSON \(line 1, column", "--definition",
     "def.json", '{"ligaments": [}'),
], expected=("exit", 2), kind="cli")


@cli_case(r"--ligaments: unknown XYZ")
def cli_unknown_ligament(tmp):
    return ["--ligaments", "XYZ"]


@cli_case(r"(invalid float|labelling-error)")
def cli_bad_argument(tmp):
    return ["--labelling-error", "abc"]


@cli_case(r"(cannot create the output folder|not a directory|exists)")
def cli_output_under_a_file(tmp):
    f = os.path.join(tmp, "out", "file")
    os.makedirs(os.path.dirname(f), exist_ok=True)
    open(f, "w").close()
    return {"output": os.path.join(f, "sub")}


# ----------------------------------------------------------------------------------------
# harness

def leftover_files(folder, keep=()):
    """Files under folder (recursively), except `keep` (the inputs the case made itself)."""
    out = []
    for dirpath, _, files in os.walk(folder):
        for name in files:
            p = os.path.join(dirpath, name)
            if p not in keep:
                out.append(os.path.relpath(p, folder))
    return out


def judge(expected, pattern, outcome, message, warnings):
    """'' when the outcome is what the case expects, else why not."""
    if expected == "known-crash":
        return "expected the known third-party crash /%s/, got %s: %s" % (pattern, outcome,
                                                                        message)
    if expected == "error":
        if outcome != "error":
            return "expected an error, the step succeeded"
        if not re.search(pattern, message, re.I | re.S):
            return "error message does not match /%s/: %s" % (pattern, message)
        return ""
    if outcome != "ok":
        return "expected success with a warning, got the error: %s" % message
    text = " | ".join(warnings)
    if not re.search(pattern, text, re.I | re.S):
        return "expected a warning matching /%s/, got: %s" % (pattern, text or "no warning")
    return ""


def worker(names):
    """Runs filter cases in this process; one line per case on stdout."""
    sys.path.insert(0, HERE)
    import ligament_testing
    ligament_testing.setup()
    import ligament_modeling as lm
    table = {c[0]: c for c in CASES}
    for name in names:
        _, _, fn, expected, pattern = table[name]
        tmp = tempfile.mkdtemp(prefix="catalogue_%s_" % name)
        before = set(os.path.join(dp, f) for dp, _, fs in os.walk(tmp) for f in fs)
        print("@@START %s" % name, flush=True)
        warnings, outcome, message = [], "ok", ""
        try:
            _, warnings = fn(tmp)
        except lm.LigamentError as e:
            outcome, message = "error", str(e)
        except Exception as e:  # noqa: BLE001 - a Python exception is a finding too
            import traceback
            outcome, message = "exception", "%s: %s\n%s" % (type(e).__name__, e,
                                                           traceback.format_exc())
        out = os.path.join(tmp, "out")
        left = leftover_files(out, keep=before) if os.path.isdir(out) else []
        left = [f for f in left if f != "not_a_folder"]
        why = judge(expected, pattern, outcome, message, warnings)
        if outcome == "exception":
            why = "raised a Python exception instead of a LigamentError: " + message
        if not why and left:
            why = "partial output left behind: %s" % ", ".join(left)
        shutil.rmtree(tmp, ignore_errors=True)
        print("@@RESULT %s" % json.dumps({"name": name, "failure": why,
                                          "message": message or " | ".join(warnings)}),
              flush=True)


def run_workers(names, pvpython):
    """Run the filter cases in worker processes; restart after a crash or hang."""
    results = {}
    pending = list(names)
    while pending:
        env = dict(os.environ)
        proc = subprocess.Popen([pvpython, "--force-offscreen-rendering", os.path.abspath(__file__),
                                 "--worker"] + pending, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, env=env, text=True, bufsize=1)
        current, deadline, tail = None, time.time() + CASE_TIMEOUT, []
        while True:
            ready, _, _ = select.select([proc.stdout], [], [], 1.0)
            if ready:
                line = proc.stdout.readline()
                if not line:
                    break
                if line.startswith("@@START "):
                    current, deadline, tail = line.split()[1], time.time() + CASE_TIMEOUT, []
                elif line.startswith("@@RESULT "):
                    r = json.loads(line[len("@@RESULT "):])
                    results[r["name"]] = (r["failure"], r["message"])
                    pending.remove(r["name"])
                    current = None
                else:
                    tail = (tail + [line.rstrip()])[-40:]
            if time.time() > deadline:
                proc.kill()
                results[current or pending[0]] = (
                    "hang: no result within %.0f s" % CASE_TIMEOUT, "\n".join(tail))
                pending.remove(current or pending[0])
                break
        rc = proc.wait()
        if current is not None and current in pending:   # the worker died inside a case
            results[current] = ("crash: the worker process died (exit status %d) in this case"
                                % rc, "\n".join(tail))
            pending.remove(current)
        elif rc != 0 and pending and current is None and not ready:
            results[pending[0]] = ("crash: the worker died before the case (exit %d)" % rc,
                                   "\n".join(tail))
            pending.pop(0)
    return results


def run_cli(name, fn, status, pattern, pvbatch):
    tmp = tempfile.mkdtemp(prefix="catalogue_%s_" % name)
    try:
        args = fn(tmp)
        output = os.path.join(tmp, "out")
        if isinstance(args, dict):
            output, args = args["output"], []
        inputs = set(os.path.join(dp, f) for dp, _, fs in os.walk(tmp) for f in fs)
        cmd = [pvbatch, os.path.join(ROOT, "Python", "ligament_single_subject.py"), "--output", output,
               "--labelling-error", "0"] + args
        try:
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               timeout=CASE_TIMEOUT)
        except subprocess.TimeoutExpired:
            return "hang: no exit within %.0f s" % CASE_TIMEOUT, ""
        message = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ""
        if p.returncode < 0:
            return "crash: killed by signal %d" % -p.returncode, p.stderr[-2000:]
        if p.returncode != status:
            return ("exit status %d, expected %d" % (p.returncode, status),
                    (p.stdout + p.stderr)[-2000:])
        if not re.search(pattern, p.stderr, re.I | re.S):
            return "stderr does not match /%s/" % pattern, p.stderr[-2000:]
        left = [f for f in leftover_files(tmp, keep=inputs)]
        if left:
            return "partial output left behind: %s" % ", ".join(left), message
        return "", message
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def main():
    if "--worker" in sys.argv:
        worker(sys.argv[sys.argv.index("--worker") + 1:])
        return
    only = sys.argv[sys.argv.index("--case") + 1].split(",") if "--case" in sys.argv else None
    sys.path.insert(0, HERE)   # the parent makes the command-line cases' inputs with VTK
    pvpython = shutil.which("pvpython") or "pvpython"
    pvbatch = shutil.which("pvbatch") or "pvbatch"
    cases = [c for c in CASES if only is None or c[0] in only]
    names = [c[0] for c in cases]
    if len(set(names)) != len(names):
        raise SystemExit("duplicate case names")
    t0 = time.time()
    # the command-line cases (one pvbatch each) in a thread beside the filter workers
    import threading
    cli_results = {}

    def cli_all():
        for name, kind, fn, expected, pattern in cases:
            if kind == "cli":
                cli_results[name] = run_cli(name, fn, expected[1], pattern, pvbatch)

    cli_thread = threading.Thread(target=cli_all)
    cli_thread.start()
    results = run_workers([c[0] for c in cases if c[1] == "filter"], pvpython)
    cli_thread.join()
    results.update(cli_results)
    failed, known = 0, 0
    for name, kind, _, expected, pattern in cases:
        why, message = results.get(name, ("not run", ""))
        if expected == "known-crash" and why.startswith("crash:") and re.search(pattern,
                                                                                  message):
            known += 1
            print("ok   %-44s known third-party crash, isolated: %s" % (name, pattern))
            continue
        first = (message or "").strip().splitlines()
        first = first[0] if first else ""
        if why:
            failed += 1
            print("FAIL %-44s %s\n     %s" % (name, why, (message or "")[-1500:].replace("\n",
                                                                                         "\n     ")))
        else:
            print("ok   %-44s %s" % (name, first[:150]))
    print("bad-input catalogue: %d cases, %d passed (%d of them known third-party crashes, "
          "isolated; %.0f s)" % (len(cases), len(cases) - failed, known, time.time() - t0))
    if failed:
        print("FAILED: %d catalogue cases" % failed)
        sys.exit(1)
    print("PASSED")


if __name__ == "__main__":
    main()
