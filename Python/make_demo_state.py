"""Writes Data/iom_demo.pvsm, the ParaView state of the demo: the demo radius and ulna
(bone-coloured), the landmarks (red spheres), IOM Ligaments (tetrahedral meshes, blue) and
their fibre direction (the cell array FiberDirection as magenta arrows: FiberGlyphs) with a
front view. File names in the state are relative to Data/
(demo/demo01_radius.vtp, ...); open it with the data directory set to the Data folder:

    GUI:      File > Load State > Data/iom_demo.pvsm, Load State Data File Options:
              "Search files under specified directory" (the state file's folder, the default)
    pvpython: LoadState("Data/iom_demo.pvsm", data_directory="Data")

Usage: PYTHONPATH=Python python3 -m ligament_modeling.xvfb -- pvpython Python/make_demo_state.py [OUTPUT.pvsm]   (default Data/iom_demo.pvsm;
it renders once to place the camera, hence a display)
The file is written under a temporary name and renamed."""

import os
import sys

import ligament_modeling as lm
from ligament_modeling.display import show_demo, show_fibres


def build(simple):
    data = os.path.join(lm.project_root(), "Data")
    read = lambda n: simple.XMLPolyDataReader(registrationName=n, FileName=[os.path.join(data, "demo", n)])
    radius, ulna = read("demo01_radius.vtp"), read("demo01_ulna.vtp")
    marks = read("demo01_landmarks.vtp")
    iom = simple.IOMLigaments(registrationName="IOMLigaments", Radius=radius, Ulna=ulna,
                              Landmarks=marks)
    lm.update(iom, "IOMLigaments")
    view = simple.GetActiveViewOrCreate("RenderView")
    lig = show_demo(simple, view, (radius, ulna), marks, iom, bone_opacity=0.6,
                    ligament_representation="Surface With Edges")
    lig.Opacity = 0.5   # the fibre arrows inside stay visible
    show_fibres(simple, view, iom, name="FiberGlyphs")
    return data


def main(argv):
    if argv and argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0
    lm.load_plugin()
    from paraview import simple
    data = build(simple)
    out = argv[0] if argv else os.path.join(data, "iom_demo.pvsm")
    from ligament_modeling.files import atomic_path
    with atomic_path(out) as tmp:   # keeps the .pvsm extension SaveState wants
        simple.SaveState(tmp)
        with open(tmp) as f:
            text = f.read()
        # Relative file names (the state must load from any checkout).
        text = text.replace(os.path.join(data, "demo") + os.sep, "demo/")
        if lm.project_root() in text:
            raise lm.LigamentError("the state still holds an absolute path of this checkout")
        with open(tmp, "w") as f:
            f.write(text)
    print("[state] wrote %s" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
