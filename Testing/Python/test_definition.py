"""Checks of Data/iom_definition.json and of Python/ligament_modeling/definition.py, whose
objects come from the plugin's LigamentDefinitionReader (the C++ validation): a broken file
is a DefinitionError with the reader's message, naming the file and the field. pvpython."""
import copy
import json
import os
import sys
import tempfile
import unittest

SRC = os.environ.get("LIGAMENT_SOURCE_DIR",
                     os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "Python"))
from ligament_modeling import LigamentError  # noqa: E402
from ligament_modeling.definition import DefinitionError, load_definition  # noqa: E402

PATH = os.path.join(SRC, "Data", "iom_definition.json")

# Noda et al. 2009 (doi:10.1016/j.jhsa.2008.10.025), % of bone length from the distal end
NODA = {"CBP_R": 64, "CBD_R": 53, "CBP_U": 44, "CBD_U": 29, "AB_R": 37, "AB_U": 23,
        "DOB_R": 10, "DOB_U": 15, "POC_R": 79, "POC_U": 80, "DOAC_R": 62, "DOAC_U": 64}


class Definition(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(PATH) as f:
            cls.raw = json.load(f)
        cls.d = load_definition(PATH)

    def test_content(self):
        d = self.d
        self.assertEqual(d.names(), ["CB", "AB", "DOAC", "DOB", "POC"])
        self.assertEqual(d.bones, {"BoneA": "radius", "BoneB": "ulna"})
        self.assertIn("10.1016/j.jhsa.2008.10.025", json.dumps(d.sources))
        self.assertEqual(d.sources["noda2009"]["doi"], self.raw["sources"]["noda2009"]["doi"])
        got = {lm.label: lm.percent for lig in d.ligaments for lm in lig.landmarks}
        self.assertEqual(got, {k: float(v) for k, v in NODA.items()})
        for lig in d.ligaments:
            for lm in lig.landmarks:
                self.assertEqual(d.bones[lm.bone][0].upper(), lm.label[-1])
                self.assertEqual(lm.source, "noda2009")
            # 10 x 12 (the paper's, for the CB) for every ligament: LigamentSheet uses fewer
            # intra-bone samples on bones coarser than that (tested in test_batch_demo)
            self.assertEqual((lig.intra_samples, lig.inter_samples), (10, 12), lig.name)
        cb = d.ligament("CB")
        self.assertEqual(cb.end_point_mode, 0)
        self.assertEqual([cb.landmark(r).label for r in ("BoneA1", "BoneA2", "BoneB1", "BoneB2")],
                         ["CBP_R", "CBD_R", "CBP_U", "CBD_U"])
        self.assertEqual((cb.width_a, cb.thickness), (9.7, 1.3))
        widths = {lig.name: lig.width_a for lig in d.ligaments}
        self.assertEqual([widths[k] for k in ("DOAC", "DOB", "AB")], [3.2, 4.4, 7.0])
        for name in ("AB", "DOAC", "DOB", "POC"):
            lig = d.ligament(name)
            self.assertEqual(lig.end_point_mode, 1)
            self.assertEqual(lig.landmark("BoneAMid").label, name + "_R")
            self.assertEqual(lig.landmark("BoneBMid").label, name + "_U")
            self.assertEqual(lig.width_a, lig.width_b)
        raw = {l["name"]: l for l in self.raw["ligaments"]}
        self.assertIn("EXPERIMENTAL", raw["AB"]["width_note"])
        self.assertIn("ASSUMPTION", raw["POC"]["width_note"])
        self.assertEqual(raw["POC"]["width_source"], "project")
        for lig in d.ligaments:   # the reader's notes and sources, as in the file
            self.assertEqual(lig.width_note, raw[lig.name].get("width_note", ""), lig.name)
            self.assertEqual(lig.width_source, raw[lig.name].get("width_source", ""), lig.name)
        self.assertIn("CB", d.describe())
        with self.assertRaises(DefinitionError):
            d.ligament("XYZ")

    def broken(self, mutate):
        data = copy.deepcopy(self.raw)
        mutate(data)
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "iom_definition.json")
            with open(path, "w") as f:
                json.dump(data, f)
            with self.assertRaises(DefinitionError) as cm:
                load_definition(path)
        return str(cm.exception)

    def test_rejects_broken(self):
        cases = [
            (lambda d: d["ligaments"][2]["landmarks"][0].__setitem__("percent_of_length", "62%"),
             "ligaments[2].landmarks[0].percent_of_length"),
            (lambda d: d["ligaments"][1]["landmarks"][0].__setitem__("percent_of_length", 137),
             "ligaments[1].landmarks[0].percent_of_length"),
            (lambda d: d["ligaments"][0]["landmarks"].pop(), "ligaments[0].landmarks"),
            (lambda d: d["ligaments"][3].__setitem__("end_point_mode", "three"),
             "ligaments[3].end_point_mode"),
            (lambda d: d["ligaments"][3].pop("width_mm"), "ligaments[3].width_mm"),
            (lambda d: d["ligaments"][4].__setitem__("width_mm", -1),
             "ligaments[4].width_mm"),
            (lambda d: d["ligaments"][1]["landmarks"][1].__setitem__("bone", "BoneC"),
             "ligaments[1].landmarks[1].bone"),
            (lambda d: d["ligaments"][1]["landmarks"][1].__setitem__("label", "AB_R"),
             "ligaments[1].landmarks[1].label"),
            (lambda d: d["ligaments"][1].__setitem__("name", "CB"), "ligaments[1].name"),
            (lambda d: d["ligaments"][0].__setitem__("thickness_mm", 0), "ligaments[0].thickness_mm"),
            (lambda d: d["ligaments"][0].__setitem__("width_source", "nobody"),
             "ligaments[0].width_source"),
            (lambda d: d.pop("bones"), "bones"),
            (lambda d: d["bones"]["BoneB"].__setitem__("name", "radius"), "bones"),
            (lambda d: d.__setitem__("format_version", 7), "format_version"),
            (lambda d: d["defaults"].__setitem__("inter_bone_samples", 1.5),
             "defaults.inter_bone_samples"),
            (lambda d: d["ligaments"][3].__setitem__("intra_bone_samples", 1),
             "ligaments[3].intra_bone_samples"),
        ]
        for mutate, field in cases:
            msg = self.broken(mutate)
            self.assertTrue(msg.startswith("iom_definition.json: "), msg)
            self.assertIn(field, msg)
        # the file and the field of the C++ messages, word for word
        self.assertIn("iom_definition.json: ligaments[2].landmarks[0].percent_of_length: must be "
                      "a number, got \"62%\"", self.broken(cases[0][0]))

    def test_file_errors(self):
        with tempfile.TemporaryDirectory() as tmp:
            bad = os.path.join(tmp, "bad.json")
            with open(bad, "w") as f:
                f.write('{"format_version": 1,\n "name": }')
            with self.assertRaises(DefinitionError) as cm:
                load_definition(bad)
            self.assertIn("bad.json", str(cm.exception))
            self.assertIn("line 2", str(cm.exception))
            with self.assertRaises(LigamentError) as cm:
                load_definition(os.path.join(tmp, "missing.json"))
            self.assertIn("missing.json", str(cm.exception))


if __name__ == "__main__":
    res = unittest.main(exit=False, verbosity=2).result
    if not res.wasSuccessful():
        sys.exit(1)
