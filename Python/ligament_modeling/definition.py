"""The ligament definition (Data/iom_definition.json) as Python objects.

A definition names the two bones (BoneA, BoneB), the ligaments, and for each ligament its
landmarks (label, bone, anatomical position as a percentage of bone length from the distal
end, source), how its end points are given (four landmarks, or one mid-point per bone plus a
width), its width and thickness in mm and the sheet sample counts.

The file is read and validated by the plugin's LigamentDefinitionReader (the C++
ligament::parseLigamentDefinition, Filters/Core/ligament/LigamentDefinition*): this module
only turns its table (one row per ligament) and field data into objects, so it needs
pvpython / pvbatch (also connected to a pvserver; the plugin is loaded when needed)::

    from ligament_modeling.definition import load_definition
    d = load_definition()                 # the project's Data/iom_definition.json
    for lig in d.ligaments: print(lig.name, lig.mode, lig.labels())

    pvpython -m ligament_modeling.definition [FILE]   # validate and list (PYTHONPATH=Python)

Every problem raises DefinitionError with the reader's message, naming the file and the
field, for example ``iom_definition.json: ligaments[2].landmarks[0].percent_of_length: must
be a number, got "62%"``.
"""

import os
import sys
from dataclasses import dataclass, field

if __package__ in (None, ""):  # run as a plain script: import the package beside it
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    __package__ = "ligament_modeling"

from . import LigamentError  # noqa: E402

__all__ = ["DefinitionError", "Landmark", "Ligament", "Definition", "default_path",
           "load_definition", "MODES"]

MODES = {"four_landmarks": 0, "mid_point_width": 1}   # value = LigamentSheet EndPointMode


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
    samples_source: str = ""
    width_note: str = ""
    thickness_note: str = ""
    samples_note: str = ""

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
    sources: dict = field(default_factory=dict)   # key -> {"citation": ..., "doi": ...}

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


def _read_table(path):
    """The LigamentDefinitionReader's output for `path` (a vtkTable); DefinitionError with
    the reader's message (naming the file and the field) when it refuses the file."""
    import contextlib
    from . import fetch, is_remote, load_plugin, local_pipelines, status_text
    try:
        load_plugin()
        from paraview import simple
    except ImportError:
        raise DefinitionError("%s: reading a ligament definition needs ParaView: run with "
                              "pvpython or pvbatch" % path)
    reader = simple.LigamentDefinitionReader(FileName=path)
    # every process reads the whole file itself (under MPI ParaView's update would give the
    # table to piece 0 only); connected to a pvserver, the server reads it
    whole = contextlib.nullcontext() if is_remote() else local_pipelines()
    try:
        try:
            with whole:
                return fetch(reader, "LigamentDefinitionReader")
        except LigamentError as e:
            raise DefinitionError(status_text(reader, "ErrorText") or str(e)) from None
    finally:
        simple.Delete(reader)


def _from_table(table, path):
    fd = table.GetFieldData()

    def field_text(name):
        return fd.GetAbstractArray(name).GetValue(0)

    def strings(name):
        a = fd.GetAbstractArray(name)
        return [a.GetValue(k) for k in range(a.GetNumberOfValues())]

    bones = {"BoneA": field_text("BoneAName"), "BoneB": field_text("BoneBName")}
    sources = {k: {"citation": c, "doi": doi} for k, c, doi in
               zip(strings("SourceKeys"), strings("SourceCitations"), strings("SourceDOIs"))}
    ligaments = []
    for i in range(table.GetNumberOfRows()):
        def cell(col):
            return table.GetColumnByName(col).GetValue(i)
        lms = [Landmark(role, cell(role), role[:5], float(cell(role + "Percent")),
                        cell(role + "Source"), cell(role + "Note"))
               for role in cell("LandmarkRoles").split(",")]
        ligaments.append(Ligament(
            name=cell("Name"), full_name=cell("FullName"), mode=cell("Mode"), landmarks=lms,
            width_a=float(cell("WidthA")), width_b=float(cell("WidthB")),
            thickness=float(cell("Thickness")), intra_samples=int(cell("IntraBoneSamples")),
            inter_samples=int(cell("InterBoneSamples")), width_source=cell("WidthSource"),
            thickness_source=cell("ThicknessSource"), samples_source=cell("SamplesSource"),
            width_note=cell("WidthNote"), thickness_note=cell("ThicknessNote"),
            samples_note=cell("SamplesNote")))
    return Definition(path=path, name=field_text("DefinitionName"), bones=bones,
                      ligaments=ligaments, sources=sources)


def load_definition(path=None):
    """Read and validate a definition file (default: the project's IOM definition) with the
    plugin's LigamentDefinitionReader; DefinitionError names the file and the field."""
    path = path or default_path()
    return _from_table(_read_table(path), path)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] in ("-h", "--help"):
        print("usage: pvpython -m ligament_modeling.definition [FILE]\n"
              "Validate a ligament definition (default Data/iom_definition.json) with the "
              "plugin's LigamentDefinitionReader and list it.")
        return 0
    try:
        print(load_definition(argv[0] if argv else None).describe())
    except LigamentError as e:
        print("error: %s" % e, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
