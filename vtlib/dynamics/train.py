"""Coupled elastic dynamics of the valve train over cam cycles (docs/model.md sections 5 and 6).

``simulate`` integrates
``M U'' + C (U' - U_kin') + K_structure U = preload + weight - contact forces``
by Newmark average acceleration (:mod:`vtlib.dynamics.newmark`), with

- the cam-tappet contact by its total law ``delta = delta_d(F) - h_s(F, theta)`` (the film's
  share of the approach, shared with the asperities where the surfaces are rough) solved by
  Newton at every step, K_c its Jacobian, with the tappet's bore friction
  (:mod:`vtlib.dynamics.contact_law`);
- the joints (tappet-pushrod, pushrod-rocker cup), the valve lash and the valve seat as linear
  unilateral contacts (``Assembly.unilateral``), their dashpots (``beta k`` unless the data
  sets one) acting only while closed, never pulling; a cup's lateral spring holds only while
  the cup is closed;
- damping on the elastic motion: Rayleigh damping ``C = alpha M + beta K_structure`` acts on
  the velocity relative to the rigid train. The parts joined to the cam through closed
  contacts move, as a rigid train, with the cam (the mechanism's rigid mode times the cam
  lift, the valve's rigid translation once the lash is closed); parts beyond an open contact
  move freely (their own rigid motion is taken out of the damped velocity: no damping force
  across an open gap; :class:`vtlib.dynamics.newmark.KinematicGroups`); ``alpha, beta`` give
  the train's damping ratio on two named modes of the train in full contact;
- the weight of the parts (``Assembly.gravity_load``, ``ValveTrain.gravity`` in -Z) as a
  constant force beside the preload;
- a static start on the base circle (:func:`static_rest`: the valve on its seat under the
  preload, every other part resting where its weight puts it) and cycles until the valve
  lift and the contact forces repeat.
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd
import scipy.linalg

from vtlib import _validate as V
from vtlib.dynamics.contact_law import (
    REVERSAL_FLOOR,
    REVERSAL_TRANSIT,
    DryLaw,
    FilmLaw,
    frame_columns,
)
from vtlib.dynamics.newmark import (
    CLOSED,
    OPEN,
    KinematicGroups,
    LinearContact,
    NewmarkContactIntegrator,
    contact_matrix,
)
from vtlib.ehl.stiffness import FILM_THICKNESS
from vtlib.modal import BUCKLING_MARGIN, pushrod_column, train_damping

TWO_PI = 2.0 * math.pi
_NO_FORCING = np.zeros(0)  # the integrator's generic force shapes: none (the groups carry it)
# a separation counts as a jump where the kinematic valve lift exceeds this fraction of its
# maximum (the ramps' lash take-up impacts are not jumps)
JUMP_LIFT_FRACTION = 0.1
# cycles whose spread reads a run that does not repeat (SimulationResult.cycle_frames)
SPREAD_CYCLES = 3


@dataclass(frozen=True)
class SimulationSettings:
    """What a simulation was run with (SI inside; the unit is in the name otherwise).

    Attributes
    ----------
    cam_speed_rpm : float  camshaft speed [r/min]
    cam_step_deg : float  cam-angle step actually used [deg] (360 over a whole number)
    time_step : float  [s]
    oil_film : bool  the film in series with the dry contact (False: dry contact alone)
    film : str  "fast" (the EHL evaluator) or "direct" (a full EHL solve at every evaluation)
    damping_ratio : float  [-] and damping_modes (1-based pair): Rayleigh targets
    rayleigh_alpha : float  [1/s]; rayleigh_beta : float  [s]
    force_rtol : float  relative tolerance of the step-level contact iteration [-]
    separation_threshold : float  [N]  contact force below which the cam and tappet (or a
        joint, or the lash) are called separated (unloaded)
    periodicity_tolerance : float  [-]  relative change between the last two cycles
        (:func:`cycle_change`) that counts as periodic
    max_cycles, min_cycles : int
    cutoff_frequency_hz : float  modes up to this frequency must be resolved by the step
    steps_per_period : float  steps per period that count as resolving a mode
    max_bisection : int  step halvings that locate a contact switch (to dt / 2**max_bisection)
    squeeze_film : bool  the film's squeeze dashpot was on (rigid-isoviscous estimate)
    film_definition : str  the film thickness of the law: "separation" (h_s), "central" (h_c)
        or "minimum" (h_min)
    mixed_lubrication : bool  the load shared with the asperities (the case's roughness data)
    reversal : bool  the film from squeeze alone where |u_e| is below the law's reversal speed
    bore_friction : bool  the tappet's bore friction on its axial motion
    """

    cam_speed_rpm: float
    cam_step_deg: float
    time_step: float
    oil_film: bool
    film: str
    damping_ratio: float
    damping_modes: tuple
    rayleigh_alpha: float
    rayleigh_beta: float
    force_rtol: float
    separation_threshold: float
    periodicity_tolerance: float
    max_cycles: int
    min_cycles: int
    cutoff_frequency_hz: float
    steps_per_period: float
    max_bisection: int
    squeeze_film: bool = False
    film_definition: str = "central"
    mixed_lubrication: bool = False
    reversal: bool = False
    bore_friction: bool = False


@dataclass(frozen=True)
class SimulationResult:
    """The last (periodic) cycle of a simulation.

    Attributes
    ----------
    frame : pandas.DataFrame
        One row per cam step, indexed by ``cam_angle [deg]`` (0 to 360, base circle at 0, nose
        at 180); columns named with their units, described in ``COLUMNS``. Film quantities
        (K_oil, K_d, K_c, h_c, h_min, lambda, p_max, traction, friction torque and power) are
        NaN exactly where the contact is unloaded (force below the separation threshold) or,
        for the film alone, where ``oil_film=False``; the ``film flag`` column says which.
    periodicity_error : float
        Largest relative change between the last two cycles [-] (:func:`cycle_change`: the
        valve lift and seat force over the cycle, the other contact forces over the valve
        event).
    converged : bool
        Periodic to ``settings.periodicity_tolerance`` and every step's contact iteration
        converged.
    settings : SimulationSettings
    cycles : int  cycles run
    natural_frequencies_hz : ndarray  train in full contact at the reference stiffness [Hz]
    buckling_margin : float  [-]  smallest ratio of the pushrod's critical load to its
        compression over the cycle (``pushrod buckling margin [-]``)
    buckling_warning : str or None  set when that margin is below
        ``vtlib.modal.BUCKLING_MARGIN``
    step_warning : str or None  set when the step does not resolve the modes below the cut-off
    resolved_step_deg : float  the cam step that would resolve them [deg]
    events : pandas.DataFrame  contact switches of the last cycle (cam angle [deg], contact,
        from, to, penetration rate before [m/s])
    seating_velocity : float  valve speed at the closing impact of the last cycle [m/s]: the
        first seat closure after the maximum lift (NaN if it did not seat)
    separated : bool  the train came apart (at the cam, a joint or the lash) while the valve
        was to be open
    jumped : bool  separation over the main event (the ``jump`` column)
    bounced : bool  the valve left its seat again after the closing impact
    bounce_count : int  how often it left the seat again (the ``bounce starts [-]`` column)
    bounce_height : float  largest valve lift while bouncing [m] (0 without bounce)
    unconverged_steps : int  steps whose contact iteration did not reach its tolerance
    wall_time : float  [s]
    periodicity_history : tuple  periodicity error after each cycle from the second on
    cycle_frames : tuple of DataFrame  the frames of the last cycles, the last one ``frame``:
        a periodic run's last two, otherwise the last ``SPREAD_CYCLES`` (a run that does not
        repeat is read with the spread of its figures over them:
        ``vtlib.studies.cycle_spread``)
    coil_bind_warning : str or None  set when the valve's simulated lift (a tossed valve above
        the jump speed) closes the spring beyond its solid length, which the model's linear
        spring does not stop
    """

    frame: pd.DataFrame
    periodicity_error: float
    converged: bool
    settings: SimulationSettings
    cycles: int
    natural_frequencies_hz: np.ndarray = field(repr=False)
    buckling_margin: float
    buckling_warning: str | None
    step_warning: str | None
    resolved_step_deg: float
    events: pd.DataFrame = field(repr=False)
    seating_velocity: float
    separated: bool
    jumped: bool
    bounced: bool
    bounce_height: float
    bounce_count: int
    unconverged_steps: int
    wall_time: float
    periodicity_history: tuple = ()
    cycle_frames: tuple = field(default=(), repr=False)
    coil_bind_warning: str | None = None


COLUMNS = {
    "time [s]": "time from the start of the cycle",
    "cam lift [m]": "tappet lift s(theta) of the cam profile",
    "contact force [N]": "cam-tappet force, damping included, never negative",
    "K_oil [N/m]": "oil film stiffness: the film's part -L dw_film/dh of K_fa along the load "
    "sharing (NaN where unloaded or dry)",
    "K_asp [N/m]": "the asperities' part of K_fa (0 for the smooth-film law)",
    "K_fa [N/m]": "film and asperities together, -dF/dh (h the law's film thickness)",
    "K_d [N/m]": "dry contact stiffness dF/d delta_d (NaN where unloaded)",
    "K_c [N/m]": "combined stiffness [1/K_d + 1/K_fa]^-1 (K_d when dry; NaN where unloaded)",
    "h_s [m]": "the film's share of the approach, the common separation of film and "
    "asperities (film_definition 'separation'; NaN otherwise)",
    "h_c [m]": "central film thickness of the shared state (NaN where unloaded or dry)",
    "h_min [m]": "minimum film thickness of the shared state (NaN where unloaded or dry)",
    "lambda [-]": "h_min over the composite roughness",
    "asperity load share [-]": "the asperities' share of the contact force (NaN for the "
    "smooth-film law)",
    "regime": "separated, dry, reversal (film from squeeze: quasi-steady law invalid), "
    "boundary (asperity share >= 90%), mixed (>= 1%; smooth-film law: lambda < 3), full film",
    "stiff film": "K_fa above 10 K_d: the film much stiffer than the dry contact, its stiffness "
    "not informative",
    "mixed lubrication": "regime mixed or boundary",
    "p_max [Pa]": "largest film pressure",
    "u_e [m/s]": "entrainment (mean) speed",
    "u_s [m/s]": "sliding speed",
    "radius of curvature [m]": "cam radius of curvature at the contact",
    "traction [N]": "traction on the tappet face: film shear plus boundary friction",
    "film traction [N]": "the film's Eyring shear",
    "asperity traction [N]": "boundary friction on the asperities' share (dry: the whole load)",
    "camshaft friction torque [N m]": "traction times the contact's distance r_b + s from the "
    "camshaft axis",
    "camshaft friction torque, film [N m]": "the film traction's part",
    "camshaft friction torque, asperities [N m]": "the asperity traction's part",
    "camshaft friction power [W]": "friction torque times the cam speed",
    "bore friction [N]": "axial friction of the bore on the tappet, opposing its motion "
    "(+ up; 0 with bore_friction=False)",
    "bore reactions [N]": "|N_1| + |N_2|, the bore's lateral reactions on the tappet",
    "valve lift [m]": "dynamic valve lift (valve head opening, positive open)",
    "kinematic valve lift [m]": "r (s - lash at the tappet), clipped at 0",
    "DTE [m]": "dynamic transmission error: dynamic minus kinematic valve lift",
    "valve velocity [m/s]": "valve head opening velocity",
    "valve seating velocity [m/s]": "valve closing speed at the closing impact (the first seat "
    "closure after the maximum lift, located within the step), NaN at every other step",
    "pushrod axial force (compression +) [N]": "pushrod axial force, compression positive",
    "pushrod stress (compression +) [Pa]": "pushrod axial force over its section area",
    "valve spring force, retainer (compression +) [N]": "the valve spring's internal force in "
    "its element at the retainer: preload plus rate times shortening",
    "valve spring force, seat (compression +) [N]": "the same in its element at the seat (with "
    "the spring in several elements the two differ by the coil's inertia: surge)",
    "pushrod buckling margin [-]": "the pushrod's critical load (Euler or Johnson, pinned ends: "
    "vtlib.modal.pushrod_column) over its compression (inf where it is not compressed)",
    "pushrod lateral mode [Hz]": "first lateral (bending) mode of the pushrod as a pinned-pinned "
    "beam under its axial force, f sqrt(1 - P/P_cr): computed beside the train, whose pushrod "
    "element is a bar",
    "tappet-pushrod force [N]": "tappet - pushrod joint force (a joint only pushes: one column "
    "per joint, named by its connection id)",
    "pushrod-rocker force [N]": "pushrod - rocker cup joint force, along the pushrod",
    "lash force [N]": "rocker pad - valve tip force",
    "seat force [N]": "valve seat force",
    "unloaded": "contact force below the separation threshold",
    "separation": "the train comes apart while the kinematic valve lift is positive: the "
    "cam-tappet contact, a joint or the lash below the separation threshold",
    "jump": "separation over the main event (kinematic lift above 10% of its maximum), where "
    "the cam out-accelerates the train; separations on the ramps are lash take-up impacts",
    "seat contact": "the valve rests on its seat",
    "bounce": "the valve is off its seat again after the closing impact",
    "bounce starts [-]": "times the valve leaves its seat again after the closing impact within "
    "this step (located within the step: a bounce shorter than a step still counts)",
    "film flag": "why film values are missing, or the EHL evaluator's flag",
}


# ---------------------------------------------------------------- train set-up


@dataclass(frozen=True)
class TrainDynamics:
    """Everything of a case that does not depend on the cam speed (build once, reuse).

    Attributes
    ----------
    case : vtlib.case.Case  the case it was built from
    M, K_structure, K_full : ndarray  mass, structure stiffness (no unilateral contacts),
        full-contact stiffness at the reference cam-tappet stiffness
    C : ndarray  Rayleigh damping alpha M + beta K_structure, applied to the elastic motion
    assembly : vtlib.model.Assembly
    contacts : tuple of LinearContact  joints, lash, seat and the joints' lateral springs
        (dashpot beta k unless the data sets one)
    phi_cam : ndarray  rigid mechanism shape per unit tappet lift [m/m]
    phi_valve : ndarray  rigid valve-side shape per unit tappet lift once the lash is taken up
    lift_open : float  tappet lift at which the rigid train takes up the lash [m]
    static_load : ndarray  constant force: spring preload plus the weight [N, N m]
    u_static : ndarray  static rest on the base circle with the tappet face at zero
        (:func:`static_rest`): every part resting where its weight puts it, the valve on its
        seat under the preload [m, rad]
    static_states : tuple  CLOSED/OPEN of each linear contact in that rest
    rest_force : float  cam-tappet force of that rest [N]: the weight of the parts resting on
        the cam (0 without gravity)
    cam_side : ndarray of bool  DOFs of the floating cam-side mechanism
    alpha, beta : Rayleigh coefficients [1/s], [s]
    damping_ratio, damping_modes : the Rayleigh target [-] and its two 1-based modes
    natural_frequencies_hz : ndarray  the train in full contact at the reference stiffness
    equivalent_mass : float  kinetic-energy mass of the rigid train at the tappet [kg]
    seat_index, lash_index : int or None  positions of the seat and the lash in ``contacts``
    group_of_dof : ndarray of int  the body (group of DOFs joined by stiffness) of each DOF
    group_shapes : ndarray (n, G)  each body's rigid motion per unit tappet lift
    pushrod_column : vtlib.modal.PushrodColumn  the pushrod's critical load and lateral mode
    """

    case: object = field(repr=False)
    assembly: object = field(repr=False)
    M: np.ndarray = field(repr=False)
    K_structure: np.ndarray = field(repr=False)
    K_full: np.ndarray = field(repr=False)
    C: np.ndarray = field(repr=False)
    contacts: tuple
    phi_cam: np.ndarray = field(repr=False)
    phi_valve: np.ndarray = field(repr=False)
    lift_open: float
    static_load: np.ndarray = field(repr=False)
    u_static: np.ndarray = field(repr=False)
    static_states: tuple
    rest_force: float
    cam_side: np.ndarray = field(repr=False)
    alpha: float
    beta: float
    damping_ratio: float
    damping_modes: tuple
    natural_frequencies_hz: np.ndarray = field(repr=False)
    equivalent_mass: float
    seat_index: int | None
    lash_index: int | None
    group_of_dof: np.ndarray = field(repr=False, default=None)
    group_shapes: np.ndarray = field(repr=False, default=None)
    pushrod_column: object = field(repr=False, default=None)


def _component(K, start):
    """DOFs connected to ``start`` through the nonzero pattern of K."""
    n = K.shape[0]
    seen = np.zeros(n, bool)
    stack = [start]
    seen[start] = True
    nz = np.abs(K) > 0.0
    while stack:
        i = stack.pop()
        for j in np.flatnonzero(nz[i] & ~seen):
            seen[j] = True
            stack.append(j)
    return seen


def _groups(K):
    """Label (0, 1, ...) of each DOF's group: the DOFs joined through the nonzero pattern of K."""
    labels = np.full(K.shape[0], -1)
    g = 0
    for i in range(K.shape[0]):
        if labels[i] < 0:
            labels[_component(K, i)] = g
            g += 1
    return labels


def _prescribed_static(K, fixed, values, f=None):
    """Static solution of K u = f with ``u[fixed] = values``."""
    n = K.shape[0]
    u = np.zeros(n)
    u[fixed] = values
    free = np.setdiff1d(np.arange(n), fixed)
    rhs = -K[np.ix_(free, fixed)] @ np.asarray(values, float)
    if f is not None:
        rhs = rhs + f[free]
    u[free] = np.linalg.solve(K[np.ix_(free, free)], rhs)
    return u


def static_rest(K, f, contacts, cam_dof, cam_position):
    """Static rest of a structure on unilateral contacts, the cam contact a rigid support.

    Solves ``K u = f - B F`` with each contact either closed (``F = k p >= 0``) or open
    (``p <= 0``), the tappet face ``u[cam_dof]`` held at ``cam_position`` [m] by the cam
    while it pushes (a cam that would pull lets go), by trying every set of closed contacts
    (a lateral spring with its contact); where a part has no stiffness in a direction that no
    load acts in (a mechanism at rest) it stays where it is drawn. Of the sets that satisfy
    every condition, the one with most closed contacts (parts touching without load count as
    closed).

    Returns
    -------
    (u [m, rad], states (CLOSED/OPEN per contact), forces [N] per contact, cam force [N]) or
    None where no set is in equilibrium (a part that nothing holds against a load).
    """
    n = K.shape[0]
    B = contact_matrix(n, contacts)
    primary = [j for j, c in enumerate(contacts) if c.follows is None]
    scale = max(float(np.abs(f).max()), 1.0)
    best = None
    for mask in range(2 ** (len(primary) + 1)):
        cam_on = bool(mask & 1)
        closed = {j for i, j in enumerate(primary) if mask >> (i + 1) & 1}
        closed |= {j for j, c in enumerate(contacts) if c.follows in closed}
        Kc = K.copy()
        rhs = np.asarray(f, float).copy()
        for j in closed:
            c, b = contacts[j], B[:, j]
            Kc += c.stiffness * np.outer(b, b)
            rhs += c.stiffness * c.gap * b
        u = np.zeros(n)
        free = np.arange(n)
        if cam_on:
            u[cam_dof] = cam_position
            free = np.setdiff1d(free, [cam_dof])
        r = rhs[free] - Kc[np.ix_(free, [cam_dof])][:, 0] * u[cam_dof]
        Kff = Kc[np.ix_(free, free)]
        # scaled to a unit diagonal (translations and rotations alike), least squares with
        # one refinement: a mechanism without load takes no motion
        diag = np.diag(Kff)
        stiff = diag > 1e-12 * diag.max()
        d = np.where(stiff, 1.0 / np.sqrt(np.where(stiff, diag, 1.0)), 1.0)
        A = Kff * d[:, None] * d[None, :]
        y, *_ = np.linalg.lstsq(A, d * r, rcond=1e-12)
        y += np.linalg.lstsq(A, d * r - A @ y, rcond=1e-12)[0]
        sol = d * y
        if np.abs(Kff @ sol - r).max() > 1e-9 * scale:
            continue  # a part would accelerate: no equilibrium with this set
        u[free] = sol
        cam_force = float(Kc[cam_dof] @ u - rhs[cam_dof]) if cam_on else 0.0
        if cam_on and cam_force < -1e-9 * scale or not cam_on and u[cam_dof] < cam_position:
            continue
        p = B.T @ u - np.array([c.gap for c in contacts])
        forces = np.array([c.stiffness * p[j] if j in closed else 0.0 for j, c in
                           enumerate(contacts)])  # fmt: skip
        ok = all((forces[j] >= -1e-9 * scale) if j in closed else (p[j] <= 1e-12) for j in primary)
        if ok and (best is None or len(closed) + cam_on > best[0]):
            states = tuple(CLOSED if j in closed else OPEN for j in range(len(contacts)))
            best = (len(closed) + cam_on, (u, states, forces, max(cam_force, 0.0)))
    return None if best is None else best[1]


def prepare(case=None, damping_ratio=None):
    """Build the speed-independent parts of the dynamics of ``case`` (default case if None).

    Parameters
    ----------
    case : vtlib.case.Case or None
    damping_ratio : float or None
        Overrides the train's damping ratio [-].

    Returns
    -------
    TrainDynamics
    """
    from vtlib.case import as_case, check_coil_bind

    case = as_case(case)
    train = case.train
    if damping_ratio is not None:
        V.in_range("damping_ratio", damping_ratio, 0.0, 1.0, "")
        train = train.with_changes(damping_ratio=float(damping_ratio))
        case = replace(case, train=train)
    asm = train.assemble(train.cam_tappet.reference_stiffness)
    M = np.asarray(asm.M, float)
    Ks = np.asarray(asm.K_structure, float)
    Kf = np.asarray(asm.K, float)
    n = M.shape[0]
    cam = asm.cam_dof
    w2 = scipy.linalg.eigh(Kf, M, eigvals_only=True)
    freqs = np.sqrt(np.maximum(w2, 0.0)) / TWO_PI
    zeta = float(train.damping_ratio)
    modes = tuple(int(m) for m in train.damping_modes)
    alpha, beta, _ = train_damping(train)
    alpha, beta = float(alpha), float(beta)
    check_coil_bind(case)
    C = alpha * M + beta * Ks

    lash_id = train.roles["lash connection"]
    contacts = []
    for uc in asm.unilateral:
        damping = uc.damping if uc.damping is not None else beta * uc.stiffness
        contacts.append(
            LinearContact(
                uc.name,
                uc.dof_a,
                float(uc.sign_a),
                uc.dof_b,
                float(uc.sign_b),
                float(uc.stiffness),
                float(uc.gap),
                float(damping),
                uc.follows,
            )
        )
    lash_index = next(
        (
            k
            for k, uc in enumerate(asm.unilateral)
            if uc.connection == lash_id and uc.follows is None
        ),
        None,
    )
    if lash_index is None or asm.unilateral[lash_index].dof_b is None:
        raise ValueError(
            f"the lash connection {lash_id!r} must be a unilateral contact between two nodes"
        )
    # the joints (two-node unilateral contacts other than the lash, closed in full contact)
    # hold the cam-side parts together as one mechanism: its rigid mode follows the cam
    K_joined = Ks.copy()
    for uc, c in zip(asm.unilateral, contacts, strict=True):
        if c.dof_b is not None and uc.connection != lash_id:
            b = contact_matrix(n, [c])[:, 0]
            K_joined += c.stiffness * np.outer(b, b)
    cam_side = _component(K_joined, cam)
    # rigid mechanism mode: static shape of the joined structure with a unit tappet displacement
    idx_cam = np.flatnonzero(cam_side)
    phi_cam = np.zeros(n)
    phi_cam[idx_cam] = _prescribed_static(
        K_joined[np.ix_(idx_cam, idx_cam)], [int(np.searchsorted(idx_cam, cam))], [1.0]
    )
    lash = contacts[lash_index]
    dofs = [(lash.dof_a, lash.sign_a), (lash.dof_b, lash.sign_b)]
    on_cam = [cam_side[d] for d, _ in dofs]
    if on_cam[0] == on_cam[1]:
        raise ValueError(
            f"the lash connection {lash_id!r} must join the cam-side parts to the valve side"
        )
    # the lash: keep its penetration constant once the rigid train has taken it up
    (dc, sc), (dv, sv) = dofs if on_cam[0] else dofs[::-1]
    rate = sc * phi_cam[dc]
    if rate <= 0.0:
        raise ValueError(f"contact {lash.name!r} does not close as the tappet rises")
    lift_open = lash.gap / rate
    phi_valve = _prescribed_static(K_joined, [cam, dv], [0.0, -rate / sv])
    seat_index = next(
        (
            k
            for k, c in enumerate(contacts)
            if c.dof_b is None and c.follows is None and not cam_side[c.dof_a]
        ),
        None,
    )
    weight = np.asarray(asm.gravity_load, float)
    static_load = np.asarray(asm.preload, float) + weight
    rest = static_rest(Ks, static_load, contacts, cam, 0.0)
    if rest is None:
        raise ValueError(
            f"{train.origin}: the train has no static rest on the base circle: some part is "
            "held by neither the cam, the joints, the valve nor the seat against its weight"
        )
    phi = phi_cam + phi_valve
    m_eq = float(phi @ M @ phi)
    group_of_dof = _groups(np.abs(Ks) + np.abs(M))
    group_shapes = np.zeros((n, group_of_dof.max() + 1))
    group_shapes[np.arange(n), group_of_dof] = phi
    return TrainDynamics(
        case=case,
        assembly=asm,
        M=M,
        K_structure=Ks,
        K_full=Kf,
        C=C,
        contacts=tuple(contacts),
        phi_cam=phi_cam,
        phi_valve=phi_valve,
        lift_open=lift_open,
        static_load=static_load,
        u_static=rest[0],
        static_states=rest[1],
        rest_force=rest[3],
        cam_side=cam_side,
        alpha=alpha,
        beta=beta,
        damping_ratio=zeta,
        damping_modes=modes,
        natural_frequencies_hz=freqs,
        equivalent_mass=m_eq,
        seat_index=seat_index,
        lash_index=lash_index,
        group_of_dof=group_of_dof,
        group_shapes=group_shapes,
        pushrod_column=pushrod_column(train),
    )


# ---------------------------------------------------------------- contact laws of a case


def cam_law(
    case,
    oil_film=True,
    film="fast",
    force_rtol=1e-7,
    force_scale=1.0,
    film_evaluator=None,
    dry_table=None,
    squeeze_film=True,
    *,
    film_definition="separation",
    mixed_lubrication=None,
    reversal=True,
    bore_friction=True,
):
    """The cam-tappet law of ``case`` for the integrator (FilmLaw or DryLaw).

    ``squeeze_film``: with the oil film, add the rigid-isoviscous squeeze-film dashpot of the
    case's oil viscosity (``vtlib.dynamics.contact_law``); False: the quasi-steady film alone
    (and no squeeze film at the reversal). ``film_definition``: "separation" (the film's share
    of the approach h_s, docs/model.md section 5.1) or "central" (h_c). ``mixed_lubrication``:
    share the load with the asperities of the case's roughness data (None: where the case has
    them; True without them is an error). ``reversal``: the film from squeeze alone where
    |u_e| is below the law's reversal speed. ``bore_friction``: the tappet's bore friction
    (where the case gives its bore). The dry law's traction is the boundary friction of the
    case's surfaces (0 without roughness data).
    """
    V.choice("film_definition", film_definition, tuple(FILM_THICKNESS))
    V.boolean("reversal", reversal)
    V.boolean("bore_friction", bore_friction)
    geometry = case.train.cam_tappet
    roughness = geometry.roughness
    if mixed_lubrication is not None:
        V.boolean("mixed_lubrication", mixed_lubrication)
        if mixed_lubrication and roughness is None:
            raise ValueError(
                "mixed_lubrication=True needs the case's asperity data (valvetrain.json, cam "
                "tappet surfaces: 'asperity density [1/m^2]' and 'asperity tip radius [m]', or "
                "'Greenwood-Tripp group [-]'); the case has none"
            )
        if not mixed_lubrication:
            roughness = None
    bore = geometry.tappet_bore if bore_friction else None
    if dry_table is None:
        from vtlib.contact import dry_contact_table

        dry_table = dry_contact_table(case.train)
    approach = (
        _quiet_approach(dry_table) if hasattr(dry_table, "compliances") else dry_table.approach
    )
    width = geometry.cam_width
    if not oil_film:
        mu = geometry.roughness.boundary_friction if geometry.roughness is not None else 0.0
        return DryLaw(
            approach, width, rtol=force_rtol, force_scale=force_scale, traction_coefficient=mu,
            bore=bore,
        )  # fmt: skip
    if film_evaluator is None:
        if film == "fast":
            floor = REVERSAL_FLOOR if reversal and squeeze_film else 0.05
            film_evaluator = fast_film(case.lubricant, geometry.e_prime, floor)
        else:
            film_evaluator = direct_film(case.lubricant, geometry.e_prime)
    elif hasattr(film_evaluator, "evaluate"):
        film_evaluator = film_evaluator.evaluate
    eta0 = float(case.lubricant.eta0) if squeeze_film else None
    probe = film_evaluator(1e4, 0.02, 1.0, 1.0)
    if not all(hasattr(probe, f) for f in FILM_THICKNESS[film_definition]):
        warnings.warn(
            f"the film function gives no {'/'.join(FILM_THICKNESS[film_definition])} "
            f"(film_definition={film_definition!r}): the law uses the central film h_c "
            "(film_definition='central'); rebuild the EHL evaluator",
            UserWarning,
            stacklevel=2,
        )
        film_definition = "central"
    return FilmLaw(
        approach,
        film_evaluator,
        width,
        rtol=force_rtol,
        force_scale=force_scale,
        eta0=eta0,
        definition=film_definition,
        roughness=roughness,
        e_prime=geometry.e_prime,
        reversal_transit=REVERSAL_TRANSIT if reversal else None,
        bore=bore,
    )


def _quiet_approach(table):
    """The dry table's approach without its out-of-table warning (the loop meets light loads
    at every unloaded step; the analytic continuation is what the table documents)."""
    compliances = table.compliances

    def approach(force, radius, width):
        if force <= 0.0:
            return 0.0, 0.0
        w = force / width
        sec, tan, _ = compliances(w, radius)
        return w * sec, width / tan

    return approach


# lubricant fields that, with E', fix the EHL evaluator's table (eta0 aside)
_OIL_FIELDS = ("alpha", "rho0", "tau0", "viscosity_model", "density_model")


def fast_film(lubricant, e_prime, entrainment_floor=0.05):
    """The EHL evaluator's ``evaluate`` for ``lubricant`` and ``e_prime`` [Pa], |u_e| floored
    at ``entrainment_floor`` [m/s] (flagged; the evaluator's rule).

    The evaluator's table is made for one oil. For an oil that differs from the default only
    in its ambient viscosity eta0 (the notebook's viscosity slider), the default table is used
    with both surface speeds scaled by eta0/eta0_default: the film depends on eta0 and the
    speeds only through eta0 u_e and eta0 u_s (the speed and Eyring numbers), exactly for a
    Barus oil; with Roelands the pressure-viscosity curve keeps the default oil's shape (its
    index z moves with ln eta0, by about 15% for 12 -> 30 mPa s). Such states are flagged
    ``eta0-scaled``. Any other oil needs its own table (the evaluator's error says how).
    """
    from vtlib import ehl

    try:
        return ehl.film_evaluator(lubricant, e_prime, entrainment_floor=entrainment_floor).evaluate
    except ValueError:
        base = ehl.load_lubricant()
        if not all(getattr(base, k) == getattr(lubricant, k) for k in _OIL_FIELDS):
            raise
        evaluate = ehl.film_evaluator(base, e_prime, entrainment_floor=entrainment_floor).evaluate
    k = lubricant.eta0 / base.eta0

    def scaled(load_per_length, radius, u_e, u_s):
        fs = evaluate(load_per_length, radius, k * u_e, k * u_s)
        return _FlaggedFilm(fs, f"eta0-scaled; {fs.flag}" if fs.flag else "eta0-scaled")

    return scaled


def direct_film(lubricant, e_prime):
    """A film function with the evaluator's signature that runs the full EHL solver
    (``vtlib.ehl.solve_line_contact``, warm-started from its previous solution).

    Where the solver cannot give a steady film (``u_e`` too close to zero for a steady
    solution, or no convergence) the fast evaluator's state is used, its flag prefixed with
    ``direct failed:``; the count is in the function's ``failures`` attribute.
    """
    from vtlib import ehl

    last = {}

    def evaluate(load_per_length, radius, u_e, u_s):
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                res = ehl.solve_line_contact(
                    load_per_length,
                    radius,
                    e_prime,
                    u_e,
                    u_s,
                    lubricant,
                    previous=last.get("r"),
                )
            if not getattr(res, "converged", True):
                raise RuntimeError("not converged")
            last["r"] = res
            return res
        except Exception as exc:  # the direct solver may refuse a state; never mid-cycle
            evaluate.failures += 1
            if "fallback" not in last:
                last["fallback"] = fast_film(lubricant, e_prime)
            fs = last["fallback"](load_per_length, radius, u_e, u_s)
            return _FlaggedFilm(fs, f"direct failed: {type(exc).__name__}; {fs.flag}")

    evaluate.failures = 0
    return evaluate


@dataclass(frozen=True)
class _FlaggedFilm:
    state: object
    flag: str

    def __getattr__(self, name):
        return getattr(self.state, name)


# ---------------------------------------------------------------- simulate


def cycle_change(dynamics, lift, record, previous):
    """Largest relative change between two cycles' records [-] (the periodicity error).

    The valve lift over the whole cycle, relative to its largest value, and every contact
    force over the valve event (kinematic valve lift > 0), relative to its largest
    magnitude there (at least a thousandth of the largest contact force: a force that small
    is not weighed on its own scale). On the base circle the cam-side parts float on their
    contacts under their own weight; where they bounce after the closing (the pushrod on
    the tappet, the tappet on the cam) they need not repeat, and what
    they do there reaches the valve only as microns of rattle on its seat; the valve's own
    motion is in the lift (docs/model.md section 6).

    ``lift`` is the cam's tappet lift on the record's grid [m].
    """
    train = dynamics.case.train
    valve = dynamics.assembly.valve_lift_dof
    event = train.rocker_ratio * (np.asarray(lift) - train.lash_at_tappet) > 0.0
    a_lift, b_lift = -record["U"][:, valve], -previous["U"][:, valve]
    error = np.max(np.abs(a_lift - b_lift)) / max(np.max(np.abs(a_lift)), 1e-12)
    if np.any(event):
        a, b = record["Fc"][event], previous["Fc"][event]
        scale = np.max(np.abs(a), axis=0)
        scale = np.maximum(scale, max(1e-3 * scale.max(), 1e-12))
        error = max(error, float(np.max(np.abs(a - b) / scale)))
    return float(error)


def step_entry(result):
    """What :func:`step_note` reads of one run: (resolved [Hz], highest mode below the
    cut-off [Hz], cam step [deg], cut-off [Hz], steps per period), None if its step resolves
    every mode below the cut-off."""
    if not result.step_warning:
        return None
    st = result.settings
    return (
        1.0 / (st.steps_per_period * st.time_step),
        _top_mode(result.natural_frequencies_hz, st.cutoff_frequency_hz),
        float(st.cam_step_deg),
        float(st.cutoff_frequency_hz),
        float(st.steps_per_period),
    )


def step_check(
    dynamics, cam_speed_rpm, cam_step_deg, cutoff_frequency_hz=6000.0, steps_per_period=20.0
):
    """The step check of a run at ``cam_speed_rpm`` [r/min] and ``cam_step_deg`` [deg] without
    running it, as :func:`step_entry` gives it for a run (None where the step resolves every
    mode below the cut-off): for a notebook's :func:`step_note` over all its figures' settings.
    ``dynamics``: :func:`prepare`'s result; the other arguments as :func:`simulate`'s."""
    speed = V.positive("cam_speed_rpm", cam_speed_rpm, "r/min")
    step = V.positive("cam_step_deg", cam_step_deg, "deg")
    n_steps, omega, dt = _step_grid(step, speed)
    freqs = dynamics.natural_frequencies_hz
    message, _ = _check_step(
        freqs, dt, omega, cutoff_frequency_hz, steps_per_period, dynamics.alpha, dynamics.beta
    )
    if message is None:
        return None
    return (
        1.0 / (steps_per_period * dt),
        _top_mode(freqs, cutoff_frequency_hz),
        360.0 / n_steps,
        float(cutoff_frequency_hz),
        float(steps_per_period),
    )


def step_note(results) -> str | None:
    """One note for a set of runs whose steps do not resolve the train's modes below the
    cut-off, saying what that means for what they show; None if every step resolves them.
    A notebook gives it once for its figure instead of a warning per run. ``results``:
    SimulationResults or their :func:`step_entry`."""
    entries = [r if isinstance(r, tuple) or r is None else step_entry(r) for r in results]
    warned = [e for e in entries if e is not None]
    if not warned:
        return None
    lo, hi = (f"{f(e[0] for e in warned):.0f}" for f in (min, max))
    steps = sorted({round(e[2], 6) for e in warned})
    runs, verb = (
        ("The run", "resolves")
        if len(entries) == 1
        else (f"{len(warned)} of {len(entries)} runs", "resolve")
    )
    return (
        f"{runs} (cam step {', '.join(f'{x:g}' for x in steps)} deg) {verb} the train's modes "
        f"only up to {lo if lo == hi else f'{lo}-{hi}'} Hz "
        f"({warned[0][4]:g} steps per period), below its modes up to "
        f"{max(e[1] for e in warned):.0f} Hz (the cut-off {warned[0][3]:.0f} Hz). What "
        "follows the cam's motion (the spring and inertia force over the event, the valve "
        "lift, the DTE) is resolved; the ringing of the higher modes after an impact (the "
        "take-up and seating impacts, the bounces) is integrated with a period error of "
        "(omega dt)^2/12 and less damping than the physical: those peaks are read to the cycle "
        "spread and to the step study of notebook 05, not as converged values."
    )


def _coil_bind_warning(spring, frame):
    """The result's coil-bind warning: the simulated valve lift beyond the lift at which the
    spring reaches its solid length (installed length less solid length)."""
    if spring.solid_length is None:
        return None
    top = float(np.nanmax(frame["valve lift [m]"].to_numpy(dtype=float)))
    bind = spring.installed_length - spring.solid_length
    if not top > bind:
        return None
    return (
        f"the valve's lift reaches {1e3 * top:.2f} mm, beyond the {1e3 * bind:.2f} mm at which "
        f"the spring closes to its solid length {1e3 * spring.solid_length:.4g} mm (coil bind, "
        "the valve tossed off the cam): the model's linear spring does not stop the coils "
        "there, so what follows in that cycle does not hold"
    )


def _buckling_warning(column, margin):
    """The result's buckling warning: the pushrod's smallest margin below BUCKLING_MARGIN."""
    if not margin < BUCKLING_MARGIN:
        return None
    return (
        f"the pushrod's compression comes within {margin:.2f} times its critical load "
        f"({column.critical_load:.0f} N, {column.method}, {column.end_conditions}); below "
        f"{BUCKLING_MARGIN:g} a real pushrod's crookedness and its seats' eccentricity can "
        "buckle it"
    )


def _step_grid(cam_step_deg, cam_speed_rpm):
    """The run's grid: (steps per revolution, 360 deg over a whole number of at least 8 steps;
    the cam speed [rad/s]; the time step [s])."""
    n_steps = max(int(round(360.0 / cam_step_deg)), 8)
    omega = cam_speed_rpm * TWO_PI / 60.0
    return n_steps, omega, TWO_PI / n_steps / omega


def _top_mode(freqs, cutoff_hz):
    """The train's highest mode at or below the cut-off [Hz] (0 if none)."""
    freqs = np.asarray(freqs, dtype=float)
    below = freqs[(freqs > 0.0) & (freqs <= cutoff_hz)]
    return float(below.max()) if below.size else 0.0


def _check_step(freqs, dt, omega, cutoff_hz, steps_per_period, alpha, beta):
    f_top = _top_mode(freqs, cutoff_hz)
    dt_needed = 1.0 / (steps_per_period * f_top) if f_top > 0 else math.inf
    step_needed_deg = math.degrees(omega * dt_needed)
    message = None
    if dt > dt_needed * (1.0 + 1e-9):
        above = freqs[freqs > cutoff_hz]
        tail = ""
        if above.size:
            w = TWO_PI * above.min()
            zeta = 0.5 * (alpha / w + beta * w)
            tail = (
                f"; modes above {cutoff_hz:.0f} Hz (from {above.min():.0f} Hz) are left to the "
                f"Rayleigh beta term (damping ratio {zeta:.2f} there)"
            )
        message = (
            f"time step {dt:.3g} s resolves modes up to {1.0 / (steps_per_period * dt):.0f} Hz "
            f"({steps_per_period:g} steps per period) but the highest mode below the cut-off "
            f"{cutoff_hz:.0f} Hz is at {f_top:.0f} Hz: a cam step of {step_needed_deg:.3g} deg "
            f"or less would resolve it{tail}"
        )
    return message, step_needed_deg


class _CycleRunner:
    """The integrator, the excitation on the step grid and the cycle loop of one run."""

    def __init__(self, dynamics, law, omega, n_steps, max_bisection, threshold, oil):
        from vtlib.cam import flat_tappet_kinematics

        case = dynamics.case
        profile = case.cam
        r_b = case.train.cam_tappet.base_radius
        self.dynamics, self.law, self.omega, self.n_steps = dynamics, law, omega, n_steps
        self.threshold, self.oil = threshold, oil
        dtheta = TWO_PI / n_steps
        self.dt = dt = dtheta / omega
        self.t = 0.0
        groups = KinematicGroups(dynamics.group_of_dof, dynamics.group_shapes, threshold)
        self.integ = NewmarkContactIntegrator(
            dynamics.M,
            dynamics.K_structure,
            dynamics.C,
            dynamics.static_load,
            None,
            dynamics.contacts,
            cam_dof=dynamics.assembly.cam_dof,
            cam_law=law,
            cam_damping_factor=dynamics.beta,
            max_bisection=max_bisection,
            cam_damping_min_force=0.0,
            groups=groups,
        )
        theta = dtheta * np.arange(n_steps + 1)
        self.theta_grid = theta
        s_g = np.asarray(profile.lift(theta), float)
        sdot_g = omega * np.asarray(profile.velocity(theta), float)
        sddot_g = omega**2 * np.asarray(profile.acceleration(theta), float)
        kin = flat_tappet_kinematics(profile, r_b, omega, theta)
        R_g = np.asarray(kin.radius_of_curvature, float)
        ue_g = np.asarray(kin.entrainment_velocity, float)
        us_g = np.asarray(kin.sliding_velocity, float)
        self.s_g, self.sdot_g, self.R_g, self.ue_g, self.us_g = s_g, sdot_g, R_g, ue_g, us_g
        # the contact law's kinematics: R, u_e, u_s, the contact offset e = s' [m], the
        # tappet's velocity as the cam's lift rate [m/s] (the bore friction) and the rate of
        # u_e, omega^2 (s' + 2 s''')/2 [m/s^2] (the reversal's criterion)
        jerk_g = np.asarray(profile.jerk(theta), float)
        due_g = 0.5 * omega**2 * (sdot_g / omega + 2.0 * jerk_g)
        kin_g = (R_g, ue_g, us_g, sdot_g / omega, sdot_g, due_g)

        def excitation(t):
            """Excitation inside a step (located contact switches): cubic Hermite
            interpolation of the lift and its rate between the grid points, linear for the
            film kinematics."""
            x = math.fmod(t, n_steps * dt) / dt
            i = min(int(x), n_steps - 1)
            tau = x - i
            s0, s1, v0_, v1_ = s_g[i], s_g[i + 1], sdot_g[i], sdot_g[i + 1]
            h00 = 2 * tau**3 - 3 * tau**2 + 1
            h10 = tau**3 - 2 * tau**2 + tau
            h01 = -2 * tau**3 + 3 * tau**2
            h11 = tau**3 - tau**2
            lift = h00 * s0 + h10 * dt * v0_ + h01 * s1 + h11 * dt * v1_
            rate = h00 * v0_ + h10 * dt * sddot_g[i] + h01 * v1_ + h11 * dt * sddot_g[i + 1]
            k = tuple(float((1 - tau) * arr[i] + tau * arr[i + 1]) for arr in kin_g)
            return float(lift), float(rate), _NO_FORCING, k

        self.excitation = excitation
        self.grid = [
            (
                float(s_g[i]),
                float(sdot_g[i]),
                _NO_FORCING,
                tuple(float(arr[i]) for arr in kin_g),
            )
            for i in range(n_steps + 1)
        ]

    def initial_state(self):
        """Static start on the base circle (:func:`static_rest`): the valve on its seat under
        the preload and its weight, every other part resting where its weight puts it (the
        parts on the cam with the contact force ``rest_force``, below the separation
        threshold, at the approach the law gives for it). Without gravity they touch without
        load (with the film, at the gap where it carries the separation threshold: a film
        carries some load at any gap)."""
        dyn, integ, grid = self.dynamics, self.integ, self.grid
        s0, kin0 = grid[0][0], grid[0][3]
        cam = dyn.assembly.cam_dof

        def approach(F):
            if self.oil:
                return self.law.law(F, kin0)[0]
            return self.law.approach(F, kin0[0], self.law.width)[0]

        def rest(position):
            return static_rest(dyn.K_structure, dyn.static_load, dyn.contacts, cam, position)

        u0, lin0, f_lin, F0 = rest(s0)
        if F0 > 0.0:
            for _ in range(3):  # the approach under the resting parts' weight
                u0, lin0, f_lin, F0 = rest(s0 - approach(F0))
        elif self.oil:
            u0, lin0, f_lin, _ = rest(s0 - approach(self.threshold))
            F0 = self.threshold
        v0 = dyn.phi_cam * grid[0][1]
        forces0 = np.concatenate([[F0], f_lin])
        state = {
            "lin": tuple(lin0),
            "forces": forces0,
            "penetration_rate": np.zeros(integ.nc),
            "cam_force": F0,
            "cam_elastic": F0,
            "cam_stiffness": 0.0,
            "cam_mode": "closed" if self.oil or F0 > 0.0 else "open",
            # the film under the resting parts (the squeeze dashpot's first step; at rest it
            # carries nothing, so the start stays static)
            "cam_info": self.law.law(F0, grid[0][3])[2] if self.oil else None,
        }
        a0 = integ.initial_acceleration(u0, v0, grid[0][2], forces0, state, grid[0][1])
        X = np.concatenate([u0, v0, a0])
        return X, state

    def cycle(self, X, state, first=0, last=None):
        """Integrate steps ``first`` to ``last`` of a cycle (default: the whole cycle) from
        ``X, state`` at step ``first``; returns the new X, state and the record."""
        integ, grid, dt, excitation = self.integ, self.grid, self.dt, self.excitation
        n = integ.n
        last = self.n_steps if last is None else last
        m = last - first + 1
        U = np.empty((m, n))
        Vv = np.empty((m, n))
        A = np.empty((m, n))
        Fc = np.empty((m, integ.nc))
        info = [None] * m
        K_c = np.full(m, np.nan)
        events = []
        U[0], Vv[0], A[0], Fc[0] = X[:n], X[n : 2 * n], X[2 * n :], state["forces"]
        sol0 = state.get("cam_solution")
        info[0] = sol0.info if sol0 is not None else None
        K_c[0] = state.get("cam_stiffness", np.nan)
        unconverged = 0
        F_prev3 = F_prev2 = F_prev1 = state["cam_elastic"]
        t0 = self.t
        for k, i in enumerate(range(first, last), start=1):
            t = t0 + (i - first) * dt
            # quadratic extrapolation of the elastic force: the law's film state is solved at
            # this guess and carried by its tangent within 0.1 % of it (contact_law)
            guess = 3.0 * (F_prev1 - F_prev2) + F_prev3
            state["cam_guess"] = min(max(guess, 0.5 * F_prev1), 2.0 * F_prev1)
            X, state, _ = integ.advance(t, X, dt, state, excitation, grid[i + 1], 0, events)
            F_prev3, F_prev2, F_prev1 = F_prev2, F_prev1, state["cam_elastic"]
            sol = state["cam_solution"]
            if not (sol.converged and state["active_set_converged"]):
                unconverged += 1
            U[k], Vv[k], A[k], Fc[k] = X[:n], X[n : 2 * n], X[2 * n :], state["forces"]
            info[k] = sol.info
            K_c[k] = sol.stiffness
        self.t = t0 + (last - first) * dt
        record = {
            "U": U,
            "V": Vv,
            "A": A,
            "Fc": Fc,
            "info": info,
            "K_c": K_c,
            "events": events,
            "unconverged": unconverged,
            "t0": t0,
        }
        return X, state, record


def simulate(
    case=None,
    cam_speed_rpm=2000.0,
    cam_step_deg=0.1,
    oil_film=True,
    *,
    film="fast",
    damping_ratio=None,
    max_cycles=8,
    min_cycles=2,
    periodicity_tolerance=1e-3,
    force_rtol=1e-7,
    separation_fraction=0.01,
    cutoff_frequency_hz=6000.0,
    steps_per_period=20.0,
    max_bisection=6,
    dynamics=None,
    film_evaluator=None,
    dry_table=None,
    law=None,
    warn=True,
    step_warning=True,
    squeeze_film=True,
    film_definition="separation",
    mixed_lubrication=None,
    reversal=True,
    bore_friction=True,
):
    """Valve-train elastic dynamics over cam cycles until periodic (docs/model.md section 6).

    Parameters
    ----------
    case : vtlib.case.Case or None
        The case (``vtlib.load_case()``); the default case if None.
    cam_speed_rpm : float
        Camshaft speed [r/min], > 0.
    cam_step_deg : float
        Cam-angle step [deg]; rounded so that a whole number of steps makes 360 deg.
    oil_film : bool
        Film in series with the dry contact (the paper's model); False: dry contact alone.
    film : {"fast", "direct"}
        The fast EHL evaluator, or the full EHL solver at every evaluation (slow).
    damping_ratio : float or None
        Overrides the train's Rayleigh damping ratio [-].
    max_cycles, min_cycles : int
        Cycle limits; the run stops once periodic after at least ``min_cycles``.
    periodicity_tolerance : float
        Largest relative change between two cycles [-] (:func:`cycle_change`).
    force_rtol : float
        Tolerance of the step-level contact iteration, relative to
        ``max(force, separation threshold)`` [-].
    separation_fraction : float
        Separation threshold as a fraction of the spring preload through the rocker ratio [-].
    cutoff_frequency_hz : float
        Modes up to this frequency [Hz] must be resolved by ``steps_per_period`` steps per period
        (20: period error (omega dt)^2/12 below 1%), else a warning names the cam step that would
        resolve them. The default 6 kHz takes in the first two modes of the default train (0.94
        and 5.1 kHz), those the Rayleigh fit is made on; the modes above are left to the beta
        term. Average acceleration does not damp an unresolved mode numerically: what rings
        there is damped only as the physical damping says.
    max_bisection : int
        Halvings of a step in which a contact opens or closes.
    dynamics : TrainDynamics or None
        Prebuilt ``prepare(case)`` (reused across speeds).
    film_evaluator, dry_table : optional prebuilt EHL evaluator and dry contact table.
    law : optional cam-tappet law object (overrides ``oil_film``/``film``; for tests).
    warn : bool
        Issue the step check and the buckling check as a ``UserWarning`` each (both are also
        in the result); False: neither.
    step_warning : bool
        False leaves the step check to the result's ``step_warning`` alone (a notebook gives
        it once for its runs, :func:`step_note`) and still warns of the buckling margin.
    squeeze_film : bool
        With the oil film: the squeeze-film dashpot of a rigid cylinder approaching a plane
        through an isoviscous film, on the film's share of the approach rate, only while the
        film thins (``vtlib.dynamics.contact_law``; a rigid-isoviscous estimate, valid where
        the film is much thicker than the elastic deflection). False: the quasi-steady film
        alone, without squeeze damping (the comparison case).
    film_definition : {"separation", "central", "minimum"}
        The film thickness of the total law: the film's share of the approach h_s (default,
        docs/model.md section 5.1), the central film h_c (the first design) or the minimum
        film h_min.
    mixed_lubrication : bool or None
        Share the load with the asperities of the case's roughness data (section 5.2); None:
        where the case has them.
    reversal : bool
        The film from squeeze alone where |u_e| is below the law's reversal speed (section
        5.3); False: the quasi-steady film there too, the evaluator's floor flagged.
    bore_friction : bool
        The tappet's bore friction on its axial motion (section 5.4), where the case gives
        its bore.

    Returns
    -------
    SimulationResult
    """
    t_start = time.perf_counter()
    speed = V.positive("cam_speed_rpm", cam_speed_rpm, "r/min")
    step_deg = V.in_range("cam_step_deg", cam_step_deg, 1e-4, 10.0, "deg")
    if step_deg <= 0:
        raise ValueError(f"cam_step_deg must be > 0 deg, got {cam_step_deg!r}")
    V.choice("film", film, ("fast", "direct"))
    V.positive("periodicity_tolerance", periodicity_tolerance, "")
    V.positive("force_rtol", force_rtol, "")
    V.positive("separation_fraction", separation_fraction, "")
    V.positive("cutoff_frequency_hz", cutoff_frequency_hz, "Hz")
    V.positive("steps_per_period", steps_per_period, "")
    for name, flag in (
        ("oil_film", oil_film),
        ("warn", warn),
        ("step_warning", step_warning),
        ("squeeze_film", squeeze_film),
    ):
        V.boolean(name, flag)
    max_cycles = V.integer("max_cycles", max_cycles, 1)
    min_cycles = V.integer("min_cycles", min_cycles, 1)
    max_bisection = V.integer("max_bisection", max_bisection, 0)
    if not 1 <= min_cycles <= max_cycles:
        raise ValueError(
            f"need 1 <= min_cycles <= max_cycles, got min_cycles={min_cycles}, "
            f"max_cycles={max_cycles}"
        )
    if dynamics is None:
        dynamics = prepare(case, damping_ratio=damping_ratio)
    elif damping_ratio is not None and abs(damping_ratio - dynamics.damping_ratio) > 0:
        dynamics = prepare(dynamics.case, damping_ratio=damping_ratio)
    case = dynamics.case
    train = case.train
    ratio = float(train.rocker_ratio)
    threshold = separation_fraction * float(train.spring_preload) * ratio
    if law is None:
        law = cam_law(
            case, oil_film, film, force_rtol, threshold, film_evaluator, dry_table, squeeze_film,
            film_definition=film_definition, mixed_lubrication=mixed_lubrication,
            reversal=reversal, bore_friction=bore_friction,
        )  # fmt: skip
    oil = bool(getattr(law, "oil_film", oil_film))
    squeeze = bool(getattr(law, "eta0", None) is not None)

    n_steps, omega, dt = _step_grid(step_deg, speed)
    step_message, step_needed = _check_step(
        dynamics.natural_frequencies_hz,
        dt,
        omega,
        cutoff_frequency_hz,
        steps_per_period,
        dynamics.alpha,
        dynamics.beta,
    )
    if step_message and warn and step_warning:
        warnings.warn(step_message, UserWarning, stacklevel=2)
    settings = SimulationSettings(
        cam_speed_rpm=speed,
        cam_step_deg=360.0 / n_steps,
        time_step=dt,
        oil_film=oil,
        film=film,
        squeeze_film=squeeze,
        damping_ratio=dynamics.damping_ratio,
        damping_modes=dynamics.damping_modes,
        rayleigh_alpha=dynamics.alpha,
        rayleigh_beta=dynamics.beta,
        force_rtol=force_rtol,
        separation_threshold=threshold,
        periodicity_tolerance=periodicity_tolerance,
        max_cycles=max_cycles,
        min_cycles=min_cycles,
        cutoff_frequency_hz=cutoff_frequency_hz,
        steps_per_period=steps_per_period,
        max_bisection=int(max_bisection),
        film_definition=str(getattr(law, "definition", "dry")),
        mixed_lubrication=getattr(law, "sharing", None) is not None,
        reversal=getattr(law, "reversal_transit", None) is not None,
        bore_friction=getattr(law, "bore", None) is not None,
    )

    run = _CycleRunner(dynamics, law, omega, n_steps, max_bisection, threshold, oil)
    X, state = run.initial_state()
    periodicity_error = math.inf
    cycles = 0
    records = []  # the last SPREAD_CYCLES cycles
    history = []
    for cycles in range(1, max_cycles + 1):  # noqa: B007
        X, state, rec = run.cycle(X, state)
        if records:
            periodicity_error = cycle_change(dynamics, run.s_g, rec, records[-1])
            history.append(periodicity_error)
        records = [*records[-(SPREAD_CYCLES - 1) :], rec]
        if cycles >= min_cycles and periodicity_error <= periodicity_tolerance:
            break
    unconverged = records[-1]["unconverged"]

    def frame_of(rec):
        return _frame(
            dynamics,
            settings,
            run.theta_grid,
            dt,
            run.s_g,
            run.sdot_g,
            run.R_g,
            run.ue_g,
            run.us_g,
            rec["U"],
            rec["V"],
            rec["Fc"],
            rec["info"],
            rec["K_c"],
            rec["events"],
            rec["t0"],
            omega,
            oil,
            threshold,
            law,
        )

    frame, ev, summary = frame_of(records[-1])
    buckling_warning = _buckling_warning(dynamics.pushrod_column, summary["buckling_margin"])
    if buckling_warning and warn:
        warnings.warn(buckling_warning, UserWarning, stacklevel=2)
    coil_bind_warning = _coil_bind_warning(dynamics.case.train.spring, frame)
    if coil_bind_warning and warn:
        warnings.warn(coil_bind_warning, UserWarning, stacklevel=2)
    # a periodic run's last two cycles (those its periodicity compares); otherwise the last
    # SPREAD_CYCLES, whose spread says how far its figures can be read
    periodic = periodicity_error <= periodicity_tolerance
    earlier = records[-2:-1] if periodic else records[:-1]
    cycle_frames = (*(frame_of(r)[0] for r in earlier), frame)
    converged = bool(periodicity_error <= periodicity_tolerance and unconverged == 0)
    return SimulationResult(
        frame=frame,
        periodicity_error=periodicity_error,
        converged=converged,
        settings=settings,
        cycles=cycles,
        natural_frequencies_hz=dynamics.natural_frequencies_hz,
        buckling_margin=summary["buckling_margin"],
        buckling_warning=buckling_warning,
        step_warning=step_message,
        resolved_step_deg=step_needed,
        events=ev,
        seating_velocity=summary["seating"],
        separated=summary["separated"],
        jumped=summary["jumped"],
        bounced=summary["bounced"],
        bounce_height=summary["bounce_height"],
        bounce_count=summary["bounce_count"],
        unconverged_steps=unconverged,
        wall_time=time.perf_counter() - t_start,
        periodicity_history=tuple(history),
        cycle_frames=cycle_frames,
        coil_bind_warning=coil_bind_warning,
    )


def _frame(
    dyn,
    settings,
    theta,
    dt,
    s,
    sdot,
    R,
    ue,
    us,
    U,
    Vv,
    Fc,
    info,
    K_c,
    events,
    t0,
    omega,
    oil,
    threshold,
    law,
):
    case = dyn.case
    train = case.train
    geometry = train.cam_tappet
    asm = dyn.assembly
    valve = asm.valve_lift_dof
    ratio = float(train.rocker_ratio)
    nrow = theta.size
    lift = -U[:, valve]
    kin_lift = np.maximum(ratio * (s - train.lash_at_tappet), 0.0)
    force, unloaded, contact = frame_columns(
        law, info, Fc[:, 0], threshold, s, geometry.base_radius, omega,
        geometry.composite_roughness,
    )  # fmt: skip
    i_lash = 1 + dyn.lash_index
    lash_force = Fc[:, i_lash]
    seat_force = Fc[:, 1 + dyn.seat_index] if dyn.seat_index is not None else np.zeros(nrow)
    seat = seat_force > 0.0
    K_c_col = np.where(unloaded, np.nan, K_c)
    # the closing impact: the first seat closure after the maximum valve lift (it ends the
    # valve event; closures before it are opening-side chatter, after it bounces)
    i_max = int(np.argmax(lift))
    seat_vel = np.full(nrow, np.nan)
    ev_rows = []
    names = ["cam-tappet"] + [c.name for c in dyn.contacts]
    seat_ci = 1 + dyn.seat_index if dyn.seat_index is not None else None
    closing = None
    bounce_starts = np.zeros(nrow, int)
    for t_ev, ci, old, new, rate in events:
        if ci > 0 and dyn.contacts[ci - 1].follows is not None:
            continue  # a lateral spring switches with its joint
        ang = math.degrees(omega * (t_ev - t0))
        ev_rows.append((ang, names[ci], str(old), str(new), float(rate)))
        if ci != seat_ci:
            continue
        k = min(int(math.ceil((t_ev - t0) / dt - 1e-9)), nrow - 1)
        if new is True and old is False and closing is None and k > i_max:
            closing = k
            seat_vel[k] = abs(rate)
        elif new is False and old is True and closing is not None:
            bounce_starts[k] += 1  # the valve leaves its seat again
    ev = pd.DataFrame(
        ev_rows,
        columns=["cam_angle [deg]", "contact", "from", "to", "penetration rate before [m/s]"],
    )
    # bounce: off the seat again after the closing impact
    bounce = np.zeros(nrow, bool)
    if closing is not None:
        bounce[closing:] = ~seat[closing:]
    bounce_count = int(bounce_starts.sum())
    kin_open = kin_lift > 0.0
    # the train comes apart anywhere from the cam to the valve: the cam-tappet contact, a
    # joint or the lash carries less than the separation threshold
    chain = [1 + k for k in _joints(dyn)] + [i_lash]
    apart = unloaded | np.any(Fc[:, chain] < threshold, axis=1)
    separation = apart & kin_open
    jump = separation & (kin_lift > JUMP_LIFT_FRACTION * kin_lift.max())
    pushrod = np.asarray(asm.pushrod_axial_force(U), float)
    coil = _spring_end_forces(train, U)
    frame = pd.DataFrame(
        {
            "time [s]": theta / omega,
            "cam lift [m]": s,
            "contact force [N]": force,
            "K_c [N/m]": K_c_col,
            **{k: v for k, v in contact.items() if k != "film flag"},
            "u_e [m/s]": ue,
            "u_s [m/s]": us,
            "radius of curvature [m]": R,
            "valve lift [m]": lift,
            "kinematic valve lift [m]": kin_lift,
            "DTE [m]": lift - kin_lift,
            "valve velocity [m/s]": -Vv[:, valve],
            "valve seating velocity [m/s]": seat_vel,
            "pushrod axial force (compression +) [N]": pushrod,
            "pushrod stress (compression +) [Pa]": pushrod / asm.pushrod_area,
            "valve spring force, retainer (compression +) [N]": coil[0],
            "valve spring force, seat (compression +) [N]": coil[1],
            "pushrod buckling margin [-]": dyn.pushrod_column.margin(pushrod),
            "pushrod lateral mode [Hz]": dyn.pushrod_column.loaded_lateral_frequency_hz(pushrod),
            **{f"{dyn.contacts[k].name} force [N]": Fc[:, 1 + k] for k in _joints(dyn)},
            "lash force [N]": lash_force,
            "seat force [N]": seat_force,
            "unloaded": unloaded,
            "separation": separation,
            "jump": jump,
            "seat contact": seat,
            "bounce": bounce,
            "bounce starts [-]": bounce_starts,
            "film flag": contact["film flag"],
        },
        index=pd.Index(np.degrees(theta), name="cam_angle [deg]"),
    )
    margin = float(np.min(dyn.pushrod_column.margin(pushrod)))
    summary = {
        "buckling_margin": margin,
        "seating": float(seat_vel[closing]) if closing is not None else math.nan,
        "separated": bool(separation.any()),
        "jumped": bool(jump.any()),
        "bounced": bool(bounce.any()),
        "bounce_count": bounce_count,
        "bounce_height": float(lift[bounce].max()) if bounce.any() else 0.0,
    }
    return frame, ev, summary


def _spring_end_forces(train, U):
    """The valve spring's internal force [N], compression positive, in its element at the
    retainer and in its element at the seat: the preload plus the element's rate times its
    shortening (one element: both the same; surge: they differ by the coil's inertia)."""
    out = []
    for eid in (train.spring.elements[0], train.spring.elements[-1]):
        e = train.element(eid)
        (ia, a), (ib, b) = ((train._global_dof(n, e.axis), train.node(n)) for n in e.nodes)
        ua = U[:, ia] if ia >= 0 else 0.0
        ub = U[:, ib] if ib >= 0 else 0.0
        # elongation along the element, from node b towards node a
        direction = (a.z - b.z) if e.axis == "z" else (a.x - b.x)
        elongation = (ua - ub) * np.sign(direction)
        out.append(train.spring_preload - e.stiffness * elongation)
    return out


def _joints(dyn):
    """Indices of the joints among ``dyn.contacts``: unilateral two-node contacts other than
    the lash (their lateral springs aside)."""
    return [
        k
        for k, c in enumerate(dyn.contacts)
        if c.follows is None and c.dof_b is not None and k != dyn.lash_index
    ]


# ---------------------------------------------------------------- helpers for studies


def case_with(
    case=None,
    valve_lash=None,
    spring_preload=None,
    damping_ratio=None,
    viscosity=None,
    gravity=None,
    spring_elements=None,
):
    """A copy of ``case`` with some parameters changed (the notebook's sliders).

    Parameters
    ----------
    case : vtlib.case.Case or None  (default case)
    valve_lash : float or None  [m]
    spring_preload : float or None  [N]
    damping_ratio : float or None  [-]
    viscosity : float or None  ambient oil viscosity eta0 [Pa s]
    gravity : float or None  [m/s^2]  (0: the weight of the parts left out)
    spring_elements : int or None  the valve spring's element count (1: the paper's 20-DOF
        layout, without spring surge)
    """
    from vtlib.case import as_case

    case = as_case(case)
    changes = {}
    if valve_lash is not None:
        changes["valve_lash"] = V.non_negative("valve_lash", valve_lash, "m")
    if spring_preload is not None:
        changes["spring_preload"] = V.positive("spring_preload", spring_preload, "N")
    if damping_ratio is not None:
        changes["damping_ratio"] = V.in_range("damping_ratio", damping_ratio, 0.0, 1.0, "")
    if gravity is not None:
        changes["gravity"] = V.non_negative("gravity", gravity, "m/s^2")
    if spring_elements is not None:
        changes["spring_elements"] = spring_elements  # checked by the train's loader
    new = {}
    if changes:
        new["train"] = case.train.with_changes(**changes)
    if viscosity is not None:
        new["lubricant"] = replace(case.lubricant, eta0=V.positive("viscosity", viscosity, "Pa s"))
    return replace(case, **new) if new else case


def rigid_train_force(case, theta, cam_speed_rpm, dynamics=None):
    """Quasi-static cam-tappet force of the case's train taken as rigid [N].

    ``vtlib.cam.rigid_train_contact_force`` with the case's spring, rocker ratio and lash and
    the train's kinetic-energy mass at the tappet (``TrainDynamics.equivalent_mass``, from the
    assembled mass matrix): the one rigid-train force of every notebook and figure.

    Parameters
    ----------
    case : vtlib.case.Case
    theta : float or array  [rad]  cam angles
    cam_speed_rpm : float  [r/min]
    dynamics : TrainDynamics, optional  ``prepare(case)``, if already at hand
    """
    from vtlib.cam import rigid_train_contact_force

    if dynamics is None:
        dynamics = prepare(case)
    train = case.train
    return rigid_train_contact_force(
        case.cam,
        theta,
        cam_speed_rpm,
        train.spring_rate,
        train.spring_preload,
        train.rocker_ratio,
        train.lash_at_tappet,
        dynamics.equivalent_mass,
    )


def rigid_jump_speed_rpm(dynamics, n_points=7200):
    """Cam speed [r/min] above which a rigid train would leave the cam.

    The rigid train's contact force ``m_eq omega^2 s'' + r (F_0 + k r (s - lash_t))`` (the
    quasi-static force of ``vtlib.cam.rigid_train_contact_force``) first reaches zero where
    ``s'' < 0`` at ``omega^2 = r (F_0 + k r (s - lash_t)) / (m_eq (-s''))``; ``m_eq`` is the
    kinetic-energy mass of the rigid train at the tappet (``TrainDynamics.equivalent_mass``).
    The elastic train separates near this speed, earlier where its vibration adds to the
    inertia.
    """
    train = dynamics.case.train
    profile = dynamics.case.cam
    theta = np.linspace(0.0, TWO_PI, n_points, endpoint=False)
    s = np.asarray(profile.lift(theta))
    acc = np.asarray(profile.acceleration(theta))
    r = float(train.rocker_ratio)
    lash_t = float(train.lash_at_tappet)
    ok = (s > lash_t) & (acc < 0.0)
    spring = r * (train.spring_preload + train.spring_rate * r * (s[ok] - lash_t))
    omega2 = spring / (dynamics.equivalent_mass * (-acc[ok]))
    return float(np.sqrt(omega2.min()) * 60.0 / TWO_PI)


def jump_speed(
    case=None,
    low_rpm=1000.0,
    high_rpm=6000.0,
    tolerance_rpm=25.0,
    dynamics=None,
    **simulate_options,
):
    """Lowest cam speed [r/min] at which the train jumps (bisection on ``result.jumped``).

    ``low_rpm`` must not jump and ``high_rpm`` must; ``simulate_options`` go to ``simulate``.
    Returns (speed [r/min], result just above it).
    """
    if dynamics is None:
        dynamics = prepare(case)
    opts = dict(warn=False)
    opts.update(simulate_options)

    def run(rpm):
        return simulate(dynamics=dynamics, cam_speed_rpm=rpm, **opts)

    if run(low_rpm).jumped:
        raise ValueError(f"low_rpm = {low_rpm} r/min already jumps; give a lower speed")
    hi_result = run(high_rpm)
    if not hi_result.jumped:
        raise ValueError(f"high_rpm = {high_rpm} r/min does not jump; give a higher speed")
    lo, hi = float(low_rpm), float(high_rpm)
    while hi - lo > tolerance_rpm:
        mid = 0.5 * (lo + hi)
        r = run(mid)
        if r.jumped:
            hi, hi_result = mid, r
        else:
            lo = mid
    return hi, hi_result


def time_one_cycle(
    dynamics,
    law,
    cam_speed_rpm,
    cam_step_deg=0.1,
    start_state=None,
    window_steps=None,
    max_cycles=8,
    periodicity_tolerance=1e-3,
):
    """Wall time [s] of one cycle of the stepping (the benchmark's measurement).

    Without ``start_state`` the cycles first run to periodicity (not timed); then one cycle
    (or ``window_steps`` steps centred on the cam event, from the state at its start) is
    timed. Returns a dict: seconds (wall), cpu_seconds (this process's processor time, less
    sensitive to other load on the machine), steps, film_calls (film evaluations in the timed
    part, the load sharing's included),
    start_state (X, state at the start of the timed cycle, to time another law from it).
    """
    speed = V.positive("cam_speed_rpm", cam_speed_rpm, "r/min")
    n_steps, omega, _ = _step_grid(cam_step_deg, speed)
    train = dynamics.case.train
    threshold = 0.01 * float(train.spring_preload) * float(train.rocker_ratio)
    oil = bool(getattr(law, "oil_film", True))
    run = _CycleRunner(dynamics, law, omega, n_steps, 6, threshold, oil)
    if start_state is None:
        X, state = run.initial_state()
        prev = None
        for _ in range(max_cycles):
            X, state, rec = run.cycle(X, state)
            lift = rec["Fc"][:, 0]
            if prev is not None and np.max(np.abs(lift - prev)) <= periodicity_tolerance * max(
                np.max(np.abs(lift)), 1e-12
            ):
                break
            prev = lift
        # keep the cycle records for a windowed run from another law
        start_state = {"X": X.copy(), "state": dict(state), "record": rec}
    X, state = start_state["X"].copy(), dict(start_state["state"])
    first, last = 0, n_steps
    if window_steps is not None:
        window_steps = int(min(window_steps, n_steps))
        centre = n_steps // 2
        first = max(centre - window_steps // 2, 0)
        last = first + window_steps
        rec = start_state["record"]
        # the state at step ``first`` of the periodic cycle
        X = np.concatenate([rec["U"][first], rec["V"][first], rec["A"][first]])
        forces = rec["Fc"][first].copy()
        state = dict(state)
        state["forces"] = forces
        state["lin"] = tuple(CLOSED if f > 0.0 else OPEN for f in forces[1:])
        state["cam_force"] = state["cam_elastic"] = float(forces[0])
        state["cam_mode"] = "closed" if forces[0] > 0.0 else ("closed" if oil else "open")
        state["cam_stiffness"] = float(np.nan_to_num(rec["K_c"][first]))
        state.pop("cam_solution", None)
        state["cam_info"] = rec["info"][first]
        run.t = first * run.dt
    calls = [0]
    film = getattr(law, "film", None)
    holders = [h for h in (law, getattr(law, "sharing", None)) if h is not None]
    if film is not None:

        def counted(*args):
            calls[0] += 1
            return film(*args)

        for holder in holders:
            holder.film = counted
    try:
        t = time.perf_counter()
        cpu = time.process_time()
        run.cycle(X, state, first, last)
        seconds = time.perf_counter() - t
        cpu = time.process_time() - cpu
    finally:
        if film is not None:
            for holder in holders:
                holder.film = film
    return {
        "seconds": seconds,
        "cpu_seconds": cpu,
        "steps": last - first,
        "film_calls": calls[0],
        "start_state": start_state,
    }
