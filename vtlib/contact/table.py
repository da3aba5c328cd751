"""The dry-contact table: its FE build, its fast lookup, and K_d and K_c over the cam cycle.

``python -m vtlib.contact`` solves the FE contact of :mod:`vtlib.contact.fe` on a grid of
loads per unit width and cam radii and writes ``data/dry_contact_stiffness.csv``;
:class:`DryContactTable` interpolates it for the dynamics loop and continues it outside its
range by the analytic line-contact law (docs/model.md §5).
"""

from __future__ import annotations

import bisect
import hashlib
import math
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vtlib import _validate as val
from vtlib._paths import data_path
from vtlib.contact.fe import (
    CANDIDATE_ZONE,
    DEFAULT_GROWTH,
    DEFAULT_MESH_FRACTION,
    TANGENT_STEP,
    contact_geometry,
    contact_model,
    line_compliance,
)
from vtlib.ehl.reference import hertz_half_width
from vtlib.model import CamTappetGeometry, Material

TABLE_FILE = "dry_contact_stiffness.csv"

#: table loads span this force range on the case's cam width [N] (docs/model.md §5)
TABLE_FORCE_RANGE = (10.0, 10.0e3)
#: the table reaches down to at least this radius [m] (docs/model.md §5: R_min >= 4 mm)
MIN_TABLE_RADIUS = 4.0e-3
#: table points per decade, in load and in radius (one ratio for both, so that w R and with it
#: the Hertz half-width repeats along diagonals and one factorised mesh serves several points)
POINTS_PER_DECADE = 8

COLUMNS = (
    "load_per_length [N/m]",
    "radius [m]",
    "approach [m]",
    "stiffness_per_length [N/m^2]",
    "half_width [m]",
    "peak_pressure [Pa]",
    "approach_cam [m]",
    "approach_tappet [m]",
    "hertz_half_width [m]",
    "hertz_peak_pressure [Pa]",
)

# header keys that must match between a table and the case it serves
_GEOMETRY_KEYS = (
    ("cam E [Pa]", lambda g: g.cam_material.E),
    ("cam nu [-]", lambda g: g.cam_material.nu),
    ("tappet E [Pa]", lambda g: g.tappet_material.E),
    ("tappet nu [-]", lambda g: g.tappet_material.nu),
    ("base radius [m]", lambda g: g.base_radius),
    ("tappet face radius [m]", lambda g: g.tappet_face_radius),
    ("tappet thickness [m]", lambda g: g.tappet_thickness),
)


class TableRangeWarning(UserWarning):
    """A dry-contact lookup outside the FE table, continued by the analytic law."""


def table_radius_range(case=None):
    """Radii [m] the table must span, and where they come from.

    From the case's cam profile (``vtlib.cam.flat_tappet_kinematics``: R = r_b + s + s'') over
    the whole revolution, widened by 5% either side and down to at least
    :data:`MIN_TABLE_RADIUS` (so that a slightly sharper cam of the same family stays inside).

    Parameters
    ----------
    case : vtlib.case.Case or None  default ``vtlib.case.load_case()``
    """
    from vtlib.cam import flat_tappet_kinematics

    if case is None:
        from vtlib.case import load_case

        case = load_case()
    rb = case.train.cam_tappet.base_radius
    theta = np.linspace(0.0, 2.0 * np.pi, 7201)
    r = np.asarray(flat_tappet_kinematics(case.cam, rb, 1.0, theta).radius_of_curvature)
    lo = min(0.95 * float(r.min()), MIN_TABLE_RADIUS)
    hi = 1.05 * float(r.max())
    return (lo, hi), (
        f"case cam profile with base radius {rb:.6g} m: R from {r.min():.6g} to {r.max():.6g} m, "
        "table widened by 5% and to at least 4 mm"
    )


def _table_grid(cam_width, radius_range, force_range=TABLE_FORCE_RANGE):
    q = 10.0 ** (1.0 / POINTS_PER_DECADE)
    w_lo, w_hi = (f / cam_width for f in force_range)
    n_w = int(math.ceil(math.log(w_hi / w_lo) / math.log(q) - 1e-9)) + 1
    n_r = int(math.ceil(math.log(radius_range[1] / radius_range[0]) / math.log(q) - 1e-9)) + 1
    return w_lo * q ** np.arange(n_w), radius_range[0] * q ** np.arange(n_r)


def _geometry_source(train_or_geometry):
    """Where a table's bodies come from, for its header: the case's train file, or code."""
    obj = train_or_geometry
    if obj is None:
        from vtlib.case import load_case

        obj = load_case()
    origin = getattr(getattr(obj, "train", obj), "origin", None)
    if origin is None:
        return "a CamTappetGeometry given in code"
    return f"case: {Path(origin).name}, cam tappet geometry"


def build_table(
    geometry=None,
    path=None,
    mesh_fraction=DEFAULT_MESH_FRACTION,
    radius_range=None,
    progress=True,
    force_range=TABLE_FORCE_RANGE,
):
    """Compute the dry-contact table by FE and write it as CSV (``python -m vtlib.contact``).

    Parameters
    ----------
    geometry : see :func:`contact_geometry` (default: the default case)
    path : path or None  output file (default ``data/dry_contact_stiffness.csv``)
    mesh_fraction : float  element size at the contact over the Hertz half-width
    radius_range : (float, float) or None  [m]  default :func:`table_radius_range` of the case
        given, else of the default case
    progress : bool  show a progress bar
    force_range : (float, float)  [N]  on the geometry's cam width (default
        :data:`TABLE_FORCE_RANGE`)

    Returns
    -------
    pandas.DataFrame  the table (columns :data:`COLUMNS`)
    """
    import pandas as pd

    from vtlib import __version__

    g = contact_geometry(geometry)
    if radius_range is None:
        # the cam of the case given, else the default case's
        radius_range, radius_note = table_radius_range(
            geometry if hasattr(geometry, "cam") else None
        )
    else:
        radius_note = "given by the caller"
    lo_f = val.positive("force_range[0]", force_range[0], "N")
    hi_f = val.positive("force_range[1]", force_range[1], "N")
    if not hi_f > lo_f:
        raise ValueError(f"force_range must be increasing [N], got {force_range!r}")
    r_lo = val.positive("radius_range[0]", radius_range[0], "m")
    r_hi = val.positive("radius_range[1]", radius_range[1], "m")
    if not r_hi > r_lo:
        raise ValueError(f"radius_range must be increasing [m], got {radius_range!r}")
    loads, radii = _table_grid(g.cam_width, (r_lo, r_hi), (lo_f, hi_f))
    rows = []
    diagonals = range(loads.size + radii.size - 1)
    if progress:
        from tqdm import tqdm

        diagonals = tqdm(diagonals, desc="dry contact table (meshes)")
    for k in diagonals:
        pairs = [(i, k - i) for i in range(loads.size) if 0 <= k - i < radii.size]
        i0, j0 = pairs[0]
        b = hertz_half_width(loads[i0], radii[j0], g.e_prime)
        model = contact_model(mesh_fraction * b, CANDIDATE_ZONE * b, g)
        for i, j in pairs:
            r = model.solve(loads[i], radii[j])
            rows.append(
                (
                    r.load_per_length,
                    r.radius,
                    r.approach,
                    r.stiffness_per_length,
                    r.half_width,
                    r.peak_pressure,
                    r.approach_cam,
                    r.approach_tappet,
                    r.hertz_half_width,
                    r.hertz_peak_pressure,
                )
            )
    frame = pd.DataFrame(rows, columns=list(COLUMNS))
    frame = frame.sort_values(["radius [m]", "load_per_length [N/m]"]).reset_index(drop=True)
    header = [
        "dry cam-tappet contact: FE contact analysis (scikit-fem, plane strain, per unit width)",
        f"vtlib version: {__version__}",
        "built by: python -m vtlib.contact",
        "method: P2 triangles, graded Delaunay meshes; surface compliances from one sparse LU "
        "per body; contact as a linear complementarity problem (hat-weighted gap, active set, "
        "load balance); k = dw/d(delta) by central difference, w (1 +- "
        f"{TANGENT_STEP})",
        f"mesh fraction (element size / Hertz half-width): {mesh_fraction:.6g}",
        f"candidate zone (/ Hertz half-width): {CANDIDATE_ZONE:.6g}",
        f"element growth: {DEFAULT_GROWTH:.6g}",
        "cam body: disc of radius = cam reference depth about the cam axis, held on its "
        "horizontal diameter; surface gap of the local radius R",
        "tappet body: plate of half-width = face radius and depth = body thickness, back face "
        "held flat (frictionless)",
        "reference points: cam axis (at the cam reference depth below the contact) and the "
        "tappet's back face; approach [m] = delta_d between them",
        f"cam reference depth [m]: {g.base_radius:.9g}",
        f"load range: {lo_f:g} to {hi_f:g} N on a cam width "
        f"of {g.cam_width:.6g} m; {POINTS_PER_DECADE} points per decade",
        f"radius range: {radius_note}",
        f"geometry source: {_geometry_source(geometry)}",
    ]
    header += [f"{key}: {get(g):.9g}" for key, get in _GEOMETRY_KEYS]
    cells = frame.to_csv(index=False, float_format="%.9g", lineterminator="\n")
    n_w, n_r = frame["load_per_length [N/m]"].nunique(), frame["radius [m]"].nunique()
    header += [f"grid: {n_w} loads x {n_r} radii", f"cells sha256: {_cells_hash(cells)}"]
    out = Path(path) if path is not None else data_path(TABLE_FILE)
    # a temporary file beside it, renamed when whole: an interrupt leaves the old table
    part = out.with_name(out.name + ".part")
    part.write_text("".join(f"# {line}\n" for line in header) + cells, encoding="utf-8")
    part.replace(out)
    return frame


def _cells_hash(cells):
    """SHA-256 of the table's column row and cells as written (line ends normalised)."""
    return hashlib.sha256(cells.replace("\r\n", "\n").encode("utf-8")).hexdigest()


@dataclass(frozen=True)
class DryContactTable:
    """The FE dry-contact table, ready for fast lookups.

    Interpolation is bilinear in (ln w, ln R) of the secant compliance delta/w and the tangent
    compliance 1/k, both of which are close to linear in ln w and ln R (the line-contact law
    is w times a constant minus a multiple of ln b, b ~ sqrt(w R)). Outside the table the
    analytic law (:func:`analytic_line_contact`) continues it, offset to meet the table at
    its edge, with a :class:`TableRangeWarning`.

    Attributes
    ----------
    ln_load : tuple  ln of the tabulated loads per unit width [ln(N/m)]
    ln_radius : tuple  ln of the tabulated radii [ln(m)]
    secant : tuple of tuples  delta/w [m/(N/m)], indexed [radius][load]
    tangent : tuple of tuples  1/k = d(delta)/dw [m/(N/m)], indexed [radius][load]
    geometry : CamTappetGeometry  the bodies and materials the table was built for (its cam
        width 1 m: the table is per unit width)
    header : dict  the table's header lines (key: value)
    """

    ln_load: tuple
    ln_radius: tuple
    secant: tuple
    tangent: tuple
    geometry: CamTappetGeometry
    header: dict

    def _interp(self, ln_w, ln_r):
        lw, lr = self.ln_load, self.ln_radius
        i = min(max(bisect.bisect_right(lw, ln_w) - 1, 0), len(lw) - 2)
        j = min(max(bisect.bisect_right(lr, ln_r) - 1, 0), len(lr) - 2)
        tw = (ln_w - lw[i]) / (lw[i + 1] - lw[i])
        tr = (ln_r - lr[j]) / (lr[j + 1] - lr[j])
        s0, s1, t0, t1 = self.secant[j], self.secant[j + 1], self.tangent[j], self.tangent[j + 1]
        a, b_ = 1.0 - tw, 1.0 - tr
        sec = b_ * (a * s0[i] + tw * s0[i + 1]) + tr * (a * s1[i] + tw * s1[i + 1])
        tan = b_ * (a * t0[i] + tw * t0[i + 1]) + tr * (a * t1[i] + tw * t1[i + 1])
        return sec, tan

    def compliances(self, load_per_length, radius):
        """Secant delta/w and tangent d(delta)/dw [m/(N/m)] at one point, and whether it is
        inside the table. Outside: the analytic law, offset to meet the table's edge."""
        lw, lr = self.ln_load, self.ln_radius
        ln_w, ln_r = math.log(load_per_length), math.log(radius)
        cw = min(max(ln_w, lw[0]), lw[-1])
        cr = min(max(ln_r, lr[0]), lr[-1])
        sec, tan = self._interp(cw, cr)
        if cw == ln_w and cr == ln_r:
            return sec, tan, True
        # the analytic law (line_contact_compliances) is linear in ln w and ln R: each body
        # adds c [2 ln(4 d/b) - 1] (secant) and c [2 ln(4 d/b) - 2] (tangent), 2 ln b = ln w +
        # ln R + const, so both fall by (c_cam + c_tappet) per unit of ln w and of ln R
        g = self.geometry
        slope = line_compliance(g.cam_material) + line_compliance(g.tappet_material)
        shift = -slope * ((ln_w - cw) + (ln_r - cr))
        sec, tan = float(sec + shift), float(tan + shift)
        if tan <= 0.0 or sec <= 0.0:
            raise ValueError(
                f"load_per_length {load_per_length!r} N/m with radius {radius!r} m is beyond "
                "where the analytic line-contact law holds for these bodies (contact width "
                "comparable to the body size)"
            )
        return sec, tan, False

    def approach(self, force, radius, width, lift=0.0):
        """Dry approach and tangent stiffness for scalars (the dynamics loop's call).

        Parameters
        ----------
        force : float  [N]  contact force (>= 0; 0 gives (0, 0))
        radius : float  [m]  cam radius of curvature at the contact (> 0)
        width : float  [m]  cam width (> 0)
        lift : float  [m]  tappet lift s (>= 0). The table's cam reference is the cam axis at
            the base radius r_b below the contact; during the event it lies r_b + s below.
            A lift moves the reference there by the far-field term of Johnson's cylinder,
            w (1 - nu^2)/(pi E) 2 ln((r_b + s)/r_b), exact for b << r_b (tested against FE
            solves with that reference depth). The default 0 keeps the table's reference.

        Returns
        -------
        (delta_d [m], K_d [N/m])
        """
        if not (0.0 <= force < math.inf):
            raise ValueError(f"force must be finite and >= 0 [N], got {force!r} N")
        if not (0.0 < radius < math.inf):
            raise ValueError(f"radius must be finite and > 0 [m], got {radius!r} m")
        if not (0.0 < width < math.inf):
            raise ValueError(f"width must be finite and > 0 [m], got {width!r} m")
        if not (0.0 <= lift < math.inf):
            raise ValueError(f"lift must be finite and >= 0 [m], got {lift!r} m")
        if force == 0.0:
            return 0.0, 0.0
        w = force / width
        sec, tan, inside = self.compliances(w, radius)
        if lift > 0.0:
            g = self.geometry
            shift = 2.0 * line_compliance(g.cam_material) * math.log1p(lift / g.base_radius)
            sec += shift
            tan += shift
        if not inside:
            self._warn_outside(stacklevel=3)
        return w * sec, width / tan

    def _warn_outside(self, stacklevel):
        # one constant text, so that the default filter shows it once per call site and a
        # dynamics loop at light loads is not flooded
        lo, hi = self.load_range
        r_lo, r_hi = self.radius_range
        warnings.warn(
            "dry contact lookup outside the FE table (loads per width "
            f"{lo:.4g} to {hi:.4g} N/m, radii {r_lo:.4g} to {r_hi:.4g} m): continued by "
            "the analytic line-contact law",
            TableRangeWarning,
            stacklevel=stacklevel,
        )

    def force_at(self, delta, radius, width, lift=0.0, rtol=1e-10, max_iter=50):
        """Inverse of :meth:`approach`: the force [N] and K_d [N/m] at a dry approach [m].

        Newton on ln F (delta_d(F) is increasing and close to F times a logarithm, so a few
        steps suffice); delta <= 0 gives (0, 0). Raises RuntimeError with the residual if it
        does not converge.
        """
        if not (-math.inf < delta < math.inf):
            raise ValueError(f"delta must be finite [m], got {delta!r} m")
        if delta <= 0.0:
            return 0.0, 0.0
        # first guess from the table's middle stiffness
        mid = 0.5 * (self.ln_load[0] + self.ln_load[-1])
        mid_r = 0.5 * (self.ln_radius[0] + self.ln_radius[-1])
        f = delta * width / self._interp(mid, mid_r)[1]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", TableRangeWarning)
            for _ in range(max_iter):
                d, k = self.approach(f, radius, width, lift)
                step = (delta - d) * k / f  # d(ln F) = K d(delta) / F
                f *= math.exp(max(min(step, 2.0), -2.0))
                if abs(step) < rtol:
                    break
            else:
                raise RuntimeError(
                    f"force_at did not converge for delta {delta!r} m: relative step {step:.3g}"
                )
            d, k = self.approach(f, radius, width, lift)
        if not self.compliances(f / width, radius)[2]:
            self._warn_outside(stacklevel=2)
        return f, k

    @property
    def load_range(self):
        """(lowest, highest) tabulated load per unit width [N/m]."""
        return math.exp(self.ln_load[0]), math.exp(self.ln_load[-1])

    @property
    def radius_range(self):
        """(smallest, largest) tabulated radius [m]."""
        return math.exp(self.ln_radius[0]), math.exp(self.ln_radius[-1])


_REBUILD = "rebuild it with `python -m vtlib.contact`"


def _read_table(path):
    """(header, frame) of a table file, its cells checked against the header's checksum."""
    import io

    import pandas as pd

    path = val.path("path", path)
    where = f"dry contact table {str(path)!r}"
    if not path.is_file():
        raise ValueError(f"{where} does not exist; {_REBUILD}")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as err:
        raise ValueError(f"{where} is not a UTF-8 text CSV ({err.reason}); {_REBUILD}") from None
    lines = text.splitlines(keepends=True)
    n_header = next((i for i, line in enumerate(lines) if not line.startswith("#")), len(lines))
    header = {}
    for line in lines[:n_header]:
        key, sep, value = line[1:].strip().partition(": ")
        if sep:
            header[key] = value
    cells = "".join(lines[n_header:])
    try:
        frame = pd.read_csv(io.StringIO(cells))
    except (pd.errors.ParserError, pd.errors.EmptyDataError) as err:
        raise ValueError(f"{where} is not a readable CSV ({err}); {_REBUILD}") from None
    missing = [c for c in COLUMNS if c not in frame.columns]
    if missing:
        raise ValueError(f"{where} lacks columns {missing}; {_REBUILD}")
    try:  # every cell a finite number, named by row and column otherwise
        for column in COLUMNS:
            val.table_column(frame, column, where)
    except ValueError as err:
        raise ValueError(f"{err}; {_REBUILD}") from None
    if "cells sha256" not in header:
        raise ValueError(f"{where} has no 'cells sha256' line in its header; {_REBUILD}")
    if _cells_hash(cells) != header["cells sha256"]:
        raise ValueError(
            f"{where}: its cells do not match the checksum in its header (edited, emptied or "
            f"cut short); {_REBUILD}"
        )
    return header, frame


def load_dry_contact_table(path=None) -> DryContactTable:
    """Read the committed dry-contact table (no check against a case: see
    :func:`dry_contact_table`)."""
    path = data_path(TABLE_FILE) if path is None else path
    header, frame = _read_table(path)
    w = np.unique(frame["load_per_length [N/m]"].to_numpy())
    r = np.unique(frame["radius [m]"].to_numpy())
    grid = f"{w.size} loads x {r.size} radii"
    if w.size * r.size != len(frame) or w.size < 2 or r.size < 2 or header.get("grid") != grid:
        raise ValueError(
            f"dry contact table {str(path)!r} is not the full load x radius grid its header "
            f"states ({header.get('grid')!r}): it holds {len(frame)} rows over {grid}; {_REBUILD}"
        )
    for column in ("load_per_length [N/m]", "radius [m]", "approach [m]",
                   "stiffness_per_length [N/m^2]"):  # fmt: skip
        val.positive_array(f"dry contact table {str(path)!r} column {column!r}", frame[column])
    frame = frame.sort_values(["radius [m]", "load_per_length [N/m]"])
    wl = frame["load_per_length [N/m]"].to_numpy().reshape(r.size, w.size)
    sec = frame["approach [m]"].to_numpy().reshape(r.size, w.size) / wl
    tan = 1.0 / frame["stiffness_per_length [N/m^2]"].to_numpy().reshape(r.size, w.size)
    try:
        vals = {key: float(header[key]) for key, _ in _GEOMETRY_KEYS}
    except (KeyError, ValueError) as err:
        raise ValueError(f"dry contact table {str(path)!r}: header lacks {err}") from None
    geometry = CamTappetGeometry(
        base_radius=vals["base radius [m]"],
        cam_width=1.0,
        tappet_face_radius=vals["tappet face radius [m]"],
        tappet_thickness=vals["tappet thickness [m]"],
        cam_material=Material(E=vals["cam E [Pa]"], nu=vals["cam nu [-]"]),
        tappet_material=Material(E=vals["tappet E [Pa]"], nu=vals["tappet nu [-]"]),
    )
    return DryContactTable(
        ln_load=tuple(np.log(w).tolist()),
        ln_radius=tuple(np.log(r).tolist()),
        secant=tuple(tuple(row) for row in sec.tolist()),
        tangent=tuple(tuple(row) for row in tan.tolist()),
        geometry=geometry,
        header=header,
    )


def dry_contact_table(train_or_geometry=None, path=None) -> DryContactTable:
    """The fast dry-contact table object for a case (contract: ``.approach(force, radius,
    width) -> (delta_d, K_d)``, scalars).

    Refuses (ValueError) a case whose materials or body dimensions differ from those the
    table was built for.

    Parameters
    ----------
    train_or_geometry : see :func:`contact_geometry` (default: the default case)
    path : path or None  table file (default ``data/dry_contact_stiffness.csv``)
    """
    table = load_dry_contact_table(path)
    g = contact_geometry(train_or_geometry)
    wrong = []
    for key, get in _GEOMETRY_KEYS:
        want, have = get(g), get(table.geometry)
        if not math.isclose(want, have, rel_tol=1e-6):
            wrong.append(f"{key} case {want:.6g}, table {have:.6g}")
    if wrong:
        raise ValueError(
            "the dry contact table was built for other materials or bodies than this case ("
            + "; ".join(wrong)
            + "): rebuild it for the case with `python -m vtlib.contact` (or "
            "vtlib.contact.build_table(geometry, path))"
        )
    return table


def dry_contact_approach(force, radius, width, table=None, lift=0.0):
    """Dry approach delta_d [m] and tangent stiffness K_d [N/m] from the FE table.

    Parameters
    ----------
    force : float or array  [N]  contact force, >= 0
    radius : float or array  [m]  cam radius of curvature at the contact, > 0
    width : float  [m]  cam (contact) width, > 0
    table : DryContactTable or None  default: :func:`dry_contact_table` of the default case
    lift : float or array  [m]  tappet lift: cam reference at r_b + lift instead of r_b
        (see :meth:`DryContactTable.approach`)

    Returns
    -------
    (delta_d, K_d) : floats or arrays  [m], [N/m]
    """
    F = np.asarray(force, dtype=float)
    if not np.all(np.isfinite(F)) or np.any(F < 0.0):
        val.non_negative("force", F.ravel()[~(np.isfinite(F.ravel()) & (F.ravel() >= 0))][0], "N")
    R = val.positive_array("radius", radius, "m")
    L = val.positive("width", width, "m")
    S = np.asarray(lift, dtype=float)
    if not np.all(np.isfinite(S)) or np.any(S < 0.0):
        raise ValueError(f"lift must be finite and >= 0 [m], got {val._fmt(S)}")
    table = dry_contact_table() if table is None else table
    F, R, S = np.broadcast_arrays(F, R, S)
    delta = np.empty(F.shape)
    K = np.empty(F.shape)
    for idx in np.ndindex(F.shape):
        delta[idx], K[idx] = table.approach(float(F[idx]), float(R[idx]), L, float(S[idx]))
    if delta.ndim == 0:
        return float(delta), float(K)
    return delta, K


def dry_contact_stiffness(force, radius, width, table=None, lift=0.0):
    """Tangent dry contact stiffness K_d = dF/d(delta_d) [N/m] from the FE table
    (see :func:`dry_contact_approach`)."""
    return dry_contact_approach(force, radius, width, table, lift)[1]


def combined_stiffness(k_oil, k_dry):
    """Series combination K_c = K_oil K_d / (K_oil + K_d) [N/m] (docs/model.md §5).

    Either may be ``inf`` (a rigid member: the other is returned) or 0 (the result is 0).

    Parameters
    ----------
    k_oil, k_dry : float or array  [N/m], >= 0 (inf allowed)
    """
    a = np.asarray(k_oil, dtype=float)
    b = np.asarray(k_dry, dtype=float)
    for name, v in (("k_oil", a), ("k_dry", b)):
        if np.any(np.isnan(v)) or np.any(v < 0.0):
            raise ValueError(
                f"{name} must be >= 0 [N/m] (inf allowed for a rigid member), got "
                f"{v if v.ndim == 0 else v[np.isnan(v) | (v < 0)][:3]}"
            )
    with np.errstate(divide="ignore"):
        out = 1.0 / (1.0 / a + 1.0 / b)
    return float(out) if out.ndim == 0 else out


def stiffness_over_cycle(
    case=None,
    cam_speed_rpm=1000.0,
    angles_deg=None,
    table=None,
    evaluator=None,
    definition="separation",
):
    """K_oil, K_d and K_c over one cam revolution under the rigid train's quasi-static force.

    The force is :func:`vtlib.dynamics.rigid_train_force` (the case's spring, preload, rocker
    ratio, lash and the train's kinetic-energy mass at the tappet); the film is
    :func:`vtlib.ehl.cycle` with the fast evaluator (K_oil = -L dw/dh of the film
    ``definition``: "separation", the film's share of the approach h_s, by default; "central",
    "minimum"; docs/model.md sections 4 and 5.1, its flags kept), K_d the FE table at the
    force and the cam's radius of curvature (the table's reference, cam axis at r_b), and K_c
    their series combination
    (:func:`combined_stiffness`, docs/model.md section 5).

    Parameters
    ----------
    case : vtlib.case.Case or None  default ``vtlib.case.load_case()``
    cam_speed_rpm : float  [r/min]  camshaft speed (> 0)
    angles_deg : array or None  [deg]  cam angles; default 0 to 359.5 in 0.5 deg steps
    table : DryContactTable or None  default ``dry_contact_table(case)``
    evaluator : vtlib.ehl.FilmEvaluator or None  default the committed one for the case
    definition : str  the film definition of K_oil ("separation", "central", "minimum")

    Returns
    -------
    pandas.DataFrame
        ``cam_angle [deg]``, ``force [N]``, ``radius [m]``, ``u_e [m/s]``, ``h_c [m]``,
        ``h_min [m]``, ``lambda [-]`` (h_min over the composite roughness), ``K_oil [N/m]``,
        ``K_d [N/m]``, ``K_c [N/m]``, ``regime`` (the lubrication regime of
        ``vtlib.ehl.cycle``), ``stiff film`` (K_oil above 10 K_d: K_c within 9 % of K_d, the
        film's stiffness not informative, as in the dynamics), ``EHL regime`` (docs/model.md
        section 8: force > 5 % and |u_e| > 5 % of their cycle maxima), ``unloaded`` (force
        below 1 % of the static preload force through the rocker ratio, docs/model.md section
        5: film and stiffness NaN), ``flag``. K_oil keeps its sign: where the film thickens
        with load (dh/dw > 0, the central film's in the piezoviscous-rigid transition) it is
        negative, flagged ``"K_oil < 0"``, and K_c is NaN there (a negative spring is no
        member of a series of springs).
    """
    import pandas as pd

    from vtlib import ehl
    from vtlib.dynamics import prepare, rigid_train_force
    from vtlib.dynamics.contact_law import stiff_film

    if case is None:
        from vtlib.case import load_case

        case = load_case()
    n = val.positive("cam_speed_rpm", cam_speed_rpm, "r/min")
    train, g = case.train, case.train.cam_tappet
    if angles_deg is None:
        angles_deg = np.arange(0.0, 360.0, 0.5)
    deg = val.finite_array("angles_deg", angles_deg, "deg")
    table = dry_contact_table(case) if table is None else table
    if evaluator is None:
        evaluator = ehl.film_evaluator(case.lubricant, g.e_prime)

    dynamics = prepare(case)

    def force(theta):
        return rigid_train_force(case, theta, n, dynamics=dynamics)

    film = ehl.cycle(
        case.cam,
        case.lubricant,
        force,
        n,
        g.base_radius,
        g.cam_width,
        g.e_prime,
        cam_angles_deg=deg,
        roughness=g.composite_roughness,
        unloaded_force=0.01 * train.spring_preload * train.rocker_ratio,
        evaluator=evaluator,
        definition=definition,
    )
    F = film["force [N]"].to_numpy()
    R = film["radius [m]"].to_numpy()
    k_oil = film["K_oil [N/m]"].to_numpy()
    unloaded = film["unloaded"].to_numpy()
    k_d = np.full(F.shape, np.nan)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TableRangeWarning)
        for i in np.flatnonzero(~unloaded):
            k_d[i] = table.approach(float(F[i]), float(R[i]), g.cam_width)[1]
    flags = film["flag"].tolist()
    negative = np.isfinite(k_oil) & (k_oil <= 0.0)
    for i in np.flatnonzero(negative):
        flags[i] = ", ".join(f for f in (flags[i], "K_oil < 0") if f)
    k_c = np.full(F.shape, np.nan)
    ok = np.isfinite(k_oil) & ~negative & np.isfinite(k_d)
    k_c[ok] = combined_stiffness(k_oil[ok], k_d[ok])
    stiff = stiff_film(k_oil, k_d)  # the smooth film: K_fa is K_oil
    return pd.DataFrame(
        {
            "cam_angle [deg]": film["cam_angle [deg]"].to_numpy(),
            "force [N]": F,
            "radius [m]": R,
            "u_e [m/s]": film["u_e [m/s]"].to_numpy(),
            "h_c [m]": film["h_c [m]"].to_numpy(),
            "h_min [m]": film["h_min [m]"].to_numpy(),
            "lambda [-]": film["lambda [-]"].to_numpy(),
            "K_oil [N/m]": k_oil,
            "K_d [N/m]": k_d,
            "K_c [N/m]": k_c,
            "regime": film["regime"].to_numpy(),
            "stiff film": stiff,
            "EHL regime": film["EHL regime"].to_numpy(),
            "unloaded": unloaded,
            "flag": flags,
        }
    )


def dry_stiffness_over_cycle(case=None, angles_deg=None, table=None):
    """K_d over the cam event under the rigid train's quasi-static, inertia-free force.

    The force is :func:`vtlib.dynamics.rigid_train_force` at zero speed (spring preload and
    rate through the rocker ratio, lash taken up); K_d is read from the FE table at that force
    and the cam's radius of curvature, once with the table's reference (cam axis at r_b) and
    once with the axis at its actual distance r_b + s (``lift=s``, docs/model.md section 5).

    Parameters
    ----------
    case : vtlib.case.Case or None  default ``vtlib.case.load_case()``
    angles_deg : array or None  [deg]  cam angles; default 60 to 299.5 in 0.5 deg steps
    table : DryContactTable or None  default ``dry_contact_table(case)``

    Returns
    -------
    pandas.DataFrame
        ``cam_angle [deg]``, ``force [N]``, ``radius [m]``, ``lift [m]``,
        ``K_d, axis at r_b [N/m]``, ``K_d, axis at r_b + s [N/m]`` (0 where unloaded).
    """
    import pandas as pd

    from vtlib import cam
    from vtlib.dynamics import rigid_train_force

    if case is None:
        from vtlib.case import load_case

        case = load_case()
    g = case.train.cam_tappet
    if angles_deg is None:
        angles_deg = np.arange(60.0, 300.0, 0.5)
    theta = np.radians(val.finite_array("angles_deg", angles_deg, "deg"))
    table = dry_contact_table(case) if table is None else table
    kin = cam.flat_tappet_kinematics(case.cam, g.base_radius, 1.0, theta)
    force = rigid_train_force(case, theta, 0.0)
    loaded = force > 0.0
    k_base = np.zeros_like(force)
    k_axis = np.zeros_like(force)
    args = (force[loaded], kin.radius_of_curvature[loaded], g.cam_width, table)
    k_base[loaded] = dry_contact_stiffness(*args)
    k_axis[loaded] = dry_contact_stiffness(*args, lift=kin.lift[loaded])
    return pd.DataFrame(
        {
            "cam_angle [deg]": np.degrees(theta),
            "force [N]": force,
            "radius [m]": kin.radius_of_curvature,
            "lift [m]": kin.lift,
            "K_d, axis at r_b [N/m]": k_base,
            "K_d, axis at r_b + s [N/m]": k_axis,
        }
    )


def main(argv=None):
    """Build data/dry_contact_stiffness.csv (``python -m vtlib.contact [--out PATH]``)."""
    import argparse
    import time

    parser = argparse.ArgumentParser(prog="python -m vtlib.contact", description=main.__doc__)
    parser.add_argument("--out", default=None, help="output CSV (default data/...)")
    parser.add_argument("--mesh-fraction", type=float, default=DEFAULT_MESH_FRACTION)
    args = parser.parse_args(argv)
    t0 = time.perf_counter()
    frame = build_table(path=args.out, mesh_fraction=args.mesh_fraction)
    out = args.out or data_path(TABLE_FILE)
    print(f"wrote {len(frame)} points to {out} in {time.perf_counter() - t0:.1f} s")
