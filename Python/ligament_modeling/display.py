"""How the demo is shown in ParaView (the GUI tests, the screenshots and Data/iom_demo.pvsm):
bones in a bone colour, landmarks as red spheres, ligaments in blue, a front view; the fibre
direction of tetrahedral ligaments (cell array FiberDirection) as magenta arrows."""

BONE = [0.89, 0.85, 0.79]
LANDMARK = [0.85, 0.1, 0.1]
LIGAMENT = [0.1, 0.35, 0.9]
FIBRE = [0.85, 0.0, 0.85]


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


def show_fibres(simple, view, source, scale=1.5, max_glyphs=1500, colour=FIBRE, name=None):
    """Shows the cell array FiberDirection of `source` (TetrahedralizeLigament / IOM Ligaments
    output, a data set or a multiblock of them) as arrows at the cell centres (CellCenters ->
    Glyph, at most `max_glyphs` spread uniformly over the bounds, `scale` mm long, from the
    radius towards the ulna). Returns the proxies made (centres, glyphs); the glyph proxy is
    registered as `name` when given (the demo state: "FiberGlyphs")."""
    kw = {"registrationName": name + "Centres"} if name else {}
    centres = simple.CellCenters(Input=source, **kw)
    centres.VertexCells = 1
    kw = {"registrationName": name} if name else {}
    glyph = simple.Glyph(Input=centres, GlyphType="Arrow", **kw)
    glyph.OrientationArray = ["POINTS", "FiberDirection"]
    glyph.ScaleArray = ["POINTS", "No scale array"]
    glyph.ScaleFactor = float(scale)
    glyph.GlyphMode = "Uniform Spatial Distribution (Bounds Based)"
    glyph.MaximumNumberOfSamplePoints = int(max_glyphs)
    d = simple.Show(glyph, view)
    d.ColorArrayName = [None, ""]
    d.AmbientColor = d.DiffuseColor = colour
    return [centres, glyph]
