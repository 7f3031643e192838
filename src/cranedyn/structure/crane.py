"""Parametric flat-top tower crane lattice; the defaults give the paper's T8063.

Coordinates (docs/model.md): origin at the mast base centre, x along the jib (positive
towards the jib tip), z up, y out of the working plane; SI units. The jib root is at
the mast axis: the jib's trolley coordinate x is measured from the slewing axis.

Layout (see docs/structure.md for the reasoning behind every size):

* mast: square lattice, width ``mast_width``, four chords at the corners, a
  horizontal frame at every panel level, one zig-zag diagonal per face per panel,
  and a plan diagonal (diaphragm) at every mast-section joint; fixed at its base.
  The lower ``mast_lower_fraction`` of the height uses the heavier 'reinforced' chords.
* head (slewing unit, turntable): a stiff box-section cube of height ``head_height``
  on the mast top; its top frame carries the jib and counter-jib bottom chords.
* jib: triangular section, two bottom chords (the trolley runs on them) at
  y = +-jib_width/2 and one top chord at y = 0, jib_height above; a frame (bottom
  strut + two inclined posts) at every panel point, zig-zag diagonals in the two side
  faces and in the bottom face. Chord sizes step down in zones along the jib.
* counter-jib: the same triangular layout towards -x, counterweight blocks lumped at
  the bottom chord nodes of its last two frames, the hoist winch near its root.
* cab: the driver's cab hangs at the side (-y) of the head on a small frame; its mass
  is lumped at the cab node.

Chords are split into ``chord_subdivisions`` elements per panel (the braces meet the
chords at panel points only), which gives the chords their own bending between panel
points and makes the trolley track finer.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field, fields, replace

import numpy as np

from ..constants import G
from .chart import T8063_CHART, LoadChart
from .material import Q345, Material
from .model import StructureModel, Track
from .sections import Section, angle, box, circular_hollow, solid_round

G_ACC = G

#: Member sizes [m]: ('chs', D, t), ('box', h, b, tw, tf), ('angle', b, t), ('solid_round', D).
T8063_SIZES: dict[str, tuple] = {
    # mast: square tubes at the corners (heavier 'reinforced' sections in the lower part)
    "mast_chord_lower": ("box", 0.35, 0.35, 0.036, 0.036),
    "mast_chord_upper": ("box", 0.35, 0.35, 0.030, 0.030),
    "mast_diagonal": ("angle", 0.160, 0.014),
    "mast_horizontal": ("angle", 0.125, 0.010),
    "mast_plan": ("angle", 0.090, 0.008),
    # head / slewing unit: welded boxes, much stiffer than the lattice around them
    "head_post": ("box", 0.50, 0.50, 0.025, 0.025),
    "head_beam": ("box", 0.50, 0.40, 0.020, 0.025),
    "head_brace": ("box", 0.30, 0.30, 0.016, 0.016),
    # jib chords, zone 1 (root) .. zone 4 (tip)
    "jib_top_1": ("chs", 0.325, 0.032),
    "jib_top_2": ("chs", 0.299, 0.028),
    "jib_top_3": ("chs", 0.245, 0.018),
    "jib_top_4": ("chs", 0.168, 0.010),
    "jib_bottom_1": ("chs", 0.299, 0.030),
    "jib_bottom_2": ("chs", 0.245, 0.020),
    "jib_bottom_3": ("chs", 0.194, 0.014),
    "jib_bottom_4": ("chs", 0.140, 0.008),
    "jib_diagonal": ("chs", 0.089, 0.006),
    "jib_post": ("chs", 0.076, 0.005),
    "jib_strut": ("chs", 0.076, 0.005),
    "jib_bottom_diagonal": ("solid_round", 0.040),
    # counter-jib
    "cj_top": ("chs", 0.245, 0.022),
    "cj_bottom": ("chs", 0.194, 0.016),
    "cj_diagonal": ("chs", 0.089, 0.006),
    "cj_post": ("chs", 0.076, 0.005),
    "cj_strut": ("chs", 0.076, 0.005),
    "cj_bottom_diagonal": ("solid_round", 0.040),
    # cab hanger frame
    "cab_frame": ("box", 0.20, 0.20, 0.010, 0.010),
    # tie between the jib and counter-jib top chords across the head
    "top_tie": ("chs", 0.325, 0.032),
}


@dataclass(frozen=True, kw_only=True)
class TowerCraneParams:
    """Parameters of the flat-top crane generator (SI units: m, kg, N).

    Geometry: lengths [m]; panel lengths are targets (rounded to fit the member).
    Masses [kg] are lumped at nodes; ``counterweight`` is a weight [N].
    ``sizes`` maps member role -> section spec (see ``T8063_SIZES``).
    ``jib_zones`` are the x [m] where the jib chords step down to the next size.
    """

    name: str = "T8063"
    jib_length: float = 80.0  # jib tip x [m] (max working radius)
    counter_jib_length: float = 22.0  # counter-jib end at x = -22 m
    mast_height: float = 66.0  # mast base to mast top (slewing ring seat) [m]
    mast_width: float = 2.0  # square mast, chord centre to centre [m]
    mast_panel: float = 1.5  # bracing panel height [m] (3 m mast sections, 2 panels)
    mast_section_length: float = 3.0  # plan diagonals at these joints [m]
    mast_lower_fraction: float = 0.5  # share of the height with the reinforced chords
    head_height: float = 2.0  # mast top to jib bottom chords [m]
    jib_width: float = 1.8  # bottom chord spacing [m]
    jib_height: float = 2.4  # bottom chords to top chord [m]
    jib_panel: float = 1.8  # jib panel length [m]
    jib_zones: tuple = (20.0, 40.0, 60.0)
    cj_width: float = 1.8  # counter-jib bottom chord spacing [m] (= jib_width: chords run through)
    cj_height: float = 1.8
    cj_panel: float = 1.75
    chord_subdivisions: int = 2  # elements per chord per panel
    counterweight: float = 100e3  # [N], on the last ``counterweight_frames`` counter-jib frames
    counterweight_blocks: int = 4  # number of ballast blocks (data: block mass = total / blocks)
    counterweight_frames: int = 2  # the blocks sit on the last n frames' bottom chord nodes
    winch_mass: float = 3000.0  # hoist winch [kg] at x = winch_x on the counter-jib
    winch_x: float = -5.0
    slewing_mass: float = 2500.0  # slewing mechanism, ring, cabinet [kg] on the head top
    cab_mass: float = 1500.0  # driver's cab [kg]
    cab_offset: tuple = (
        0.6,
        -1.2,
        1.0,
    )  # cab node relative to the head's front-left corner at the mast top [m]
    material: Material = Q345
    sizes: Mapping[str, tuple] = field(default_factory=lambda: dict(T8063_SIZES))
    load_chart: LoadChart = T8063_CHART  # rated payload against radius (crane data)
    p_delta: bool = False  # second order: K_G of the static axial forces in the reduced model

    def validate(self) -> None:
        """Raise ValueError naming the bad field and its allowed range."""
        pos = [
            "jib_length",
            "counter_jib_length",
            "mast_height",
            "mast_width",
            "mast_panel",
            "head_height",
            "jib_width",
            "jib_height",
            "jib_panel",
            "cj_width",
            "cj_height",
            "cj_panel",
            "mast_section_length",
        ]
        for f in pos:
            if not getattr(self, f) > 0:
                raise ValueError(f"{f} must be > 0 [m], got {getattr(self, f)}")
        if not 1 <= int(self.chord_subdivisions) <= 8:
            raise ValueError(
                f"chord_subdivisions must be an integer in 1..8, got {self.chord_subdivisions}"
            )
        if not 0 <= self.mast_lower_fraction <= 1:
            raise ValueError(
                f"mast_lower_fraction must be in [0, 1], got {self.mast_lower_fraction}"
            )
        if not 1 <= int(self.counterweight_blocks) <= 100:
            raise ValueError(
                f"counterweight_blocks must be an integer in 1..100, got {self.counterweight_blocks}"
            )
        n_cj = max(1, round((self.counter_jib_length - self.mast_width / 2) / self.cj_panel))
        if not 1 <= int(self.counterweight_frames) <= n_cj:
            raise ValueError(
                f"counterweight_frames must be an integer in 1..{n_cj} (the counter-jib's "
                f"frames beyond its root), got {self.counterweight_frames}"
            )
        for f in ("counterweight", "winch_mass", "slewing_mass", "cab_mass"):
            if getattr(self, f) < 0:
                raise ValueError(f"{f} must be >= 0, got {getattr(self, f)}")
        if self.jib_width > self.mast_width or self.cj_width > self.mast_width:
            raise ValueError(
                "jib_width and cj_width must be <= mast_width (the chords sit on the head frame)"
            )
        if self.jib_length <= self.mast_width or self.counter_jib_length <= self.mast_width:
            raise ValueError(
                "jib_length and counter_jib_length must exceed mast_width/2 + one panel"
            )
        if not -self.counter_jib_length <= self.winch_x <= -self.mast_width / 2:
            raise ValueError(
                f"winch_x must be in [-counter_jib_length, -mast_width/2], got {self.winch_x}"
            )
        missing = set(T8063_SIZES) - set(self.sizes)
        if missing:
            raise ValueError(
                f"sizes lacks roles {sorted(missing)}; allowed roles: {sorted(T8063_SIZES)}"
            )
        for role, spec in self.sizes.items():
            make_section(role, spec, self.material.nu)


#: The paper's crane (Yu & Li 2025): 80 m jib, 22 m counter-jib, 66 m hook height, 100 kN counterweight.
T8063 = TowerCraneParams()


def make_section(name: str, spec: tuple, nu: float = 0.3) -> Section:
    """A Section from a spec tuple ('chs', D, t) | ('solid_round', D) | ('box', h, b, tw[, tf]) | ('angle', b, t)."""
    kinds: dict[str, Callable[..., Section]] = {
        "chs": circular_hollow,
        "solid_round": solid_round,
        "box": box,
        "angle": angle,
    }
    if not spec or spec[0] not in kinds:
        raise ValueError(f"section {name!r}: kind must be one of {sorted(kinds)}, got {spec!r}")
    args = [float(v) for v in spec[1:]]
    if spec[0] in ("chs", "solid_round"):
        return kinds[spec[0]](name, *args, nu=nu)
    return kinds[spec[0]](name, *args)


class _Builder:
    """Accumulates nodes and elements; merges coincident nodes (1 mm)."""

    def __init__(self):
        self.X: list = []
        self.key: dict = {}
        self.el: list = []
        self.sec: list = []
        self.vxz: list = []
        self.grp: list = []

    def node(self, p) -> int:
        k = tuple(np.round(np.asarray(p, float) * 1000).astype(int))
        if k not in self.key:
            self.key[k] = len(self.X)
            self.X.append(np.asarray(p, float))
        return self.key[k]

    def member(self, a: int, b: int, sec: str, grp: str, n: int = 1, vecxz=None) -> list[int]:
        """Member a->b in n elements; returns the node ids along it."""
        pa, pb = self.X[a], self.X[b]
        ids = [a] + [self.node(pa + (pb - pa) * k / n) for k in range(1, n)] + [b]
        ex = (pb - pa) / np.linalg.norm(pb - pa)
        if vecxz is None:  # local z as close to global z as possible; global x for vertical members
            vecxz = (0.0, 0.0, 1.0) if abs(ex[2]) < 0.9 else (1.0, 0.0, 0.0)
        for i, j in itertools.pairwise(ids):
            self.el.append((i, j))
            self.sec.append(sec)
            self.vxz.append(tuple(vecxz))
            self.grp.append(grp)
        return ids


def _arm(
    B: _Builder,
    p: TowerCraneParams,
    sign: int,
    x0: float,
    length: float,
    width: float,
    height: float,
    panel: float,
    z0: float,
    prefix: str,
    grp: str,
    zone_of,
):
    """A triangular lattice arm from x = sign*x0 to x = sign*length. Returns frame node ids
    [(left, right, top), ...], the bottom chord node lists (left, right) and their element ids."""
    n = max(1, round((length - x0) / panel))
    xs = x0 + (length - x0) * np.arange(n + 1) / n
    frames = [
        (
            B.node((sign * x, -width / 2, z0)),
            B.node((sign * x, width / 2, z0)),
            B.node((sign * x, 0.0, z0 + height)),
        )
        for x in xs
    ]
    ns = int(p.chord_subdivisions)
    left, right, left_el, right_el = [frames[0][0]], [frames[0][1]], [], []
    for i in range(n):
        (l0, r0, t0), (l1, r1, t1) = frames[i], frames[i + 1]
        xm = 0.5 * (xs[i] + xs[i + 1])
        top, bot = zone_of(xm)
        e0 = len(B.el)
        left += B.member(l0, l1, bot, grp, ns)[1:]
        left_el += list(range(e0, len(B.el)))
        e0 = len(B.el)
        right += B.member(r0, r1, bot, grp, ns)[1:]
        right_el += list(range(e0, len(B.el)))
        B.member(t0, t1, top, grp, ns)
        # side faces: zig-zag (Warren) diagonals; bottom face: zig-zag diagonal
        if i % 2 == 0:
            B.member(l0, t1, prefix + "diagonal", grp)
            B.member(r0, t1, prefix + "diagonal", grp)
            B.member(l0, r1, prefix + "bottom_diagonal", grp)
        else:
            B.member(t0, l1, prefix + "diagonal", grp)
            B.member(t0, r1, prefix + "diagonal", grp)
            B.member(r0, l1, prefix + "bottom_diagonal", grp)
    for i, (l, r, t) in enumerate(frames):
        if i == 0:
            # the root frame's bottom strut is the head beam; its posts belong to the arm
            B.member(l, t, prefix + "post", grp)
            B.member(r, t, prefix + "post", grp)
            continue
        B.member(l, r, prefix + "strut", grp)
        B.member(l, t, prefix + "post", grp)
        B.member(r, t, prefix + "post", grp)
    return frames, (left, right), (left_el, right_el), xs


def build_tower_crane(params: TowerCraneParams = T8063) -> StructureModel:
    """Generate the flat-top tower crane lattice model (see the module docstring)."""
    p = params
    p.validate()
    B = _Builder()
    a = p.mast_width / 2
    H = p.mast_height
    zj = H + p.head_height
    corners = [(a, a), (-a, a), (-a, -a), (a, -a)]

    # ---- mast ---------------------------------------------------------------------------
    nm = max(1, round(H / p.mast_panel))
    zs = H * np.arange(nm + 1) / nm
    lvl = [[B.node((cx, cy, z)) for cx, cy in corners] for z in zs]
    plan_every = max(1, round(p.mast_section_length / (H / nm)))
    ns = int(p.chord_subdivisions)
    for k in range(nm):
        lower = 0.5 * (zs[k] + zs[k + 1]) < p.mast_lower_fraction * H
        for c, (cx, cy) in enumerate(corners):
            # box chords with their faces parallel to the mast faces (local z = global x);
            # an angle chord would instead take vecxz along the inward plan diagonal
            # (-cx, -cy, 0), so that its bisector points to the mast axis
            spec = p.sizes["mast_chord_lower" if lower else "mast_chord_upper"]
            vxz = (-cx, -cy, 0.0) if spec[0] == "angle" else (1.0, 0.0, 0.0)
            B.member(
                lvl[k][c],
                lvl[k + 1][c],
                "mast_chord_lower" if lower else "mast_chord_upper",
                "mast",
                ns,
                vecxz=vxz,
            )
            c1 = (c + 1) % 4
            if k % 2 == 0:
                B.member(lvl[k][c], lvl[k + 1][c1], "mast_diagonal", "mast")
            else:
                B.member(lvl[k][c1], lvl[k + 1][c], "mast_diagonal", "mast")
    for k in range(1, nm + 1):
        for c in range(4):
            B.member(lvl[k][c], lvl[k][(c + 1) % 4], "mast_horizontal", "mast")
        if k % plan_every == 0 and k < nm:
            B.member(lvl[k][0], lvl[k][2], "mast_plan", "mast")
    top = lvl[nm]

    # ---- head (slewing unit) ------------------------------------------------------------
    htop = [B.node((cx, cy, zj)) for cx, cy in corners]
    for c in range(4):
        B.member(top[c], htop[c], "head_post", "head")
        B.member(top[c], htop[(c + 1) % 4], "head_brace", "head")
    B.member(top[0], top[2], "head_brace", "head")  # diaphragm on the slewing ring seat
    wj, wc = p.jib_width / 2, p.cj_width / 2
    jl, jr = B.node((a, -wj, zj)), B.node((a, wj, zj))
    cl, cr = B.node((-a, -wc, zj)), B.node((-a, wc, zj))
    # side beams (y = +-a) and end beams (x = +-a, split where the arm chords sit)
    B.member(htop[1], htop[0], "head_beam", "head")  # y = +a, from -x to +x
    B.member(htop[2], htop[3], "head_beam", "head")  # y = -a
    for chain in ([htop[3], jl, jr, htop[0]], [htop[2], cl, cr, htop[1]]):
        for u, v in itertools.pairwise(chain):
            B.member(u, v, "head_beam", "head")
    B.member(htop[0], htop[2], "head_brace", "head")  # plan diagonal of the turntable
    # arm bottom chords run through the head (the main girder of a flat-top crane)
    B.member(cl, jl, "head_beam", "head")
    B.member(cr, jr, "head_beam", "head")

    # ---- jib and counter-jib -------------------------------------------------------------
    zones = tuple(p.jib_zones)

    def jib_zone(x):
        z = 1 + int(np.searchsorted(np.asarray(zones), x))
        z = min(z, 4)
        return f"jib_top_{z}", f"jib_bottom_{z}"

    jf, (left, right), (left_el, right_el), _jxs = _arm(
        B,
        p,
        +1,
        a,
        p.jib_length,
        p.jib_width,
        p.jib_height,
        p.jib_panel,
        zj,
        "jib_",
        "jib",
        jib_zone,
    )
    cf, _, _, cxs = _arm(
        B,
        p,
        -1,
        a,
        p.counter_jib_length,
        p.cj_width,
        p.cj_height,
        p.cj_panel,
        zj,
        "cj_",
        "counter_jib",
        lambda x: ("cj_top", "cj_bottom"),
    )
    B.member(cf[0][2], jf[0][2], "top_tie", "head")  # top chords joined across the head
    # the root frames' top nodes braced down to all four turntable corners: the x-z
    # components of these struts take the top-chord pull of the jib (and counter-jib)
    # into the slewing unit, like the pinned tower-head frame of a real flat-top crane
    for c in range(4):
        B.member(htop[c], jf[0][2], "head_brace", "head")
        B.member(htop[c], cf[0][2], "head_brace", "head")

    # ---- cab -----------------------------------------------------------------------------
    off = np.asarray(p.cab_offset, float)
    cab = B.node((a + off[0], -a + off[1], H + off[2]))
    for attach in (top[3], htop[3], top[2], htop[2]):
        B.member(attach, cab, "cab_frame", "cab")

    # ---- masses, supports, named points, track -------------------------------------------
    pm: list = []
    labels: list = []
    cw = p.counterweight / G_ACC
    cw_nodes = [nd for k in range(1, int(p.counterweight_frames) + 1) for nd in cf[-k][:2]]
    pm += [(nd, cw / len(cw_nodes)) for nd in cw_nodes]
    labels += ["counterweight"] * len(cw_nodes)
    iw = int(np.argmin(np.abs(-cxs - p.winch_x)))
    pm += [(cf[iw][0], p.winch_mass / 2), (cf[iw][1], p.winch_mass / 2)]
    labels += ["winch"] * 2
    pm += [(nd, p.slewing_mass / 4) for nd in htop]
    labels += ["slewing"] * 4
    pm.append((cab, p.cab_mass))
    labels.append("cab")

    X = np.array(B.X)
    els = np.array(B.el)
    sections = {role: make_section(role, spec, p.material.nu) for role, spec in p.sizes.items()}
    used = set(B.sec)
    sections = {k: v for k, v in sections.items() if k in used}

    # the trolley runs on both bottom chords: a station is the centreline between them
    stations = np.column_stack([left, right])
    xs = X[stations[:, 0], 0]
    assert np.allclose(xs, X[stations[:, 1], 0])
    track = Track(
        x=xs,
        nodes=stations,
        weights=np.full(stations.shape, 0.5),
        chord_elements=np.column_stack([left_el, right_el]),
        description="centreline of the two jib bottom chords; wheels share the load equally",
    )
    named = {
        "jib_tip": ((jf[-1][0], jf[-1][1]), (0.5, 0.5)),
        "jib_tip_top": ((jf[-1][2],), (1.0,)),
        "jib_root": ((jf[0][0], jf[0][1]), (0.5, 0.5)),
        "mast_top": (tuple(top), (0.25,) * 4),
        "head_top": (tuple(htop), (0.25,) * 4),
        "cab": ((cab,), (1.0,)),
        "counter_jib_end": ((cf[-1][0], cf[-1][1]), (0.5, 0.5)),
    }
    supports = [(nd, (1,) * 6) for nd in lvl[0]]
    return StructureModel(
        X,
        els,
        B.sec,
        np.array(B.vxz),
        sections,
        material=p.material,
        supports=supports,
        point_masses=pm,
        named_points=named,
        element_group=tuple(B.grp),
        track=track,
        name=p.name,
        point_mass_labels=tuple(labels),
    )


def t8063(**overrides) -> StructureModel:
    """The T8063 model, with any ``TowerCraneParams`` field overridden by keyword.

    ``sizes`` overrides are merged into the default sizes (give only the roles to change).
    Raises ValueError naming an unknown field.
    """
    names = {f.name for f in fields(TowerCraneParams)}
    bad = set(overrides) - names
    if bad:
        raise ValueError(f"unknown T8063 parameter(s) {sorted(bad)}; allowed: {sorted(names)}")
    if "sizes" in overrides:
        overrides["sizes"] = {**T8063_SIZES, **overrides["sizes"]}
    return build_tower_crane(replace(T8063, **overrides))


#: The paper's stated values, first order (the paper's model is linear): the preset of
#: the paper's scenarios. Its ballast leaves 7 MN m on the mast and it fails its own
#: strength check inside the load chart (docs/structure.md, "Presets").
T8063_PAPER = T8063

#: Member sizes of the balanced T8063 (docs/structure.md, "Presets": the members over
#: their allowable in ``cranedyn structure check`` sized up; the mast kept, see there).
T8063_BALANCED_SIZES: dict[str, tuple] = {
    **T8063_SIZES,
    "head_beam": ("box", 0.50, 0.40, 0.025, 0.030),
    "jib_top_1": ("chs", 0.377, 0.040),
    "jib_bottom_1": ("chs", 0.325, 0.032),
    "jib_diagonal": ("chs", 0.102, 0.008),
    "cj_top": ("chs", 0.508, 0.050),
    "cj_bottom": ("chs", 0.356, 0.032),
    "cj_diagonal": ("chs", 0.140, 0.010),
    "cj_post": ("chs", 0.089, 0.006),
    "top_tie": ("chs", 0.508, 0.050),
}

#: The realistic T8063: ballast balanced (loaded and unloaded mast moments equal and
#: opposite: 8 blocks of 6.5 t = 52 t at x = -21.1 m), members sized to pass the strength
#: check over the load chart, second order (P-Delta) on.
T8063_BALANCED = replace(
    T8063,
    counterweight=8 * 6500.0 * G_ACC,
    counterweight_blocks=8,
    sizes=T8063_BALANCED_SIZES,
    p_delta=True,
)

PRESETS = {"T8063": T8063_BALANCED, "T8063-paper": T8063_PAPER}


def params_dict(p: TowerCraneParams) -> dict:
    """A JSON-friendly view of the parameters."""
    d = asdict(p)
    d["material"] = asdict(p.material)
    d["load_chart"] = asdict(p.load_chart)
    return d


def preset(name: str, **overrides) -> TowerCraneParams:
    """The named preset (``PRESETS``) with fields overridden; ValueError naming a bad name."""
    if name not in PRESETS:
        raise ValueError(f"unknown crane preset {name!r}; allowed: {sorted(PRESETS)}")
    names = {f.name for f in fields(TowerCraneParams)}
    bad = set(overrides) - names
    if bad:
        raise ValueError(f"unknown T8063 parameter(s) {sorted(bad)}; allowed: {sorted(names)}")
    return replace(PRESETS[name], **overrides)
