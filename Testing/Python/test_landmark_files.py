"""Landmark files in ParaView: OpenDataFile on each format (Slicer .mrk.json / .fcsv, Scalismo
.json, MeshLab .pp, CSV) gives the Label array and the positions; SaveData / LandmarkWriter
round trips; ligament_modeling.landmarks (now glue over those proxies) agrees with the
plugin's C++ reader and writer (each reads what the other wrote, bit for bit); errors raise LigamentError.

Run by CTest under pvpython (LIGAMENT_PLUGIN, PYTHONPATH set)."""

import os
import tempfile

import ligament_testing as lt

simple = lt.setup()
import ligament_modeling as lm  # noqa: E402
from ligament_modeling import landmarks as lmio  # noqa: E402

check = lt.SoftChecks()


def labelled(data):
    """{label: (x, y, z)} of a reader output, in point order."""
    arr = data.GetPointData().GetAbstractArray("Label")
    if arr is None or arr.GetClassName() != "vtkStringArray":
        return None
    return {arr.GetValue(i): tuple(data.GetPoint(i)) for i in range(data.GetNumberOfPoints())}


def open_plugin(path):
    """OpenDataFile; for .csv ParaView's own CSVReader comes first (a table), so
    LandmarkReader is created by name there."""
    if path.lower().endswith(".csv"):
        reader = simple.LandmarkReader(FileName=path)
    else:
        reader = simple.OpenDataFile(path)
    check(reader is not None and reader.GetXMLName() == "LandmarkReader",
          "%s opens with LandmarkReader (got %s)" % (
              os.path.basename(path), reader.GetXMLName() if reader else None))
    if reader is None:
        return None, None
    data = lm.fetch(reader, "reading " + path)
    return reader, data


def save_plugin(path, proxy):
    """LandmarkWriter through SaveData where ParaView's factory picks it, else directly."""
    from paraview import servermanager as sm
    writer = sm.writers.LandmarkWriter(FileName=path, Input=proxy)
    writer.UpdatePipeline()
    del writer


tmp = tempfile.mkdtemp(prefix="landmark_files_")
LANDMARKS = {
    "CBP_R": (12.5, -3.25, 100.0),
    "CBD_R": (1.0 / 3.0, 2.0 / 3.0, -0.1),
    "with space": (1e-7, -123456.78901234567, 0.30000000000000004),
    "comma, \"quoted\" & <xml>": (-0.0, 5e-300, 1.7976931348623157e308),
    "Ulna_1": (1.0000000000000002, 9.999999999999998, -7.0),
}
# double points (lt.landmarks uses vtkPoints' float32 default)
from vtkmodules.vtkCommonCore import vtkPoints  # noqa: E402
pts = vtkPoints()
pts.SetDataTypeToDouble()
for xyz in LANDMARKS.values():
    pts.InsertNextPoint(*xyz)
exact_pd = lt.landmarks(LANDMARKS)
exact_pd.SetPoints(pts)
exact_src = lt.producer(exact_pd)

# 1. known files written by hand, as Slicer, MeshLab and Scalismo write them
KNOWN = {
    "slicer.mrk.json": """{"@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#",
"markups": [{"type": "Fiducial", "coordinateSystem": "RAS", "coordinateUnits": "mm",
  "controlPoints": [
    {"id": "1", "label": "F-1", "description": "", "associatedNodeID": "", "position": [10.5, -20.25, 30.0],
     "orientation": [-1.0, -0.0, -0.0, -0.0, -1.0, -0.0, 0.0, 0.0, 1.0], "selected": true,
     "locked": false, "visibility": true, "positionStatus": "defined"},
    {"id": "2", "label": "F-2", "position": [-1.0, 2.0, 3.0], "positionStatus": "defined"}]}]}
""",
    "slicer.fcsv": "# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n"
                   "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n"
                   "vtkMRMLMarkupsFiducialNode_0,-10.5,20.25,30,0,0,0,1,1,1,0,F-1,,\n"
                   "vtkMRMLMarkupsFiducialNode_1,1,-2,3,0,0,0,1,1,1,0,F-2,,\n",
    "scalismo.json": '[ {\n  "coordinates" : [ -10.5, 20.25, 30.0 ],\n  "id" : "F-1"\n}, {\n'
                     '  "coordinates" : [ 1.0, -2.0, 3.0 ],\n  "id" : "F-2"\n} ]\n',
    "meshlab.pp": '<!DOCTYPE PickedPoints>\n<PickedPoints>\n <DocumentData>\n'
                  '  <DateTime time="10:00:00" date="2024-01-01"/>\n  <User name="u"/>\n'
                  '  <DataFileName name="radius.ply"/>\n  <templateName name=""/>\n'
                  ' </DocumentData>\n <point x="-10.5" y="20.25" z="30" active="1" name="F-1"/>\n'
                  ' <point x="1" y="-2" z="3" active="1" name="F-2"/>\n'
                  ' <point x="9" y="9" z="9" active="0" name="off"/>\n</PickedPoints>\n',
    "plain.csv": "label,x,y,z\nF-1,-10.5,20.25,30\nF-2,1,-2,3\n",
}
KNOWN_VALUES = {"F-1": (-10.5, 20.25, 30.0), "F-2": (1.0, -2.0, 3.0)}  # LPS
for name, text in KNOWN.items():
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write(text)
    reader, data = open_plugin(path)
    if data is None:
        continue
    got = labelled(data)
    check(got == KNOWN_VALUES, "%s: plugin reads Label and positions %s" % (name, got))
    check(data.GetNumberOfVerts() == 2, "%s: one vertex cell per landmark" % name)
    check(lmio.read_landmarks(path) == KNOWN_VALUES, "%s: Python reader agrees" % name)
    simple.Delete(reader)

# .json and .csv files that are not landmarks are not claimed by the LandmarkReader
other_json = os.path.join(tmp, "definition.json")
with open(other_json, "w") as f:
    f.write('{"ligaments": []}')
other_csv = os.path.join(tmp, "table.csv")
with open(other_csv, "w") as f:
    f.write("a,b\n1,2\n")
from paraview import servermanager as sm  # noqa: E402
factory = sm.vtkSMProxyManager.GetProxyManager().GetReaderFactory()
for path in (other_json, other_csv):
    ok = factory.CanReadFile(path, sm.ActiveConnection.Session)
    check(not ok or factory.GetReaderName() != "LandmarkReader",
          "%s is not claimed by LandmarkReader" % os.path.basename(path))

# 2. SaveData round trips and cross-reads, every format
for ext in lmio.FORMATS:
    c_path = os.path.join(tmp, "cpp." + ext)
    py_path = os.path.join(tmp, "py." + ext)
    if ext in ("mrk.json", "fcsv", "pp", "json"):
        simple.SaveData(c_path, exact_src)          # the writer factory picks LandmarkWriter
    else:
        save_plugin(c_path, exact_src)              # .csv: ParaView's own CSV writer has it
    check(os.path.isfile(c_path), "%s written by the plugin" % ext)
    reader, data = open_plugin(c_path)
    if data is not None:
        check(labelled(data) == LANDMARKS, "%s: plugin write -> plugin read identical" % ext)
        simple.Delete(reader)
    check(lmio.read_landmarks(c_path) == LANDMARKS, "%s: plugin write -> Python read identical"
          % ext)
    lmio.write_landmarks(py_path, LANDMARKS)
    check(lmio.read_landmarks(py_path) == LANDMARKS, "%s: Python write -> Python read" % ext)
    reader, data = open_plugin(py_path)
    if data is not None:
        check(labelled(data) == LANDMARKS, "%s: Python write -> plugin read identical" % ext)
        simple.Delete(reader)
    check(not [n for n in os.listdir(tmp) if ".tmp-" in n], "%s: no temporary files left" % ext)

# labels missing: L0, L1, ...
from vtkmodules.vtkCommonDataModel import vtkPolyData  # noqa: E402
nolabel = vtkPolyData()
nolabel.SetPoints(pts)
save_plugin(os.path.join(tmp, "nolabel.csv"), lt.producer(nolabel))
check(list(lmio.read_landmarks(os.path.join(tmp, "nolabel.csv"))) == ["L0", "L1", "L2", "L3",
                                                                        "L4"],
      "no Label array: labels L0..L4")

# 3. errors raise LigamentError (plugin) and LandmarkError (Python)
BAD = {
    "trunc.mrk.json": '{"markups": [{"controlPoints": [{"label": "A", "position": [1, 2',
    "nan.csv": "label,x,y,z\nA,nan,2,3\n",
    "word.csv": "label,x,y,z\nA,1,two,3\n",
    "dup.fcsv": "# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n"
                "1,1,2,3,0,0,0,1,1,1,0,A,,\n2,1,2,3,0,0,0,1,1,1,0,A,,\n",
    "trunc.pp": '<PickedPoints>\n <point x="1" y="2" z="3" name="A"/>\n',
    "nan.json": '[{"id": "A", "coordinates": [NaN, 2, 3]}]',
    "empty.csv": "",
}
for name, text in BAD.items():
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write(text)
    reader = simple.LandmarkReader(FileName=path)
    try:
        lm.fetch(reader, "reading " + path)
        check(False, "%s: plugin raises LigamentError" % name)
    except lm.LigamentError as e:
        check(path in str(e), "%s: plugin raises LigamentError naming the file: %s" % (name, e))
    simple.Delete(reader)
    try:
        lmio.read_landmarks(path)
        check(False, "%s: Python raises LandmarkError" % name)
    except lmio.LandmarkError as e:
        check(isinstance(e, lm.LigamentError) and path in str(e),
              "%s: Python raises LandmarkError naming the file: %s" % (name, e))

dup = lt.landmarks({"A": (1, 2, 3)})
w = sm.writers.LandmarkWriter(FileName=os.path.join(tmp, "out.txt"), Input=lt.producer(dup))
try:
    lm.update(w, "writing out.txt")
    check(False, "wrong extension: LigamentError")
except lm.LigamentError as e:
    check("unknown extension" in str(e), "wrong extension: LigamentError: %s" % e)
try:
    lmio.write_landmarks(os.path.join(tmp, "out.txt"), {"A": (1, 2, 3)})
    check(False, "Python wrong extension raises")
except lmio.LandmarkError as e:
    check("unknown extension" in str(e), "Python wrong extension: %s" % e)
try:
    lmio.write_landmarks(os.path.join(tmp, "n.csv"), {"A": (float("nan"), 2, 3)})
    check(False, "Python refuses NaN")
except lmio.LandmarkError as e:
    check("NaN" in str(e), "Python refuses NaN: %s" % e)

check.finish("all landmark file checks passed")
