"""A statistical family of smooth deformations of a forearm (a radius and an ulna in one frame),
with known correspondence: every point of either bone (vertex, landmark, crest point) moves by
the same smooth map, so a deformed bone keeps the vertex order of its source and a landmark
carried through the map stays on the deformed surface. numpy only.

The map of one forearm, applied in this order (t = height along the pair's length axis as a
fraction of the radius length, 0 distal .. 1 proximal; every term is zero at its mean):

1. cross-section scaling: each bone scaled by `section_scale` about its own centreline (the
   section centroids along its length), perpendicular to the axis;
2. local bumps: Gaussian radial bumps on one bone, amplitude (mm), height t0, angle round the
   bone, spread sigma (mm along the bone, about 50 degrees round it);
3. torsion: each bone turned about its centreline by `torsion` x (t - 1/2) (radians);
4. bowing: each bone's centreline displaced by bow x sin(pi t) mm, the radius in the direction
   from the ulna to the radius turned by `bow_angle` about the axis, the ulna the same way;
5. length: the heights scaled by `length_scale` about the distal end (both bones: one forearm),
   the ulna by a further `ulna_length_ratio`;
6. relative pose: the radius rotated by `pronation` (radians) about the forearm's rotation axis
   (from the centre of the radial head to the centre of the ulnar head), as in pronation /
   supination, and moved by `radius_offset` (mm, perpendicular to the axis).

sample(rng) draws the parameters from the documented distributions (DISTRIBUTIONS); they are
chosen to cover the variation between adult forearms that the anatomy references give or
imply: lengths about +/-10 % (2 standard deviations 5 %), bows of a few mm (the radius's maximal
lateral bow is about 7 % of its length, Firl and Wuensch 2004; varied here by +/-1.5 mm), a few
degrees of torsion and of pronation (the pairs are near neutral; Nakamura et al. 2000 report up
to 4 degrees of ulnar turn and 1.8 mm of palmar shift over the rotation), cross-sections +/-5 %.
Draws whose bones would touch (closer than 0.8 mm) are rejected by the callers that check it
(ligament_modeling.cohort).
"""

from dataclasses import asdict, dataclass, field

import numpy as np

__all__ = ["PairFrame", "ForearmDeformation", "DISTRIBUTIONS", "sample", "apply", "identity"]

# name: (distribution, parameters, clip) -- the documented family (see the module docstring)
DISTRIBUTIONS = {
    "length_scale": ("normal", (1.0, 0.05), (0.9, 1.1)),
    "ulna_length_ratio": ("normal", (1.0, 0.01), (0.97, 1.03)),
    "section_scale": ("normal", (1.0, 0.05), (0.9, 1.1)),
    "radius_bow": ("normal", (0.0, 1.5), (-3.0, 3.0)),
    "ulna_bow": ("normal", (0.0, 1.0), (-2.0, 2.0)),
    "bow_angle": ("normal", (0.0, 0.35), (-0.7, 0.7)),
    "torsion": ("normal", (0.0, np.radians(3.0)), (-np.radians(6.0), np.radians(6.0))),
    "pronation": ("normal", (0.0, np.radians(4.0)), (-np.radians(8.0), np.radians(8.0))),
    "radius_offset": ("normal3", (0.0, 0.5), (-1.0, 1.0)),
    "bumps": ("count", (0, 3), None),
    "bump_amplitude": ("normal", (0.0, 0.6), (-1.2, 1.2)),
    "bump_sigma": ("uniform", (8.0, 20.0), None),
}


@dataclass
class ForearmDeformation:
    length_scale: float = 1.0
    ulna_length_ratio: float = 1.0
    section_scale: float = 1.0
    radius_bow: float = 0.0
    ulna_bow: float = 0.0
    bow_angle: float = 0.0
    torsion: float = 0.0
    pronation: float = 0.0
    radius_offset: tuple = (0.0, 0.0, 0.0)
    bumps: list = field(default_factory=list)  # (bone, t0, angle, amplitude mm, sigma mm)

    def as_dict(self):
        d = asdict(self)
        d["radius_offset"] = [float(v) for v in self.radius_offset]
        d["bumps"] = [[b, float(t), float(a), float(h), float(s)] for b, t, a, h, s in self.bumps]
        return {k: (float(v) if isinstance(v, (float, np.floating)) else v) for k, v in d.items()}


def identity():
    return ForearmDeformation()


def _draw(rng, name):
    kind, par, clip = DISTRIBUTIONS[name]
    if kind == "normal":
        v = rng.normal(*par)
    elif kind == "normal3":
        v = rng.normal(par[0], par[1], size=3)
    elif kind == "uniform":
        v = rng.uniform(*par)
    else:
        v = int(rng.integers(par[0], par[1] + 1))
    return np.clip(v, *clip) if clip is not None else v


def sample(rng):
    """One forearm's deformation drawn from DISTRIBUTIONS (numpy Generator `rng`)."""
    d = ForearmDeformation(**{k: float(_draw(rng, k)) for k in (
        "length_scale", "ulna_length_ratio", "section_scale", "radius_bow", "ulna_bow",
        "bow_angle", "torsion", "pronation")})
    d.radius_offset = tuple(float(v) for v in _draw(rng, "radius_offset"))
    d.bumps = []
    for _ in range(int(_draw(rng, "bumps"))):
        d.bumps.append((str(rng.choice(["radius", "ulna"])), float(rng.uniform(0.15, 0.85)),
                        float(rng.uniform(-np.pi, np.pi)), float(_draw(rng, "bump_amplitude")),
                        float(_draw(rng, "bump_sigma"))))
    return d


class PairFrame:
    """The frame of a forearm: common length axis (distal to proximal), distal end, the
    direction from the ulna to the radius, each bone's centreline (section centroids by
    height) and the forearm rotation axis. From the bones' vertices."""

    def __init__(self, radius, ulna, distal_to_proximal=None):
        radius, ulna = np.asarray(radius, float), np.asarray(ulna, float)
        allp = np.vstack([radius, ulna])
        c = allp.mean(axis=0)
        axis = np.linalg.svd(allp - c, full_matrices=False)[2][0]
        if distal_to_proximal is not None and np.dot(axis, distal_to_proximal) < 0:
            axis = -axis
        self.axis = axis / np.linalg.norm(axis)
        s = radius @ self.axis
        self.base = float(s.min())                  # the radius's distal tip height
        self.length = float(s.max() - s.min())      # the radius length along the axis
        across = radius.mean(axis=0) - ulna.mean(axis=0)
        across -= (across @ self.axis) * self.axis
        self.across = across / np.linalg.norm(across)
        self.normal = np.cross(self.axis, self.across)
        self.centres = {"radius": self._centreline(radius), "ulna": self._centreline(ulna)}
        # rotation axis: radial head (proximal radius) to ulnar head (distal ulna) centres
        tr = self.t(radius)
        tu = self.t(ulna)
        head = radius[tr > np.quantile(tr, 0.97)].mean(axis=0)
        uhead = ulna[tu < np.quantile(tu, 0.03)].mean(axis=0)
        self.rot_origin = head
        self.rot_axis = (uhead - head) / np.linalg.norm(uhead - head)

    def t(self, p):
        return ((np.asarray(p, float) @ self.axis) - self.base) / self.length

    def _centreline(self, pts):
        t = self.t(pts)
        bins = np.linspace(t.min(), t.max(), 41)
        mids, cs = [], []
        for a, b in zip(bins[:-1], bins[1:]):
            sel = (t >= a) & (t <= b)
            if sel.sum() >= 3:
                mids.append(0.5 * (a + b))
                cs.append(pts[sel].mean(axis=0))
        mids, cs = np.array(mids), np.array(cs)
        # smooth (3-point) so that the centreline does not follow the mesh's facets
        if len(cs) >= 3:
            cs[1:-1] = (cs[:-2] + 2 * cs[1:-1] + cs[2:]) / 4.0
        return mids, cs

    def centre(self, bone, t):
        mids, cs = self.centres[bone]
        t = np.clip(t, mids[0], mids[-1])
        return np.stack([np.interp(t, mids, cs[:, k]) for k in range(3)], axis=-1)


def _rotate(v, axis, angle):
    """Rodrigues rotation of vectors v (N x 3) about unit `axis` by angles (N or scalar)."""
    angle = np.broadcast_to(np.asarray(angle, float), v.shape[:1])[:, None]
    k = np.broadcast_to(axis, v.shape)
    return (v * np.cos(angle) + np.cross(k, v) * np.sin(angle)
            + k * (np.einsum("ij,ij->i", k, v)[:, None]) * (1 - np.cos(angle)))


def apply(d, frame, points, bone):
    """The deformed positions of `points` (N x 3) of bone "radius" or "ulna" under deformation
    `d` in `frame` (a PairFrame of the undeformed forearm)."""
    p = np.array(points, float, copy=True)
    ax = frame.axis
    t = frame.t(p)
    centre = frame.centre(bone, t)
    radial = p - centre
    radial -= np.outer(radial @ ax, ax)                  # perpendicular to the axis
    along = p - radial
    # 1. section scaling, 2. bumps (radially, about the centreline)
    rlen = np.linalg.norm(radial, axis=1)
    unit = radial / np.maximum(rlen, 1e-12)[:, None]
    scale = np.full(len(p), d.section_scale)
    e1, e2 = frame.across, frame.normal
    ang = np.arctan2(unit @ e2, unit @ e1)
    for b, t0, a0, amp, sigma in d.bumps:
        if b != bone:
            continue
        dz = (t - t0) * frame.length
        da = np.angle(np.exp(1j * (ang - a0)))
        w = np.exp(-0.5 * (dz / sigma) ** 2 - 0.5 * (da / 0.9) ** 2)
        scale = scale + amp * w / np.maximum(rlen, 1.0)
    radial = radial * scale[:, None]
    # 3. torsion about the centreline
    radial = _rotate(radial, ax, d.torsion * (t - 0.5))
    p = along + radial
    # 4. bowing of the centreline, in the plane turned by bow_angle from the across direction
    bow_dir = np.cos(d.bow_angle) * frame.across + np.sin(d.bow_angle) * frame.normal
    amp = d.radius_bow if bone == "radius" else d.ulna_bow
    p = p + np.outer(amp * np.sin(np.pi * np.clip(t, 0.0, 1.0)), bow_dir)
    # 5. length: heights about the distal end
    stretch = d.length_scale * (d.ulna_length_ratio if bone == "ulna" else 1.0)
    h = (p @ ax) - frame.base
    p = p + np.outer((stretch - 1.0) * h, ax)
    # 6. relative pose of the radius: about the rotation axis, moved by the offset
    if bone == "radius":
        origin = frame.rot_origin + (stretch - 1.0) * ((frame.rot_origin @ ax) - frame.base) * ax
        p = origin + _rotate(p - origin, frame.rot_axis, d.pronation)
        off = np.asarray(d.radius_offset, float)
        p = p + (off - (off @ ax) * ax)
    return p
