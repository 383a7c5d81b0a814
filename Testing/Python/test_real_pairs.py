"""All five IOM ligaments on the real radius/ulna pairs of Data/bones (issue 11): the OpenSim
pairs arm_r, r, plain, lv, the articulated openforge pair (ligament_modeling.realbones), and the
mirror images of arm_r, lv and openforge (forearms of the other side), each prepared by
PrepareBone. On each pair:

- PlaceLandmarksByPercentage puts the definition's landmarks on the crest facing the other
  bone: every landmark's contour normal within 45 degrees of the direction to the other bone,
  its height the asked percentage; the crest polyline (output 1) is continuous from 5 to 85 %
  of the length (steps under 6 mm between sections 1 mm apart);
- the mirror image's landmarks are the mirror of the original's (within 0.5 mm: twice the
  0.25 mm contour sampling);
- the five ligaments (Ligament Sheet -> Extrude Ligament with the sheet's bones ->
  Tetrahedralize Ligament, each on the bones refined by the ones before, as IOM Ligaments
  does) are all built, and for each:
  - every contact vertex of the sheet and of the solid is a vertex of the refined bone that
    ends the chain (same coordinates, the id in BoneVertexId);
  - no vertex of the sheet or the solid, and no point of the sheet's fibres (every 0.2 mm),
    is inside either bone by more than 0.05 mm (VTK's signed distance, vtkImplicitPolyData-
    Distance, to the prepared bones);
  - the realised width on each bone (distance of the end contact points) within 0.5 mm of
    the definition's width (mid-point ligaments) or of the landmarks' distance (four-landmark);
  - the thickness (Extrude Ligament's MeasuredThickness: the top layer's distance from the
    bottom one away from the bones) within 1 % of the definition's;
  - no inverted tetrahedron.
"""

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersCore import vtkImplicitPolyDataDistance

import ligament_modeling as lm
from ligament_modeling import realbones
from ligament_modeling.definition import load_definition
from ligament_modeling.placement import place_iom_landmarks
from ligament_testing import check, points_of, run_main, separate_chain, setup, tet_quality

PAIRS = [("arm_r", False), ("r", False), ("plain", False), ("lv", False), ("openforge", False),
         ("arm_r", True), ("lv", True), ("openforge", True)]
TOL_INSIDE = 0.05      # mm
TOL_WIDTH = 0.5        # mm
TOL_THICKNESS = 0.01   # relative
MAX_FACING = 45.0      # degrees (PlaceLandmarksByPercentage's FacingHalfAngle)


def array(data, name):
    a = data.GetPointData().GetArray(name)
    check(a is not None, "point array %s missing" % name)
    return vtk_to_numpy(a)


def field(data, name):
    return data.GetFieldData().GetArray(name).GetValue(0)


def labelled(data):
    lab = data.GetPointData().GetAbstractArray("Label")
    pts = points_of(data)
    return {lab.GetValue(i): (pts[i], i) for i in range(data.GetNumberOfPoints())}


def deepest(distance, points):
    """The largest depth (mm) of the points inside the bone of `distance` (0: all outside)."""
    return max(0.0, max(-distance.EvaluateFunction(*p) for p in points))


def check_pair(simple, definition, name, mirrored):
    tag = name + (" mirrored" if mirrored else "")
    bones = realbones.prepared_pair(name, mirrored=mirrored, simple=simple)
    radius, ulna = bones["radius"], bones["ulna"]
    data = {"radius": lm.fetch(radius, "%s radius" % tag), "ulna": lm.fetch(ulna, "%s ulna" % tag)}
    check(data["radius"].GetFieldData().GetAbstractArray("Side").GetValue(0) == bones["side"],
          "%s: Side field" % tag)
    distance = {}
    for b, d in data.items():
        f = vtkImplicitPolyDataDistance()
        f.SetInput(d)
        distance[b] = f

    # The landmarks on the crests.
    placed = place_iom_landmarks(radius, ulna, definition)
    marks = {}
    worst_facing, worst_step = 0.0, 0.0
    for b in ("radius", "ulna"):
        out = lm.fetch(placed[b], "PlaceLandmarks %s %s" % (tag, b))
        facing = array(out, "FacingAngle")
        worst_facing = max(worst_facing, float(facing.max()))
        check(facing.max() <= MAX_FACING + 1e-9, "%s %s: a landmark faces the other bone at "
              "%.1f degrees" % (tag, b, facing.max()))
        check(np.abs(array(out, "PercentOfLength") - array(out, "RequestedPercent")).max() < 0.05,
              "%s %s: landmarks off their percentages" % (tag, b))
        crest = lm.fetch(simple.OutputPort(placed[b], 1), "crest %s %s" % (tag, b))
        cp = points_of(crest)
        check(len(cp) > 150, "%s %s: crest of %d points" % (tag, b, len(cp)))
        # continuous where the IOM inserts (5 to 85 % of the length; at the ends the border
        # splits round the ulnar notch of the radius and the radial notch of the ulna)
        pc = array(crest, "PercentOfLength")
        inner = (pc[:-1] >= 5) & (pc[1:] <= 85)
        step = float(np.linalg.norm(np.diff(cp, axis=0), axis=1)[inner].max())
        worst_step = max(worst_step, step)
        check(step < 6.0, "%s %s: the crest jumps by %.1f mm" % (tag, b, step))
        marks.update({k: v[0] for k, v in labelled(out).items()})
    landmarks = placed["landmarks"]

    # The five ligaments, each on the bones refined by those before.
    bone_a, bone_b = radius, ulna
    built = []
    for lig in definition.ligaments:
        sheet, solid, tets = separate_chain(simple, bone_a, bone_b, landmarks, lig)
        s = lm.fetch(sheet, "%s %s sheet" % (tag, lig.name))
        so = lm.fetch(solid, "%s %s solid" % (tag, lig.name))
        t = lm.fetch(tets, "%s %s tetrahedra" % (tag, lig.name))
        vol, _ = tet_quality(t)
        check(vol.min() > 0, "%s %s: inverted tetrahedra" % (tag, lig.name))
        built.append((lig, s, so, t))
        bone_a, bone_b = simple.OutputPort(solid, 1), simple.OutputPort(solid, 2)
    refined = {"radius": lm.fetch(bone_a, "refined radius"), "ulna": lm.fetch(bone_b, "refined ulna")}
    check(len(built) == 5, "%s: %d of 5 ligaments" % (tag, len(built)))

    rows = []
    for lig, s, so, t in built:
        # contact vertices are vertices of the refined bones
        for what, d in (("sheet", s), ("solid", so)):
            bc, vid, pts = array(d, "BoneContact"), array(d, "BoneVertexId"), points_of(d)
            for code, b in ((1, "radius"), (2, "ulna")):
                sel = bc == code
                check(sel.sum() >= 2, "%s %s %s: no contact on the %s" % (tag, lig.name, what, b))
                check((vid[sel] >= 0).all(), "%s %s %s: contact vertex without id" % (tag, lig.name, what))
                bp = points_of(refined[b])
                check(np.array_equal(bp[vid[sel]], pts[sel]), "%s %s %s: a contact vertex is "
                      "not a vertex of the refined %s" % (tag, lig.name, what, b))
        # nothing inside a bone
        sp, bc = points_of(s), array(s, "BoneContact")
        ia, ib = np.nonzero(bc == 1)[0], np.nonzero(bc == 2)[0]
        fibres = [sp[i] + f * (sp[j] - sp[i]) for i, j in zip(ia, ib)
                  for f in np.linspace(0, 1, int(np.linalg.norm(sp[j] - sp[i]) / 0.2) + 2)]
        depth = max(deepest(distance[b], pts) for b in distance
                    for pts in (sp, points_of(so), fibres))
        check(depth <= TOL_INSIDE, "%s %s: enters a bone by %.3f mm" % (tag, lig.name, depth))
        # widths and thickness
        if lig.mode == "four_landmarks":
            role = {l.role: l.label for l in lig.landmarks}
            want = (np.linalg.norm(marks[role["BoneA1"]] - marks[role["BoneA2"]]),
                    np.linalg.norm(marks[role["BoneB1"]] - marks[role["BoneB2"]]))
        else:
            want = (lig.width_a, lig.width_b)
        got = (field(s, "WidthA"), field(s, "WidthB"))
        for g, w, b in zip(got, want, ("radius", "ulna")):
            check(abs(g - w) <= TOL_WIDTH, "%s %s: width %.2f mm on the %s, %.2f wanted"
                  % (tag, lig.name, g, b, w))
        thick = field(so, "MeasuredThickness")
        check(abs(thick - lig.thickness) <= TOL_THICKNESS * lig.thickness,
              "%s %s: thickness %.4f mm for %.2f" % (tag, lig.name, thick, lig.thickness))
        rows.append("%s %.1f/%.1f mm (%.1f/%.1f), depth %.3f, thickness %.3f, %d tets"
                    % (lig.name, got[0], got[1], want[0], want[1], depth, thick, t.GetNumberOfCells()))
    print("%-19s 5/5: %s; landmarks facing within %.1f deg, crest steps <= %.2f mm"
          % (tag, "; ".join(rows), worst_facing, worst_step))
    return marks


def main():
    simple = setup()
    definition = load_definition()
    marks = {}
    for name, mirrored in PAIRS:
        marks[(name, mirrored)] = check_pair(simple, definition, name, mirrored)
    # The mirror images' landmarks: the mirrors of the originals'.
    for name in ("arm_r", "lv", "openforge"):
        a, b = marks[(name, False)], marks[(name, True)]
        worst = max(np.linalg.norm(a[k] * np.array([-1, 1, 1]) - b[k]) for k in a)
        check(worst < 0.5, "%s: mirrored landmarks %.2f mm from the mirror image" % (name, worst))
        print("%s: the mirrored pair's landmarks are the mirror image within %.3f mm" % (name, worst))
    print("real pairs: %d pairs, 5 of 5 ligaments each" % len(PAIRS))


run_main(main)
