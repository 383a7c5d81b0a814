"""The filters' panels: every filter is in the Filters > Ligament Modeling menu with a
documentation paragraph (long and short help), property groups and documented properties;
the landmark-label properties of Ligament Sheet offer the labels of the landmark input
(their StringListDomain, fed by the information property LandmarkLabels) and follow a new
landmark input; IOM Ligaments offers the definition's ligaments; long filters emit
ProgressEvent with intermediate values (the GUI's progress bar)."""

import glob
import os
import xml.etree.ElementTree as ET

import ligament_testing as lt
import ligament_modeling as lm

simple = lt.setup()
check = lt.check
DEMO = os.path.join(lm.project_root(), "Data", "demo")
LABEL_PROPS = ["BoneALandmark1", "BoneALandmark2", "BoneBLandmark1", "BoneBLandmark2",
               "BoneAMidLandmark", "BoneBMidLandmark"]


def check_xml():
    filters = []
    for f in sorted(glob.glob(os.path.join(lm.project_root(), "ServerManager", "*.xml"))):
        for group in ET.parse(f).getroot():
            for proxy in group:
                name = proxy.get("name")
                if group.get("name") != "filters":
                    continue
                filters.append(name)
                doc = proxy.find("Documentation")
                check(doc is not None and doc.get("long_help") and doc.get("short_help")
                      and len((doc.text or "").split()) > 40,
                      "%s: needs long_help, short_help and a documentation paragraph" % name)
                menu = proxy.find("Hints/ShowInMenu")
                check(menu is not None and menu.get("category") == "Ligament Modeling",
                      "%s is not in Filters > Ligament Modeling" % name)
                check(proxy.findall("PropertyGroup"), "%s has no property groups" % name)
                for p in proxy:
                    if p.tag.endswith("Property") and p.get("information_only") != "1":
                        check(p.find("Documentation") is not None,
                              "%s.%s has no documentation" % (name, p.get("name")))
                # The proxy exists in the loaded plugin, and its label is the menu entry.
                check(hasattr(simple, name), "paraview.simple has no %s" % name)
    print("filters in the Ligament Modeling menu: %s" % ", ".join(filters))
    check({"LigamentSheet", "ExtrudeLigament", "TetrahedralizeLigament", "IOMLigaments",
           "TransferLandmarks", "MeshSimilarity"} <= set(filters), "filters missing: %s" % filters)


def labels_of(proxy):
    data = lm.fetch(proxy)
    a = data.GetPointData().GetAbstractArray("Label")
    return [a.GetValue(i) for i in range(a.GetNumberOfValues())]


def domain_strings(proxy, prop):
    d = proxy.GetProperty(prop).SMProperty.FindDomain("vtkSMStringListDomain")
    check(d is not None, "%s has no string-list domain" % prop)
    return [d.GetString(i) for i in range(d.GetNumberOfStrings())]


def check_label_dropdowns():
    read = lambda n: simple.XMLPolyDataReader(FileName=[os.path.join(DEMO, n)])
    radius, ulna, marks = read("demo01_radius.vtp"), read("demo01_ulna.vtp"), read("demo01_landmarks.vtp")
    expected = labels_of(marks)
    sheet = simple.LigamentSheet(BoneA=radius, BoneB=ulna, Landmarks=marks)
    for p in LABEL_PROPS:
        got = domain_strings(sheet, p)
        check(got == expected, "%s offers %s, the landmarks have %s" % (p, got, expected))
    # The XML defaults are the CB / AB labels of the IOM when the landmarks have them.
    check((sheet.BoneALandmark1, sheet.BoneBLandmark2, sheet.BoneAMidLandmark) == ("CBP_R", "CBD_U", "AB_R"),
          "defaults: %s %s %s" % (sheet.BoneALandmark1, sheet.BoneBLandmark2, sheet.BoneAMidLandmark))
    print("label drop-downs: %s" % expected)
    # A new landmark input: after the proxy's information is updated, the choices follow.
    other = lt.producer(lt.landmarks({"P1": (0, 0, 0), "P2": (1, 0, 0), "Q1": (0, 1, 0)}))
    sheet.Landmarks = other
    sheet.UpdatePropertyInformation()
    got = domain_strings(sheet, "BoneALandmark1")
    check(got == ["P1", "P2", "Q1"], "after a new landmark input: %s" % got)
    # The available values through paraview.simple (what the GUI's combo box shows).
    check(list(sheet.GetProperty("BoneBLandmark1").Available) == ["P1", "P2", "Q1"],
          "Available: %s" % list(sheet.GetProperty("BoneBLandmark1").Available))
    simple.Delete(sheet)
    iom = simple.IOMLigaments(Radius=radius, Ulna=ulna, Landmarks=marks)
    from ligament_modeling.definition import load_definition
    check(list(iom.Ligaments.Available) == load_definition().names(),
          "IOM Ligaments offers %s" % list(iom.Ligaments.Available))
    return radius, ulna, marks


def check_progress(radius, ulna, marks):
    sheet = simple.LigamentSheet(BoneA=radius, BoneB=ulna, Landmarks=marks, LigamentName="CB")
    tets = simple.TetrahedralizeLigament(Input=simple.ExtrudeLigament(Input=sheet))
    for proxy, name in ((sheet, "LigamentSheet"), (tets, "TetrahedralizeLigament")):
        algo = proxy.GetClientSideObject()
        seen = []
        tag = algo.AddObserver("ProgressEvent", lambda o, e: seen.append(o.GetProgress()))
        lm.update(proxy)
        algo.RemoveObserver(tag)
        inner = [p for p in seen if 0.0 < p < 1.0]
        check(inner and seen[-1] == 1.0, "%s: progress %s" % (name, seen))
        print("%s: %d progress events, e.g. %s" % (name, len(seen), [round(p, 2) for p in seen[:6]]))


def main():
    check_xml()
    check_progress(*check_label_dropdowns())


lt.run_main(main)
