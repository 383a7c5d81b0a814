"""Landmarks at percentages of bone length (the PlaceLandmarksByPercentage filter) from a
ligament definition. Use from pvpython / pvbatch after ``ligament_modeling.load_plugin()``::

    import ligament_modeling as lm
    from ligament_modeling.placement import place_iom_landmarks
    lm.load_plugin()
    placed = place_iom_landmarks(radius, ulna)      # proxies of the two bones, same frame
    landmarks = lm.fetch(placed["landmarks"])       # one point set, Label per landmark
    sheet = LigamentSheet(BoneA=radius, BoneB=ulna, Landmarks=placed["landmarks"], ...)

Each bone gets the definition's landmarks of its role (BoneA = radius, BoneB = ulna), placed
on its crest facing the other bone at the definition's percent_of_length from the distal end.
See docs/PlaceLandmarks.md.
"""

from .definition import load_definition

__all__ = ["landmark_percentages", "place_landmarks", "place_iom_landmarks", "onto_crest"]


def landmark_percentages(definition=None):
    """{"BoneA": ([labels], [percentages]), "BoneB": (...)} of a definition (a Definition,
    a path, or None for the project's Data/iom_definition.json), in definition order."""
    d = definition if hasattr(definition, "ligaments") else load_definition(definition)
    out = {"BoneA": ([], []), "BoneB": ([], [])}
    for lig in d.ligaments:
        for lmk in lig.landmarks:
            out[lmk.bone][0].append(lmk.label)
            out[lmk.bone][1].append(float(lmk.percent))
    return out


def place_landmarks(bone, other_bone, labels, percentages, **properties):
    """A PlaceLandmarksByPercentage proxy on `bone` paired with `other_bone` (proxies).
    Extra keyword arguments are filter properties (DistalEnd, DistalHint, BoneLength,
    SectionSpacing, SharpnessWindow, ...). Output port 1 of the proxy is the crest polyline
    (`paraview.simple.OutputPort(proxy, 1)`)."""
    from paraview import simple
    return simple.PlaceLandmarksByPercentage(Bone=bone, OtherBone=other_bone,
                                             Labels=list(labels),
                                             Percentages=[float(p) for p in percentages],
                                             **properties)


def place_iom_landmarks(radius, ulna, definition=None, radius_properties=None,
                        ulna_properties=None):
    """Run PlaceLandmarksByPercentage for both bones of the pair with the definition's
    percentages. Returns {"radius": proxy, "ulna": proxy, "landmarks": proxy of both sets
    appended (the Landmarks input of LigamentSheet)}. `*_properties`: extra filter properties
    per bone, e.g. {"DistalEnd": 1} when the automatic detection refuses."""
    from paraview import simple
    specs = landmark_percentages(definition)
    r = place_landmarks(radius, ulna, *specs["BoneA"], **(radius_properties or {}))
    u = place_landmarks(ulna, radius, *specs["BoneB"], **(ulna_properties or {}))
    both = simple.AppendGeometry(Input=[r, u])  # vtkAppendPolyData
    return {"radius": r, "ulna": u, "landmarks": both}


def onto_crest(bone, other_bone, labelled_points, proxy=False, **properties):
    """Landmarks moved onto the bone's crest facing the other bone, each at its own height:
    `labelled_points` [(label, (x, y, z))] or a source proxy of labelled points (e.g. the
    output of TransferLandmarks, connected as it is) go to PlaceLandmarksByPercentage's
    optional input AtHeightsOf, which places each on the crest at the point's percentage of
    length (docs/PlaceLandmarks.md). So a landmark keeps what the shape model knows (how far
    along the bone it lies) and gets what the bone itself shows (where its interosseous border
    is). Returns {label: (point, bone vertex id, distance moved in mm)}, with proxy=True
    (that dict, the PlaceLandmarksByPercentage proxy); raises LigamentError (the filter's
    message) where no crest can be found."""
    from paraview import simple
    from . import fetch
    if isinstance(labelled_points, (list, tuple)):
        from .ligaments import landmark_polydata, producer
        labels = [l for l, _ in labelled_points]
        given = producer(simple, landmark_polydata(labels, [p for _, p in labelled_points]))
    else:
        given = labelled_points
    crest = simple.PlaceLandmarksByPercentage(Bone=bone, OtherBone=other_bone,
                                              AtHeightsOf=given, **properties)
    placed = fetch(crest, "PlaceLandmarksByPercentage (landmarks onto the crest)")
    pd = placed.GetPointData()
    lab, vid, moved = (pd.GetAbstractArray("Label"), pd.GetArray("BoneVertexId"),
                       pd.GetArray("MovedBy"))
    out = {lab.GetValue(i): (placed.GetPoint(i), int(vid.GetValue(i)), float(moved.GetValue(i)))
           for i in range(placed.GetNumberOfPoints())}
    return (out, crest) if proxy else out
