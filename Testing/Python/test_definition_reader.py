"""LigamentDefinitionReader: the shipped Data/iom_definition.json as a table (one row per
ligament) and field data, compared with the JSON file itself; a bad file is an error naming
the file and the field."""

import json
import math
import os
import tempfile

from paraview import servermanager as sm

import ligament_modeling as lm
from ligament_testing import check, setup

simple = setup()
PATH = os.path.join(lm.project_root(), "Data", "iom_definition.json")
with open(PATH) as f:
    raw = json.load(f)

reader = simple.LigamentDefinitionReader(FileName=PATH)
table = sm.Fetch(reader)
check(table is not None and table.IsA("vtkTable"), "a vtkTable")
rows = table.GetNumberOfRows()
check(rows == len(raw["ligaments"]), "one row per ligament: %d" % rows)


def cell(col, row):
    a = table.GetColumnByName(col)
    check(a is not None, "column %s" % col)
    return a.GetValue(row)


def field(name):
    a = table.GetFieldData().GetAbstractArray(name)
    check(a is not None, "field data %s" % name)
    return a.GetVariantValue(0).ToString() if a.IsA("vtkStringArray") else a.GetTuple1(0)


defaults = raw.get("defaults", {})
modes = {"four_landmarks": 0, "mid_point_width": 1}
roles = ["BoneA1", "BoneA2", "BoneB1", "BoneB2", "BoneAMid", "BoneBMid"]
for i, lig in enumerate(raw["ligaments"]):
    w = "ligament %s" % lig["name"]
    check(cell("Name", i) == lig["name"], w + ": Name")
    check(cell("FullName", i) == lig.get("full_name", lig["name"]), w + ": FullName")
    check(cell("Mode", i) == lig["end_point_mode"], w + ": Mode")
    check(cell("EndPointMode", i) == modes[lig["end_point_mode"]], w + ": EndPointMode")
    check(cell("BoneA", i) == raw["bones"]["BoneA"]["name"], w + ": BoneA")
    check(cell("BoneB", i) == raw["bones"]["BoneB"]["name"], w + ": BoneB")
    check(cell("LandmarkRoles", i) == ",".join(l["role"] for l in lig["landmarks"]),
          w + ": LandmarkRoles %r" % cell("LandmarkRoles", i))
    by_role = {l["role"]: l for l in lig["landmarks"]}
    for role in roles:
        l = by_role.get(role)
        check(cell(role, i) == (l["label"] if l else ""), "%s: %s label" % (w, role))
        pct = cell(role + "Percent", i)
        check((math.isnan(pct) and l is None) or (l is not None and pct == l["percent_of_length"]),
              "%s: %sPercent %r" % (w, role, pct))
        check(cell(role + "Source", i) == (l.get("source", "") if l else ""), "%s: %sSource" % (w, role))
        check(cell(role + "Note", i) == (l.get("note", "") if l else ""), "%s: %sNote" % (w, role))
    width = lig.get("width_mm", float("nan"))
    for col, key in (("WidthA", "bone_a_width_mm"), ("WidthB", "bone_b_width_mm")):
        want = lig.get(key, width)
        got = cell(col, i)
        check((math.isnan(want) and math.isnan(got)) or got == want, "%s: %s %r" % (w, col, got))
    check(cell("Thickness", i) == lig.get("thickness_mm", defaults.get("thickness_mm")), w + ": Thickness")
    check(cell("IntraBoneSamples", i) == lig.get("intra_bone_samples", defaults.get("intra_bone_samples", 10)),
          w + ": IntraBoneSamples")
    check(cell("InterBoneSamples", i) == lig.get("inter_bone_samples", defaults.get("inter_bone_samples", 12)),
          w + ": InterBoneSamples")
    for col, key in (("WidthSource", "width_source"), ("ThicknessSource", "thickness_source"),
                     ("SamplesSource", "samples_source"), ("WidthNote", "width_note"),
                     ("ThicknessNote", "thickness_note"), ("SamplesNote", "samples_note")):
        check(cell(col, i) == lig.get(key, ""), "%s: %s" % (w, col))

check(field("DefinitionName") == raw["name"], "DefinitionName")
check(field("DefinitionPath") == PATH, "DefinitionPath")
check(field("FormatVersion") == raw["format_version"], "FormatVersion")
check(field("Units") == raw.get("units", ""), "Units")
check(field("PercentOfLength") == raw.get("percent_of_length", ""), "PercentOfLength")
for b in ("BoneA", "BoneB"):
    check(field(b + "Name") == raw["bones"][b]["name"], b + "Name")
    check(field(b + "Suffix") == raw["bones"][b].get("suffix", ""), b + "Suffix")
check(field("DefaultIntraBoneSamples") == defaults.get("intra_bone_samples", 10), "DefaultIntraBoneSamples")
check(field("DefaultInterBoneSamples") == defaults.get("inter_bone_samples", 12), "DefaultInterBoneSamples")
check(field("DefaultThickness") == defaults["thickness_mm"], "DefaultThickness")
keys = table.GetFieldData().GetAbstractArray("SourceKeys")
cites = table.GetFieldData().GetAbstractArray("SourceCitations")
dois = table.GetFieldData().GetAbstractArray("SourceDOIs")
check(keys.GetNumberOfValues() == len(raw["sources"]), "one SourceKeys value per source")
for k in range(keys.GetNumberOfValues()):
    src = raw["sources"][keys.GetValue(k)]
    check(cites.GetValue(k) == src["citation"], "citation of %s" % keys.GetValue(k))
    check(dois.GetValue(k) == (src["doi"] or ""), "doi of %s" % keys.GetValue(k))

# definition.py's objects are built from this reader's table: the same values.
from ligament_modeling import definition  # noqa: E402
d = definition.load_definition(PATH)
check([l.name for l in d.ligaments] == [cell("Name", i) for i in range(rows)], "names as definition.py")
for i, l in enumerate(d.ligaments):
    check(l.labels() == [cell(r, i) for r in cell("LandmarkRoles", i).split(",")],
          "%s: labels as definition.py" % l.name)
    check(l.intra_samples == cell("IntraBoneSamples", i) and l.thickness == cell("Thickness", i),
          "%s: samples and thickness as definition.py" % l.name)

# Bad files: an error naming the file and the field, on ErrorText too.
tmp = tempfile.mkdtemp(prefix="definition_reader_")
bad = dict(raw)
bad["ligaments"] = [dict(raw["ligaments"][0], width_source="nowhere")]
for name, content, expect in (("unknown_source.json", json.dumps(bad), "width_source"),
                              ("not_json.json", "{ not json", "not valid JSON"),
                              ("missing.json", None, "cannot read")):
    path = os.path.join(tmp, name)
    if content is not None:
        with open(path, "w") as f:
            f.write(content)
    r = simple.LigamentDefinitionReader(FileName=path)
    try:
        r.UpdatePipeline()
    except Exception as e:
        print("raised:", e)
    r.UpdatePropertyInformation()
    error = r.GetProperty("ErrorText").GetElement(0)
    print(name, "->", error)
    check(name in error and expect in error, "%s: error names the file and %r: %r" % (name, expect, error))
print("definition reader: OK")
