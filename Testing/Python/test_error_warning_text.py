"""The ErrorText / WarningText contract (for clients of a remote pvserver, where the VTK
objects are not on the client): every plugin algorithm has the two information-only string
properties, read with proxy.UpdatePropertyInformation(); proxy.GetProperty(name).GetElement(0).
ErrorText is the message of the last failed run ("" after a success), WarningText the
warnings of the last run, one a line ("" if none). The VTK error and warning are still emitted.
"""

import glob
import os
import xml.etree.ElementTree as ET

from vtkmodules.vtkCommonDataModel import vtkCellArray
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

import ligament_modeling as lm
from ligament_testing import check, producer, setup

simple = setup()
DEMO = os.path.join(lm.project_root(), "Data", "demo")
CB = dict(BoneALandmark1="CBP_R", BoneALandmark2="CBD_R",
          BoneBLandmark1="CBP_U", BoneBLandmark2="CBD_U")


def texts(proxy):
    proxy.UpdatePropertyInformation()
    return (proxy.GetProperty("ErrorText").GetElement(0),
            proxy.GetProperty("WarningText").GetElement(0))


def failed_texts(proxy):
    """Updates a proxy that must fail; its (ErrorText, WarningText)."""
    try:
        proxy.UpdatePipeline()
    except Exception as e:  # pvpython may raise the VTK error
        print("raised:", e)
    return texts(proxy)


def read_vtp(name):
    r = vtkXMLPolyDataReader()
    r.SetFileName(os.path.join(DEMO, name))
    r.Update()
    return r.GetOutput()


# Every proxy XML declares both properties, with the getters of the common bases.
for path in sorted(glob.glob(os.path.join(lm.project_root(), "ServerManager", "*.xml"))):
    for proxy in ET.parse(path).getroot().iter():
        if proxy.tag not in ("SourceProxy", "WriterProxy", "PSWriterProxy"):
            continue
        props = {p.get("name"): p for p in proxy.iter("StringVectorProperty")}
        names = {p.get("name") for p in proxy.iter("Property")}  # exposed from a sub-proxy
        for name, getter in (("ErrorText", "GetErrorText"), ("WarningText", "GetWarningText")):
            if name in props:
                check(props[name].get("command") == getter and
                      props[name].get("information_only") == "1",
                      "%s: %s is information-only, command %s" % (path, name, getter))
            else:
                check(name in names, "%s: %s has %s" % (path, proxy.get("name"), name))

bone_a, bone_b = read_vtp("demo01_radius.vtp"), read_vtp("demo01_ulna.vtp")
landmarks = producer(read_vtp("demo01_landmarks.vtp"))

# 1. An error: a landmark label the Landmarks input does not have.
sheet = simple.LigamentSheet(BoneA=producer(bone_a), BoneB=producer(bone_b), Landmarks=landmarks,
                             LigamentName="CB", **dict(CB, BoneALandmark1="NoSuchLabel"))
error, warning = failed_texts(sheet)
print("ErrorText:", error)
check("NoSuchLabel" in error and "BoneALandmark1" in error and "LigamentSheet" in error,
      "ErrorText names the property and the label: %r" % error)
check(warning == "", "no WarningText after an error: %r" % warning)

# 2. Fixed: ErrorText is cleared by the successful run.
sheet.BoneALandmark1 = "CBP_R"
sheet.UpdatePipeline()
error, warning = texts(sheet)
check(error == "", "ErrorText empty after a success: %r" % error)
check(warning == "", "a clean run has no warnings: %r" % warning)

# 3. A warning: bone A with every triangle twice (repaired, reported).
doubled = vtkCellArray()
doubled.DeepCopy(bone_a.GetPolys())
doubled.Append(bone_a.GetPolys())
bone_a.SetPolys(doubled)
warned = simple.LigamentSheet(BoneA=producer(bone_a), BoneB=producer(bone_b), Landmarks=landmarks,
                              LigamentName="CB", **CB)
warned.UpdatePipeline()
error, warning = texts(warned)
print("WarningText:", warning)
check(error == "", "the run with warnings succeeded: %r" % error)
check(warning != "" and ("duplicate" in warning or "non-manifold" in warning),
      "WarningText has the bone's warning: %r" % warning)
check(all(line.strip() for line in warning.split("\n")), "one warning a line")

# 4. A reader and a writer have them too.
reader = simple.LigamentDefinitionReader(FileName=os.path.join(DEMO, "missing.json"))
error, _ = failed_texts(reader)
check("missing.json" in error, "reader ErrorText names the file: %r" % error)
lw = simple.servermanager.writers.LandmarkWriter(Input=landmarks, FileName="landmarks.txt")
error, _ = failed_texts(lw)
check("unknown extension" in error, "writer ErrorText: %r" % error)
print("ErrorText / WarningText: OK")
