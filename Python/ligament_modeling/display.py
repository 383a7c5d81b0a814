"""How the demo is shown in ParaView (the GUI tests, the screenshots and Data/iom_demo.pvsm):
bones in a bone colour, landmarks as red spheres, ligaments in blue, a front view."""

BONE = [0.89, 0.85, 0.79]
LANDMARK = [0.85, 0.1, 0.1]
LIGAMENT = [0.1, 0.35, 0.9]


def show_demo(simple, view, bones, landmarks, ligaments, bone_opacity=1.0,
              ligament_representation="Surface"):
    """Shows `bones` (proxies), `landmarks` and `ligaments` in `view` with solid colours and
    points the camera at the front of the forearm (the bones' long axis is z). Returns the
    ligaments' representation."""
    for bone in bones:
        d = simple.Show(bone, view)
        d.ColorArrayName = [None, ""]
        d.DiffuseColor = BONE
        d.Opacity = bone_opacity
    d = simple.Show(landmarks, view)
    d.ColorArrayName = [None, ""]
    d.SetRepresentationType("Points")
    d.PointSize = 8
    d.RenderPointsAsSpheres = 1
    d.DiffuseColor = LANDMARK
    lig = simple.Show(ligaments, view)
    lig.ColorArrayName = [None, ""]
    lig.DiffuseColor = LIGAMENT
    lig.SetRepresentationType(ligament_representation)
    view.CameraPosition = [0, -600, 120]
    view.CameraFocalPoint = [0, 0, 120]
    view.CameraViewUp = [0, 0, 1]
    simple.ResetCamera(view)
    return lig
