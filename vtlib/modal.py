"""Natural frequencies, mode shapes, Rayleigh damping and the static compliance budget.

All for the linearised train in full contact (valve open: lash closed, seat open; the
cam–tappet contact a linear spring), docs/model.md sections 1, 2 and 7. The paper's Section 5
shows natural frequencies and mode shapes of this model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import scipy.linalg

from vtlib import _validate


@dataclass(frozen=True)
class ModalResult:
    """Undamped modes of the train in full contact.

    Attributes
    ----------
    frequencies : ndarray (n,)  [Hz]  ascending
    angular_frequencies : ndarray (n,)  [rad/s]
    modes : ndarray (n_dof, n)  mass-normalised shapes (phi^T M phi = I) [m, rad per
        sqrt(kg)]; each column's largest entry is positive
    dof_labels : tuple of str
    cam_contact_stiffness : float  [N/m]
    """

    frequencies: np.ndarray
    angular_frequencies: np.ndarray
    modes: np.ndarray
    dof_labels: tuple
    cam_contact_stiffness: float

    @property
    def frame(self) -> pd.DataFrame:
        """One row per mode (1-based index ``mode``): frequency, angular frequency, period and
        the DOF of the mass-normalised shape's largest entry (``largest motion``; a rotation's
        entry is large by its small inertia, so it can name a rotation whose kinetic energy
        is small)."""
        return pd.DataFrame(
            {
                "frequency [Hz]": self.frequencies,
                "angular frequency [rad/s]": self.angular_frequencies,
                "period [ms]": 1e3 / self.frequencies,
                "largest motion": [self.dof_labels[i] for i in self._dominant],
            },
            index=pd.RangeIndex(1, len(self.frequencies) + 1, name="mode"),
        )

    @property
    def _dominant(self):
        return np.argmax(np.abs(self.modes), axis=0)

    def shapes_frame(self, n_modes=6) -> pd.DataFrame:
        """Mode shapes as a table: rows DOFs, columns ``mode 1 [-]``..., each column scaled
        so its largest entry is 1."""
        phi = self.modes[:, :n_modes]
        phi = phi / np.max(np.abs(phi), axis=0)
        return pd.DataFrame(
            phi,
            index=pd.Index(self.dof_labels, name="dof"),
            columns=[f"mode {i + 1} [-]" for i in range(phi.shape[1])],
        )


def _eig(M, K):
    """Generalized symmetric eigenproblem K phi = omega^2 M phi, mass-normalised."""
    lam, phi = scipy.linalg.eigh(K, M, check_finite=False)
    if lam[0] <= 0.0:
        raise ValueError(
            f"the stiffness matrix must be positive definite, got a lowest eigenvalue {lam[0]!r} "
            "(a rigid-body motion)"
        )
    # deterministic signs: largest entry of each shape positive
    idx = np.argmax(np.abs(phi), axis=0)
    phi = phi * np.sign(phi[idx, np.arange(phi.shape[1])])
    return np.sqrt(lam), phi


def natural_frequencies(train, cam_contact_stiffness=None) -> ModalResult:
    """Natural frequencies and mass-normalised mode shapes of the train in full contact.

    Parameters
    ----------
    train : vtlib.model.ValveTrain
    cam_contact_stiffness : float, optional  [N/m]  default: the data file's reference
        cam–tappet stiffness (``train.cam_tappet.reference_stiffness``)

    Returns
    -------
    ModalResult
    """
    k_c = (
        train.cam_tappet.reference_stiffness
        if cam_contact_stiffness is None
        else cam_contact_stiffness
    )
    a = train.assemble(k_c)
    omega, phi = _eig(a.M, a.K)
    return ModalResult(
        frequencies=omega / (2.0 * np.pi),
        angular_frequencies=omega,
        modes=phi,
        dof_labels=a.dof_labels,
        cam_contact_stiffness=a.cam_contact_stiffness,
    )


def rayleigh_damping(M, K, zeta, modes=(1, 2)):
    """Rayleigh damping C = alpha M + beta K with ratio ``zeta`` exactly at two modes.

    zeta_i = (alpha/omega_i + beta omega_i)/2, so alpha = 2 zeta w1 w2/(w1 + w2),
    beta = 2 zeta/(w1 + w2) (docs/validation.md; the paper's Eq. (1)).

    Parameters
    ----------
    M, K : ndarray (n, n)  mass [kg...] and stiffness [N/m...], symmetric positive definite
    zeta : float  [-]  target damping ratio, 0 <= zeta < 1
    modes : (int, int)  1-based numbers of the two modes that get ``zeta``

    Returns
    -------
    alpha : float  [1/s]
    beta : float  [s]
    C : ndarray (n, n)  [N s/m...]
    """
    zeta = _validate.in_range("zeta", zeta, 0.0, 1.0, "-")
    M = _validate.finite_array("M", M, "kg")
    K = _validate.finite_array("K", K, "N/m")
    n = M.shape[0]
    if (
        len(modes) != 2
        or modes[0] == modes[1]
        or not all(isinstance(m, (int, np.integer)) and 1 <= m <= n for m in modes)
    ):
        raise ValueError(
            f"modes must be two different 1-based mode numbers in 1..{n}, got {modes!r}"
        )
    omega, _ = _eig(M, K)
    w1, w2 = omega[modes[0] - 1], omega[modes[1] - 1]
    alpha = 2.0 * zeta * w1 * w2 / (w1 + w2)
    beta = 2.0 * zeta / (w1 + w2)
    return alpha, beta, alpha * M + beta * K


def train_damping(train, cam_contact_stiffness=None):
    """The train's Rayleigh damping (docs/model.md section 2): its data file's ratio on its
    two named modes of the train in full contact at the reference cam–tappet stiffness, with
    the valve spring as one element (the paper's layout). A spring divided for its surge
    keeps those alpha and beta: the division changes the train's mass and stiffness, not its
    damping law (the surge modes take the Rayleigh curve's ratio at their frequencies).

    Returns (alpha [1/s], beta [s], C = alpha M + beta K of ``train`` itself).
    """
    k_c = (
        train.cam_tappet.reference_stiffness
        if cam_contact_stiffness is None
        else cam_contact_stiffness
    )
    paper = train if train.spring.element_count == 1 else train.with_changes(spring_elements=1)
    b = paper.assemble(k_c)
    alpha, beta, _ = rayleigh_damping(b.M, b.K, train.damping_ratio, train.damping_modes)
    a = train.assemble(k_c)
    return alpha, beta, alpha * a.M + beta * a.K


def modal_damping_ratios(M, K, C):
    """Damping ratio of each undamped mode, phi_i^T C phi_i / (2 omega_i) [-] (mass-normalised
    shapes); exact for classical (e.g. Rayleigh) damping."""
    omega, phi = _eig(np.asarray(M, float), np.asarray(K, float))
    return np.einsum("ji,jk,ki->i", phi, np.asarray(C, float), phi) / (2.0 * omega)


def beam_comparison(train, beams=("rayleigh", "timoshenko", "euler-bernoulli"), n_modes=6):
    """First natural frequencies with each rocker-arm beam theory (at the reference contact).

    Returns
    -------
    DataFrame indexed by ``mode``: ``<beam> [Hz]`` per beam and ``<beam> / <first> [-]``
    for the others, relative to the first beam named.
    """
    cols = {}
    for beam in beams:
        f = natural_frequencies(train.with_changes(rocker_beam=beam)).frequencies[:n_modes]
        cols[f"{beam} [Hz]"] = f
    frame = pd.DataFrame(cols, index=pd.RangeIndex(1, n_modes + 1, name="mode"))
    first = f"{beams[0]} [Hz]"
    for beam in beams[1:]:
        frame[f"{beam} / {beams[0]} [-]"] = frame[f"{beam} [Hz]"] / frame[first]
    return frame


# ---------------------------------------------------------------- statics


@dataclass(frozen=True)
class StaticResponse:
    """Static stiffness of the train and where its flexibility sits.

    Attributes
    ----------
    cam_stiffness : float  [N/m]  the stiffness the cam sees: force at the cam per unit cam
        lift with the valve tip held (the valve spring's seat of action), cam–tappet contact
        included
    compliance : float  [m/N]  1 / cam_stiffness
    static_valve_deflection : float  [m]  valve lift lost under the valve-spring preload, the
        lash closed and the cam held (positive: the valve sits that much nearer its seat)
    k_dry, k_oil : float  [N/m]  cam–tappet dry contact and oil film stiffness used (in series)
    budget : DataFrame  one row per part: ``compliance [m/N]`` (its share of ``compliance``,
        from its strain energy: 2 U_part / F^2 under a force F at the cam) and ``share [%]``;
        parts that carry no static load (valve stem, valve spring, seat) are left out
    """

    cam_stiffness: float
    compliance: float
    static_valve_deflection: float
    k_dry: float
    k_oil: float
    budget: pd.DataFrame


def _part_label(train, part):
    """Readable name of a stiffness part for the compliance budget."""
    if part.kind in ("element", "element-axial", "element-bending"):
        name = train.element(part.name).part
        if part.kind == "element-bending":
            return f"{name} bending"
        if part.kind == "element-axial":
            return f"{name} axial"
        return name
    cid, direction = part.name.rsplit(" (", 1)
    return f"{train.connection(cid).name} ({direction}"


def static_response(train, k_dry=None, k_oil=None) -> StaticResponse:
    """Stiffness the cam sees, static valve deflection and the compliance budget.

    Parameters
    ----------
    train : vtlib.model.ValveTrain
    k_dry : float, optional  [N/m]  cam–tappet dry contact stiffness; default the data file's
        reference (``train.cam_tappet.reference_dry_stiffness``)
    k_oil : float, optional  [N/m]  oil film stiffness; default the reference
        (``train.cam_tappet.reference_oil_stiffness``)

    Returns
    -------
    StaticResponse

    Notes
    -----
    The budget is an energy partition (Clapeyron): under a force F at the cam with the valve
    tip held, the parts' strain energies add up to F^2 C / 2, so each part's compliance share is
    2 U_part / F^2. For a chain in series this is each part's compliance reflected to the cam
    (a valve-side spring counts 1/(ratio^2 k)); the cam–tappet dry contact and oil film are in
    series, 1/k_dry and 1/k_oil.
    """
    ct = train.cam_tappet
    k_dry = ct.reference_dry_stiffness if k_dry is None else k_dry
    k_oil = ct.reference_oil_stiffness if k_oil is None else k_oil
    k_dry = _validate.positive("k_dry", k_dry, "N/m")
    k_oil = _validate.positive("k_oil", k_oil, "N/m")
    k_c = k_dry * k_oil / (k_dry + k_oil)
    a = train.assemble(k_c)

    # force at the cam, cam-tappet spring taken out, the valve spring's free end held
    axis = train.element(train.spring.elements[0]).axis
    held = [train.dof_index(train.spring_retainer, axis)]
    free = np.setdiff1d(np.arange(a.n_dof), held)
    K = a.K.copy()
    K[a.cam_dof, a.cam_dof] -= k_c
    f = np.zeros(a.n_dof)
    f[a.cam_dof] = 1.0
    U = np.zeros(a.n_dof)
    U[free] = scipy.linalg.solve(K[np.ix_(free, free)], f[free], assume_a="pos")

    rows: dict[str, float] = {
        "cam–tappet dry contact": 1.0 / k_dry,
        "cam–tappet oil film": 1.0 / k_oil,
    }
    for part in a.parts:
        if part.kind == "cam contact":
            continue
        c = 2.0 * part.strain_energy(U)  # compliance share for a unit force [m/N]
        if c > 1e-15 * U[a.cam_dof]:
            label = _part_label(train, part)
            rows[label] = rows.get(label, 0.0) + c
    compliance = U[a.cam_dof] + 1.0 / k_dry + 1.0 / k_oil
    budget = pd.DataFrame(
        {"compliance [m/N]": list(rows.values())}, index=pd.Index(list(rows), name="part")
    )
    budget["share [%]"] = 100.0 * budget["compliance [m/N]"] / compliance
    budget["stiffness at the cam [N/m]"] = 1.0 / budget["compliance [m/N]"]

    Up = scipy.linalg.solve(a.K, a.preload, assume_a="pos")
    return StaticResponse(
        cam_stiffness=1.0 / compliance,
        compliance=compliance,
        static_valve_deflection=float(Up[a.valve_lift_dof]),
        k_dry=k_dry,
        k_oil=k_oil,
        budget=budget,
    )


# ---------------------------------------------------------------- spring surge


def spring_surge_modes(train, n_modes=3) -> pd.DataFrame:
    """The valve spring's surge modes: the spring alone, held at its retainer and its seat.

    The element chain's coil DOFs (``train.spring``: N elements of rate N k and mass m / N,
    consistent mass) against the closed form of a uniform helical spring fixed at both ends,
    f_n = (n/2) sqrt(k/m) (docs/validation.md); linear elements with a consistent mass
    overestimate mode n by about (n pi / N)^2 / 24.

    Returns
    -------
    DataFrame indexed by ``mode`` (1..n_modes, at most N - 1): ``FE [Hz]``,
    ``(n/2) sqrt(k/m) [Hz]`` and ``FE / closed form [-]``.
    """
    spring = train.spring
    coil = [
        node
        for eid in spring.elements
        for node in train.element(eid).nodes
        if node != train.spring_retainer and not train.node(node).fixed
    ]
    coil = list(dict.fromkeys(coil))
    if not coil:
        raise ValueError(
            f"spring surge needs the valve spring in more than one element: it has "
            f"{spring.element_count} (ValveTrain.with_changes(spring_elements=8))"
        )
    axis = train.element(spring.elements[0]).axis
    a = train.assemble(train.cam_tappet.reference_stiffness)
    idx = [train.dof_index(node, axis) for node in coil]
    omega, _ = _eig(a.M[np.ix_(idx, idx)], a.K[np.ix_(idx, idx)])
    n = min(int(n_modes), len(idx))
    fe = omega[:n] / (2.0 * np.pi)
    closed = np.array([spring.surge_frequency_hz(i + 1) for i in range(n)])
    return pd.DataFrame(
        {"FE [Hz]": fe, "(n/2) sqrt(k/m) [Hz]": closed, "FE / closed form [-]": fe / closed},
        index=pd.RangeIndex(1, n + 1, name="mode"),
    )


# ---------------------------------------------------------------- the pushrod as a column

# a pushrod whose critical load is less than this many times its compression is flagged: the
# critical load is that of a straight, centrally loaded column, and a real pushrod's
# crookedness and its seats' eccentricity take off a good part of it
BUCKLING_MARGIN = 2.0
PUSHROD_END_CONDITIONS = "pinned-pinned: ball ends in cup seats turn freely (K = 1)"


@dataclass(frozen=True)
class PushrodColumn:
    """The pushrod as a column: its critical load and its first lateral mode, computed beside
    the train (whose pushrod element is a bar: it carries no bending).

    Attributes
    ----------
    length : float  [m]
    E : float  [Pa];  A : float  [m^2];  I : float  [m^4];  rho : float  [kg/m^3]
    slenderness : float  [-]  K L / r with r = sqrt(I/A), K = 1 (``PUSHROD_END_CONDITIONS``)
    yield_strength : float or None  [Pa]
    transition_slenderness : float or None  [-]  pi sqrt(2 E / sigma_y), where Johnson's
        parabola meets Euler's hyperbola (None without a yield strength)
    euler_load : float  [N]  pi^2 E I / (K L)^2
    critical_load : float  [N]  Euler's load above the transition slenderness (or without a
        yield strength), Johnson's ``A (sigma_y - (sigma_y lambda / (2 pi))^2 / E)`` below it
    method : str  "Euler" or "Johnson"
    lateral_frequency_hz : float  [Hz]  first bending mode of the unloaded pinned-pinned tube,
        (pi / (2 L^2)) sqrt(E I / (rho A)) (Euler-Bernoulli: rotary inertia and shear of a
        tube with L/r near 100 change it by well under 1 %)
    end_conditions : str
    """

    length: float
    E: float
    A: float
    I: float
    rho: float
    slenderness: float
    yield_strength: float | None
    transition_slenderness: float | None
    euler_load: float
    critical_load: float
    method: str
    lateral_frequency_hz: float
    end_conditions: str = PUSHROD_END_CONDITIONS

    def margin(self, axial_force):
        """Critical load over the compression [-] (inf where the pushrod is not compressed).

        ``axial_force`` [N], compression positive (``Assembly.pushrod_axial_force``)."""
        P = np.asarray(axial_force, dtype=float)
        with np.errstate(divide="ignore"):
            out = np.where(P > 0.0, self.critical_load / np.where(P > 0.0, P, 1.0), np.inf)
        return float(out) if out.ndim == 0 else out

    def loaded_lateral_frequency_hz(self, axial_force):
        """First lateral mode under an axial compression P [Hz]: f sqrt(1 - P / P_cr), the
        pinned-pinned beam-column (tension raises it; 0 at and beyond the critical load:
        Euler's, or Johnson's for a short column, where the column buckles inelastically)."""
        P = np.asarray(axial_force, dtype=float)
        out = self.lateral_frequency_hz * np.sqrt(np.maximum(1.0 - P / self.critical_load, 0.0))
        return float(out) if out.ndim == 0 else out


def pushrod_column(train, yield_strength=None) -> PushrodColumn:
    """The pushrod of ``train`` as a column (:class:`PushrodColumn`).

    Parameters
    ----------
    train : vtlib.model.ValveTrain
    yield_strength : float, optional  [Pa]  default: the train's pushrod yield strength
        (``ValveTrain.pushrod_yield_strength``, None if the case gives none: Euler's load)

    References: Euler's load and Johnson's parabola (docs/validation.md; Timoshenko & Gere,
    Theory of Elastic Stability, 1961; Shigley's Mechanical Engineering Design, 4-12).
    """
    e = train.element(train.roles["pushrod element"])
    if e.section.I is None:
        raise ValueError(
            f"the pushrod element {e.id!r} needs a section with a second moment 'I [m^4]' "
            "for its critical load"
        )
    if yield_strength is None:
        yield_strength = getattr(train, "pushrod_yield_strength", None)
    if yield_strength is not None:
        yield_strength = _validate.positive("yield_strength", yield_strength, "Pa")
    E, A, I, L = e.material.E, e.section.A, e.section.I, e.length
    slender = L / np.sqrt(I / A)
    euler = np.pi**2 * E * I / L**2
    critical, method, transition = euler, "Euler", None
    if yield_strength is not None:
        transition = float(np.pi * np.sqrt(2.0 * E / yield_strength))
        if slender < transition:
            critical = A * (yield_strength - (yield_strength * slender / (2.0 * np.pi)) ** 2 / E)
            method = "Johnson"
    return PushrodColumn(
        length=L,
        E=E,
        A=A,
        I=I,
        rho=e.material.rho,
        slenderness=float(slender),
        yield_strength=yield_strength,
        transition_slenderness=transition,
        euler_load=float(euler),
        critical_load=float(critical),
        method=method,
        lateral_frequency_hz=float(np.pi / (2.0 * L**2) * np.sqrt(E * I / (e.material.rho * A))),
    )


# ---------------------------------------------------------------- cam orders


def cam_harmonics(lift, n_orders=20, n_points=2048):
    """Amplitudes of the cam-order harmonics of a periodic lift over one cam revolution.

    Parameters
    ----------
    lift : callable  lift(theta [rad]) -> [m], periodic in 2 pi (e.g. ``CamProfile.lift``)
    n_orders : int  highest order returned
    n_points : int  samples per revolution (an even number well above 2 n_orders)

    Returns
    -------
    DataFrame indexed by ``order`` (1..n_orders): ``lift amplitude [m]`` and
    ``acceleration amplitude [m/rad^2]`` (order^2 times the lift amplitude: the inertia forcing
    per unit (cam speed)^2).
    """
    n_orders = _validate.integer("n_orders", n_orders, 1)
    n_points = _validate.integer("n_points", n_points, 4)
    if not callable(lift):
        raise ValueError(f"lift must be a callable lift(theta) [m], got {lift!r}")
    if n_points < 4 * n_orders:
        raise ValueError(f"n_points must be >= 4 n_orders = {4 * n_orders}, got {n_points!r}")
    theta = np.linspace(0.0, 2.0 * np.pi, n_points, endpoint=False)
    s = _validate.finite_array("lift(theta)", lift(theta), "m")
    c = np.fft.rfft(s) / n_points
    orders = np.arange(1, n_orders + 1)
    amp = 2.0 * np.abs(c[orders])
    return pd.DataFrame(
        {"lift amplitude [m]": amp, "acceleration amplitude [m/rad^2]": orders**2 * amp},
        index=pd.Index(orders, name="order"),
    )


def order_crossings(frequencies, orders, speed_range_rpm=(0.0, 4000.0)):
    """Cam speeds at which a cam harmonic order meets a natural frequency.

    Order n of a cam turning at N [r/min] excites n N / 60 [Hz]; it meets mode i at
    N = 60 f_i / n.

    Parameters
    ----------
    frequencies : array_like  [Hz]  natural frequencies (mode 1 first)
    orders : array_like of int  cam harmonic orders
    speed_range_rpm : (float, float)  [r/min]  crossings kept inside this range

    Returns
    -------
    DataFrame with columns ``mode``, ``order``, ``frequency [Hz]``, ``cam speed [r/min]``,
    sorted by speed.
    """
    f = _validate.positive_array("frequencies", frequencies, "Hz")
    orders = np.asarray(orders, dtype=int)
    if orders.size == 0 or np.any(orders < 1):
        raise ValueError(f"orders must be integers >= 1, got {orders.tolist()!r}")
    lo, hi = (float(v) for v in speed_range_rpm)
    rows = [
        (i + 1, int(n), fi, 60.0 * fi / n)
        for i, fi in enumerate(f)
        for n in orders
        if lo <= 60.0 * fi / n <= hi
    ]
    frame = pd.DataFrame(rows, columns=["mode", "order", "frequency [Hz]", "cam speed [r/min]"])
    return frame.sort_values("cam speed [r/min]", ignore_index=True)
