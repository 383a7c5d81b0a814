"""Reader and validator of ligament definition files (Data/iom_definition.json).

A definition names the two bones (BoneA, BoneB), the ligaments, and for each ligament its
landmarks (label, bone, anatomical position as a percentage of bone length from the distal
end, source), how its end points are given (four landmarks, or one mid-point per bone plus a
width), its width and thickness in mm and the sheet sample counts. Plain Python (json), no
ParaView needed::

    from ligament_modeling.definition import load_definition
    d = load_definition()                 # the project's Data/iom_definition.json
    for lig in d.ligaments: print(lig.name, lig.mode, lig.labels())

    python3 -m ligament_modeling.definition [FILE]   # validate and list

Every problem raises DefinitionError naming the file and the field, for example
``iom_definition.json: ligaments[2].landmarks[0].percent_of_length: must be a number in
0..100, got "62%"``.
"""

import json
import os
import sys
from dataclasses import dataclass, field

try:
    from . import LigamentError
except ImportError:  # run as a plain script
    class LigamentError(RuntimeError):
        pass

__all__ = ["DefinitionError", "Landmark", "Ligament", "Definition", "default_path",
           "load_definition", "parse_definition", "MODES"]

MODES = {"four_landmarks": 0, "mid_point_width": 1}   # value = LigamentSheet EndPointMode
ROLES = {"four_landmarks": ("BoneA1", "BoneA2", "BoneB1", "BoneB2"),
         "mid_point_width": ("BoneAMid", "BoneBMid")}
BONE_ROLES = ("BoneA", "BoneB")


class DefinitionError(LigamentError):
    """The definition file is missing, not JSON or does not follow the format."""


@dataclass
class Landmark:
    role: str            # BoneA1, BoneA2, BoneB1, BoneB2, BoneAMid or BoneBMid
    label: str           # e.g. CBP_R
    bone: str            # "BoneA" or "BoneB"
    percent: float       # of bone length from the distal end
    source: str = ""
    note: str = ""


@dataclass
class Ligament:
    name: str
    full_name: str
    mode: str                    # "four_landmarks" or "mid_point_width"
    landmarks: list              # of Landmark
    width_a: float               # mm (mid_point_width mode; informational for four_landmarks)
    width_b: float
    thickness: float             # mm
    intra_samples: int
    inter_samples: int
    width_source: str = ""
    thickness_source: str = ""

    @property
    def end_point_mode(self):
        """The LigamentSheet EndPointMode value (0 four landmarks, 1 mid-point and width)."""
        return MODES[self.mode]

    def landmark(self, role):
        for lm in self.landmarks:
            if lm.role == role:
                return lm
        raise KeyError(role)

    def labels(self):
        return [lm.label for lm in self.landmarks]

    def sheet_properties(self):
        """The LigamentSheet properties of this ligament (labels, widths, samples), as the
        demo and the IOM Ligaments filter set them; add BoneA, BoneB and Landmarks."""
        props = dict(LigamentName=self.name, EndPointMode=self.end_point_mode,
                     IntraBoneSamples=self.intra_samples, InterBoneSamples=self.inter_samples,
                     ComputeBoneAxes=1)
        if self.end_point_mode == 0:
            props.update(BoneALandmark1=self.landmark("BoneA1").label,
                         BoneALandmark2=self.landmark("BoneA2").label,
                         BoneBLandmark1=self.landmark("BoneB1").label,
                         BoneBLandmark2=self.landmark("BoneB2").label)
        else:
            props.update(BoneAMidLandmark=self.landmark("BoneAMid").label,
                         BoneBMidLandmark=self.landmark("BoneBMid").label,
                         BoneAWidth=self.width_a, BoneBWidth=self.width_b)
        return props


@dataclass
class Definition:
    path: str
    name: str
    bones: dict                  # {"BoneA": "radius", "BoneB": "ulna"}
    ligaments: list              # of Ligament
    sources: dict = field(default_factory=dict)
    raw: dict = field(default_factory=dict)

    def ligament(self, name):
        for lig in self.ligaments:
            if lig.name == name:
                return lig
        raise DefinitionError("%s: no ligament %r (have %s)"
                              % (self.path, name, ", ".join(self.names())))

    def names(self):
        return [lig.name for lig in self.ligaments]

    def landmark_specs(self):
        """(label, bone name, percent) for every landmark, e.g. ("CBP_R", "radius", 64.0)."""
        return [(lm.label, self.bones[lm.bone], lm.percent)
                for lig in self.ligaments for lm in lig.landmarks]

    def describe(self):
        lines = ["%s (%s)" % (self.name, self.path),
                 "BoneA = %s, BoneB = %s" % (self.bones["BoneA"], self.bones["BoneB"])]
        for lig in self.ligaments:
            lms = ", ".join("%s %s %g%%" % (lm.label, self.bones[lm.bone], lm.percent)
                            for lm in lig.landmarks)
            lines.append("  %-5s %-30s %-15s width %g/%g mm, thickness %g mm, samples %dx%d: %s"
                         % (lig.name, lig.full_name, lig.mode, lig.width_a, lig.width_b,
                            lig.thickness, lig.intra_samples, lig.inter_samples, lms))
        return "\n".join(lines)


def default_path():
    """The project's IOM definition, Data/iom_definition.json."""
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.join(os.path.dirname(os.path.dirname(here)), "Data", "iom_definition.json")


def load_definition(path=None):
    """Read and validate a definition file (default: the project's IOM definition)."""
    path = path or default_path()
    name = os.path.basename(path)
    try:
        with open(path, "r", encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise DefinitionError("%s: cannot read ligament definition: %s" % (path, e.strerror))
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise DefinitionError("%s: not valid JSON (line %d, column %d: %s)"
                              % (name, e.lineno, e.colno, e.msg))
    return parse_definition(data, path)


class _Checker:
    def __init__(self, source):
        self.source = source

    def fail(self, where, message):
        raise DefinitionError("%s: %s: %s" % (self.source, where, message))

    def get(self, obj, key, where, kind, required=True, default=None):
        path = "%s.%s" % (where, key) if where else key
        if not isinstance(obj, dict):
            self.fail(where or "(top level)", "must be an object")
        if key not in obj:
            if required:
                self.fail(path, "missing")
            return default
        v = obj[key]
        if kind == "number":
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                self.fail(path, "must be a number, got %s" % json.dumps(v))
            return float(v)
        if kind == "int":
            if isinstance(v, bool) or not isinstance(v, int):
                self.fail(path, "must be an integer, got %s" % json.dumps(v))
            return v
        if kind == "str":
            if not isinstance(v, str) or not v.strip():
                self.fail(path, "must be a non-empty string, got %s" % json.dumps(v))
            return v
        if kind == "list":
            if not isinstance(v, list):
                self.fail(path, "must be a list, got %s" % json.dumps(v)[:60])
            return v
        if kind == "dict":
            if not isinstance(v, dict):
                self.fail(path, "must be an object, got %s" % json.dumps(v)[:60])
            return v
        return v


def parse_definition(data, source="<definition>"):
    """Validate a definition already parsed from JSON; returns a Definition."""
    c = _Checker(os.path.basename(source) if source else "<definition>")
    if not isinstance(data, dict):
        c.fail("(top level)", "must be a JSON object")
    version = c.get(data, "format_version", "", "int")
    if version != 1:
        c.fail("format_version", "unsupported version %r (this reader knows 1)" % version)
    name = c.get(data, "name", "", "str")
    bones_raw = c.get(data, "bones", "", "dict")
    bones = {}
    for role in BONE_ROLES:
        b = c.get(bones_raw, role, "bones", "dict")
        bones[role] = c.get(b, "name", "bones.%s" % role, "str")
    if bones["BoneA"] == bones["BoneB"]:
        c.fail("bones", "BoneA and BoneB must be different bones")
    sources = c.get(data, "sources", "", "dict", required=False, default={})
    defaults = c.get(data, "defaults", "", "dict", required=False, default={})
    d_intra = c.get(defaults, "intra_bone_samples", "defaults", "int", False, 10)
    d_inter = c.get(defaults, "inter_bone_samples", "defaults", "int", False, 12)
    d_thick = c.get(defaults, "thickness_mm", "defaults", "number", False, None)

    def check_source(obj, key, where):
        s = c.get(obj, key, where, "str", required=False, default="")
        if s and sources and s not in sources:
            c.fail("%s.%s" % (where, key), "unknown source %r (sources: %s)"
                   % (s, ", ".join(sorted(sources))))
        return s

    ligs_raw = c.get(data, "ligaments", "", "list")
    if not ligs_raw:
        c.fail("ligaments", "must list at least one ligament")
    ligaments, seen_names, seen_labels = [], set(), {}
    for i, lr in enumerate(ligs_raw):
        w = "ligaments[%d]" % i
        lname = c.get(lr, "name", w, "str")
        if lname in seen_names:
            c.fail(w + ".name", "duplicate ligament name %r" % lname)
        seen_names.add(lname)
        mode = c.get(lr, "end_point_mode", w, "str")
        if mode not in MODES:
            c.fail(w + ".end_point_mode", "must be one of %s, got %r"
                   % (", ".join(MODES), mode))
        lms_raw = c.get(lr, "landmarks", w, "list")
        lms = []
        for k, lmr in enumerate(lms_raw):
            wk = "%s.landmarks[%d]" % (w, k)
            role = c.get(lmr, "role", wk, "str")
            label = c.get(lmr, "label", wk, "str")
            bone = c.get(lmr, "bone", wk, "str")
            if bone not in BONE_ROLES:
                c.fail(wk + ".bone", "must be BoneA or BoneB, got %r" % bone)
            pct = c.get(lmr, "percent_of_length", wk, "number")
            if not 0.0 <= pct <= 100.0:
                c.fail(wk + ".percent_of_length", "must be in 0..100, got %g" % pct)
            if role not in ROLES[mode]:
                c.fail(wk + ".role", "must be one of %s for end_point_mode %s, got %r"
                       % (", ".join(ROLES[mode]), mode, role))
            if not role.startswith(bone):
                c.fail(wk + ".bone", "role %s is on %s, not %s" % (role, role[:5], bone))
            if label in seen_labels:
                c.fail(wk + ".label", "duplicate landmark label %r (also %s)"
                       % (label, seen_labels[label]))
            seen_labels[label] = wk
            lms.append(Landmark(role, label, bone, pct, check_source(lmr, "source", wk),
                                lmr.get("note", "") if isinstance(lmr.get("note", ""), str)
                                else ""))
        roles = [lm.role for lm in lms]
        if sorted(roles) != sorted(ROLES[mode]):
            c.fail(w + ".landmarks", "%s needs exactly the roles %s, got %s"
                   % (mode, ", ".join(ROLES[mode]), ", ".join(roles) or "none"))
        width = c.get(lr, "width_mm", w, "number", required=(mode == "mid_point_width"),
                      default=float("nan"))
        wa = c.get(lr, "bone_a_width_mm", w, "number", False, width)
        wb = c.get(lr, "bone_b_width_mm", w, "number", False, width)
        for key, v in (("width_mm", width), ("bone_a_width_mm", wa), ("bone_b_width_mm", wb)):
            if v == v and not 0.0 < v <= 100.0:
                c.fail("%s.%s" % (w, key), "must be in (0, 100] mm, got %g" % v)
        thick = c.get(lr, "thickness_mm", w, "number", required=d_thick is None,
                      default=d_thick)
        if not 0.0 < thick <= 10.0:
            c.fail(w + ".thickness_mm", "must be in (0, 10] mm, got %g" % thick)
        intra = c.get(lr, "intra_bone_samples", w, "int", False, d_intra)
        inter = c.get(lr, "inter_bone_samples", w, "int", False, d_inter)
        for key, v in (("intra_bone_samples", intra), ("inter_bone_samples", inter)):
            if not 2 <= v <= 1000:
                c.fail("%s.%s" % (w, key), "must be an integer in 2..1000, got %d" % v)
        check_source(lr, "samples_source", w)
        ligaments.append(Ligament(
            name=lname, full_name=c.get(lr, "full_name", w, "str", False, lname), mode=mode,
            landmarks=lms, width_a=wa, width_b=wb, thickness=thick, intra_samples=intra,
            inter_samples=inter, width_source=check_source(lr, "width_source", w),
            thickness_source=check_source(lr, "thickness_source", w)))
    return Definition(path=source, name=name, bones=bones, ligaments=ligaments,
                      sources=sources, raw=data)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] in ("-h", "--help"):
        print("usage: python3 -m ligament_modeling.definition [FILE]\n"
              "Validate a ligament definition (default Data/iom_definition.json) and list it.")
        return 0
    try:
        print(load_definition(argv[0] if argv else None).describe())
    except DefinitionError as e:
        print("error: %s" % e, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
