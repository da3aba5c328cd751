"""The coupled valve-train dynamics on the default case (docs/model.md sections 5 and 6)."""

import copy
import dataclasses
import math
import warnings

import numpy as np
import pytest

import vtlib
from vtlib import dynamics
from vtlib.dynamics.newmark import OPEN, NewmarkContactIntegrator


@pytest.fixture(scope="module")
def law(case, dyn):
    threshold = 0.01 * case.train.spring_preload * case.train.rocker_ratio
    # the train's own tests without the tappet's bore friction (tests/test_friction.py has it)
    return dynamics.cam_law(case, oil_film=True, force_scale=threshold, bore_friction=False)


@pytest.fixture(scope="module")
def run_1500(dyn, law):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return dynamics.simulate(dynamics=dyn, cam_speed_rpm=1500.0, cam_step_deg=0.1, law=law)


def test_kinematic_shapes_follow_the_rocker_ratio(case, dyn):
    ratio = case.train.rocker_ratio
    valve = dyn.assembly.valve_lift_dof
    # rigid mechanism: unit tappet lift, no strain energy
    assert dyn.phi_cam[dyn.assembly.cam_dof] == pytest.approx(1.0), "unit tappet lift"
    energy = abs(dyn.phi_cam @ dyn.K_structure @ dyn.phi_cam) / dyn.K_structure.max()
    assert energy < 1e-6, f"the rigid mechanism strains nothing (round-off, relative): {energy:.2g}"
    # the valve opens by the rocker ratio times the tappet lift once the lash is taken up
    assert -dyn.phi_valve[valve] == pytest.approx(ratio, rel=1e-9), "valve lift = r x tappet"
    assert dyn.lift_open == pytest.approx(case.train.lash_at_tappet, rel=1e-9), (
        "the lash is taken up at lash / r of tappet lift"
    )


def test_parts_rest_where_their_weight_puts_them(case, dyn):
    """Static start: the joints only push, so each part rests on the one below it. The
    rocker's centre of gravity lies on the valve side of its pivot, so it rests on the valve
    tip (the lash closed under its weight moment) and lifts its cup off the pushrod (the
    clearance sits at the cup); the tappet and the pushrod rest on the cam with their
    weight, below the separation threshold; the valve sits on its seat under the preload
    less its weight and the rocker's push on its tip; nothing accelerates."""
    train = case.train
    g = train.gravity
    masses = train.part_masses()
    x0, x1 = train.node("n5").x, train.node("n8").x  # rocker from pushrod cup to valve pad
    x_pad = train.node("n8").x - train.node("n6").x
    pad_force = g * masses["rocker arm"] * (0.5 * (x0 + x1)) / x_pad
    assert pad_force > 0.0, "the rocker's valve side is heavier"
    weight = g * (masses["tappet"] + masses["pushrod"])
    assert dyn.rest_force == pytest.approx(weight, rel=1e-9), (
        f"tappet and pushrod on the cam by statics: {dyn.rest_force:.4f} vs {weight:.4f} N"
    )
    threshold = 0.01 * train.spring_preload * train.rocker_ratio
    assert 0.0 < dyn.rest_force < threshold, "resting, below the separation threshold"
    law = dynamics.cam_law(case, oil_film=False)
    from vtlib.dynamics.train import _CycleRunner

    run = _CycleRunner(dyn, law, 100.0, 1800, 6, threshold, False)
    X, state = run.initial_state()
    n = dyn.M.shape[0]
    names = [c.name for c in dyn.contacts]
    forces = dict(zip(names, state["forces"][1:], strict=True))
    assert state["forces"][0] == pytest.approx(dyn.rest_force, rel=1e-9), "the start's force"
    assert forces["tappet-pushrod"] == pytest.approx(g * masses["pushrod"], rel=1e-9), (
        "the pushrod rests on the tappet with its weight"
    )
    assert forces["pushrod-rocker"] == 0.0 and forces["pushrod-rocker (x)"] == 0.0, "cup open"
    assert forces["valve lash"] == pytest.approx(pad_force, rel=1e-9), "the rocker on the tip"
    # the valve, its retainer and half the spring (its other half rests on the head)
    valve_side_weight = g * (
        masses["valve"] + masses["retainer and keepers"] + 0.5 * train.spring_mass
    )
    spring_relief = train.spring_rate * X[train.dof_index("n9", "z")]
    assert forces["valve seat"] == pytest.approx(
        train.spring_preload - valve_side_weight - pad_force - spring_relief, rel=1e-9
    ), "seat force: the preload less the valve side's weight, the rocker's and the relief"
    # the clearance: the cup stands off the pushrod by the lash, less the valve tip's rise on
    # its seat and stem under the preload (3.9 um), through the rocker ratio (to 1 %: the
    # rocker and the pushrod deflect a little under their weight)
    cup = dyn.contacts[names.index("pushrod-rocker")]
    gap = -(cup.sign_a * X[cup.dof_a] + cup.sign_b * X[cup.dof_b])
    tip_rise = X[train.dof_index("n9", "z")]
    assert gap == pytest.approx((train.valve_lash - tip_rise) / train.rocker_ratio, rel=0.01), (
        "the clearance at the cup, to 1 %"
    )
    # the start is static: the accelerations are those of round-off
    acc = np.abs(X[2 * n :]).max()
    assert acc < 1e-6 * g, f"a static start: accelerations of round-off, {acc:.2g} m/s^2"
    # without gravity the parts touch without load
    weightless = dynamics.prepare(dynamics.case_with(case, gravity=0.0))
    assert weightless.rest_force == 0.0


def test_dry_train_settles_back_on_the_cam_and_repeats(dyn):
    """At 1000 r/min the dry train's tappet and pushrod, tossed as the valve seats and the
    train unloads, bounce on the base circle and come to rest on it under their weight well
    before the opening ramp: the run repeats, and the ramp takes up the clearance without
    striking parts left floating (no spike above the main-event peak). (From about 1200
    r/min they are still bouncing when the ramp arrives: notebook 07.)"""
    r = dynamics.simulate(
        dynamics=dyn, cam_speed_rpm=1000.0, cam_step_deg=0.1, oil_film=False, warn=False
    )
    f = r.frame
    assert r.converged, f"periodic: error {r.periodicity_error:.2g}"
    # at rest (after the bounces) well before the opening ramp starts near 102 deg: resting,
    # not floating (force 0) nor still bouncing (a force of order newtons)
    base = f["cam lift [m]"].abs() < 1e-9
    before_ramp = base & (f.index > 60.0) & (f.index < 100.0)
    np.testing.assert_allclose(
        f.loc[before_ramp, "contact force [N]"],
        dyn.rest_force,
        rtol=0.02,
        err_msg="on the base circle the parts rest on the cam with their weight, to 2 %",
    )
    # the lash take-up on the opening ramp loads the train less than the cam's acceleration
    # pulse on the flank that follows (without gravity the parts float on the base circle and
    # the ramp strikes them: there the take-up spike is the peak)
    take_up = f.loc[(f.index > 95.0) & (f.index < 120.0), "contact force [N]"].max()
    flank = f.loc[(f.index >= 120.0) & (f.index < 180.0), "contact force [N]"].max()
    assert take_up < flank, f"take-up {take_up:.0f} N below the flank's {flank:.0f} N"


def test_parts_tossed_off_the_cam_fly_a_free_parabola(case, dyn):
    """Free flight (docs/model.md section 6): the tappet and the pushrod, which rest on the
    cam with the clearance at the rocker's cup, lifted off the base circle and tossed upward,
    carry no contact force from the cam or the cup and no damping force across the open gaps,
    so their rigid coordinate q = phi^T M U / (phi^T M phi) obeys q'' = phi^T f_weight /
    (phi^T M phi) = -g, a constant: Newmark integrates it exactly (their own vibration,
    released from the static sag, and the joint between them are internal to q)."""
    from vtlib.dynamics.train import _CycleRunner

    train = case.train
    threshold = 0.01 * train.spring_preload * train.rocker_ratio
    law = dynamics.cam_law(case, oil_film=False)
    omega = 1000.0 * 2 * math.pi / 60
    run = _CycleRunner(dyn, law, omega, 3600, 6, threshold, False)
    X, state = run.initial_state()
    integ, n = run.integ, dyn.M.shape[0]
    tossed = np.isin(
        dyn.group_of_dof,
        [dyn.group_of_dof[train.dof_index(node, "z")] for node in ("n1", "n3")],
    )
    phi = np.where(tossed, dyn.phi_cam, 0.0)
    m = phi @ dyn.M @ phi
    accel = (phi @ dyn.static_load) / m
    assert accel == pytest.approx(-train.gravity, rel=1e-9)
    cup = [c.name for c in dyn.contacts].index("pushrod-rocker")
    V0, gap0 = 0.02, 5e-6  # [m/s], [m]: rises 25 um, below the 167 um clearance at the cup
    u0 = X[:n] + gap0 * phi
    v0 = V0 * phi
    forces = np.zeros(integ.nc)
    forces[1:] = state["forces"][1:]
    state = dict(state, forces=forces, cam_force=0.0, cam_elastic=0.0, cam_mode="open")
    state.pop("cam_info", None)
    a0 = integ.initial_acceleration(u0, v0, np.zeros(0), forces, state, 0.0)
    X = np.concatenate([u0, v0, a0])
    q0 = phi @ dyn.M @ u0 / m
    t, dt = 0.0, run.dt
    flight = 0.95 * 2 * V0 / -accel
    qs, ts = [], []
    while t + dt < flight:
        X, state, _ = integ.advance(t, X, dt, state, run.excitation)
        t += dt
        assert state["cam_mode"] == "open" and state["lin"][cup] == OPEN
        qs.append(phi @ dyn.M @ X[:n] / m)
        ts.append(t)
    ts = np.array(ts)
    expected = q0 + V0 * ts + 0.5 * accel * ts**2
    rise = np.max(np.abs(np.array(qs) - q0))
    assert rise > 15e-6
    err = np.max(np.abs(np.array(qs) - expected)) / rise
    assert err < 1e-9, f"free flight departs from the parabola by {err:.2e} of its rise (1e-9)"


def test_the_tappets_bounces_on_the_base_circle_are_resolved(case, dyn):
    """Why a dry run below the jump speed need not repeat (docs/model.md section 6): not an
    unresolved impact. After the closing the tappet bounces on the dry base circle, and the
    intervals between its bounces shrink by the restitution e of the contact's dashpot: at
    0.1 and 0.025 deg alike, and a little above the linear oscillator's exp(-pi zeta /
    sqrt(1 - zeta^2)) for the tappet's mass on K_d with zeta = beta omega / 2 (0.70: a contact
    that cannot pull lets go earlier). What keeps tossing it is the pushrod bouncing in its
    seat on the tappet."""
    tappet = case.train.element("I")
    mass = tappet.material.rho * tappet.section.A * tappet.length
    law = dynamics.cam_law(case, oil_film=False)
    _, k_d = law.approach(20.0, case.train.cam_tappet.base_radius, law.width)
    zeta = 0.5 * dyn.beta * math.sqrt(k_d / mass)
    linear = math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta**2))
    ratios = []
    for step in (0.1, 0.025):
        r = dynamics.simulate(
            dynamics=dyn, cam_speed_rpm=1500.0, cam_step_deg=step, oil_film=False,
            max_cycles=2, min_cycles=2, warn=False,
        )  # fmt: skip
        f = r.frame
        late = f.loc[f.index > 300.0, "contact force [N]"].to_numpy()
        closed = late > 1.5  # above the parts' 0.98 N weight on the cam
        starts = f.index[f.index > 300.0][1:][closed[1:] & ~closed[:-1]].to_numpy()
        q = np.diff(starts)[1:] / np.diff(starts)[:-1]
        q = q[(q > 0.5) & (q < 1.0)]  # successive bounces, not a new toss
        assert q.size >= 4, f"{step} deg: bounces at {starts}"
        ratios.append(float(np.median(q)))
    assert linear < ratios[0] < linear + 0.1, (ratios, linear)
    assert ratios[1] == pytest.approx(ratios[0], abs=0.03), "the same restitution at 1/4 step"


def test_undamped_free_vibration_of_the_train_conserves_energy(dyn):
    """The train in full contact (linearised) without damping, cam at rest, released from a
    mix of its first modes: the Newmark energy stays constant."""
    M, K = dyn.M, dyn.K_full
    n = M.shape[0]
    integ = NewmarkContactIntegrator(M, K, np.zeros((n, n)), np.zeros(n), np.zeros((n, 1)))
    w2, modes = np.linalg.eig(np.linalg.solve(M, K))
    order = np.argsort(w2.real)
    u0 = 1e-5 * modes[:, order[:3]].real.sum(axis=1)
    X = np.concatenate([u0, np.zeros(n), np.linalg.solve(M, -K @ u0)])
    dt = 1e-5
    state = {"lin": (), "penetration_rate": np.zeros(0)}

    def energy(X):
        u, v = X[:n], X[n : 2 * n]
        return 0.5 * v @ M @ v + 0.5 * u @ K @ u

    e0 = energy(X)
    for _ in range(2000):
        X, state = integ.step(X, dt, (0.0, 0.0, np.zeros(1), None), state)
    assert energy(X) == pytest.approx(e0, rel=1e-9), (
        "Newmark average acceleration conserves the energy of a linear undamped system"
        " (round-off over 2000 steps)"
    )


def _static_open_valve(dyn, law, s, kin):
    """Static equilibrium with the joints and the lash closed and the valve off its seat, by
    bisection on the contact force: an independent solve of K U = f with the cam-tappet
    total law."""
    n = dyn.M.shape[0]
    K = dyn.K_structure.copy()
    f0 = np.array(dyn.assembly.preload, float) + dyn.assembly.gravity_load
    for j, c in enumerate(dyn.contacts):
        if j == dyn.seat_index:
            continue
        b = np.zeros(n)
        b[c.dof_a] += c.sign_a
        b[c.dof_b] += c.sign_b
        K += c.stiffness * np.outer(b, b)
        f0 = f0 + c.stiffness * c.gap * b
    e = np.zeros(n)
    e[dyn.assembly.cam_dof] = 1.0
    U0, U1 = np.linalg.solve(K, f0), np.linalg.solve(K, e)
    cam = dyn.assembly.cam_dof

    def residual(F):
        return s - (U0[cam] + F * U1[cam]) - law.law(F, kin)[0]

    lo, hi = 1.0, 5000.0
    for _ in range(80):
        mid = math.sqrt(lo * hi)
        if residual(mid) > 0:
            lo = mid
        else:
            hi = mid
    F = math.sqrt(lo * hi)
    U = U0 + F * U1
    return F, -U[dyn.assembly.valve_lift_dof]


def test_quasi_static_limit(case, dyn, law):
    # 100 r/min: inertia 1/400 of that at 2000 r/min. (Much slower runs with the same cam step
    # leave every mode unresolved, omega dt >> 1, where average acceleration keeps whatever
    # rings at the Nyquist frequency undamped: the step check warns of it.)
    rpm = 100.0
    r = dynamics.simulate(
        dynamics=dyn, cam_speed_rpm=rpm, cam_step_deg=0.1, law=law, warn=False, max_cycles=4
    )
    f = r.frame
    train = case.train
    theta = np.radians(f.index.values)
    rigid = dynamics.rigid_train_force(case, theta, rpm, dynamics=dyn)
    kin = f["kinematic valve lift [m]"].values
    open_ = kin > 0.2 * kin.max()
    force = f["contact force [N]"].values
    # the rigid train's quasi-static force, within 1 %: at the lightest of these angles
    # (450 N) the elastic deflection (450 N over the 8.6 MN/m the cam sees) relieves the
    # spring by 3.5 N and the weight, which the rigid force leaves out, by 0.7 N
    off = np.max(np.abs(force[open_] / rigid[open_] - 1.0))
    assert off < 0.01, f"the rigid train's force within 1 % (elastic relief, weight): {off:.3%}"
    # the static spring force at the valve's actual lift through the rocker ratio, closer:
    # what is left is the weight (0.7 N) and the inertia at 100 r/min (m_eq omega^2 s'')
    spring = train.rocker_ratio * (
        train.spring_preload + train.spring_rate * f["valve lift [m]"].values
    )
    off = np.max(np.abs(force[open_] / spring[open_] - 1.0))
    assert off < 0.003, f"the spring force at the actual lift within 0.3 %: {off:.3%}"
    # the coil's own force at the retainer and at the seat: the preload and the rate times
    # the lift, to the spring's weight (0.49 N) and the stem's compression under ~450 N
    for end in ("retainer", "seat"):
        coil = f[f"valve spring force, {end} (compression +) [N]"].values
        gap = np.max(np.abs(coil[open_] - spring[open_] / train.rocker_ratio))
        assert gap < 1.0, f"the coil force at the {end} is the static spring's within 1 N: {gap}"
    # valve lift = kinematic lift minus the static elastic deflection (independent static
    # solve at a few angles), within 2 % of that deflection
    omega = rpm * 2 * math.pi / 60
    for i in np.flatnonzero(open_)[::25]:
        kin_i = (
            f["radius of curvature [m]"].iat[i],
            f["u_e [m/s]"].iat[i],
            f["u_s [m/s]"].iat[i],
        )
        F_s, lift_s = _static_open_valve(dyn, law, f["cam lift [m]"].iat[i], kin_i)
        deflection = kin[i] - lift_s
        assert deflection > 0
        # the dynamic run at 100 r/min still carries inertia and a little ringing
        assert f["valve lift [m]"].iat[i] == pytest.approx(lift_s, abs=0.02 * deflection), (
            f"valve lift vs an independent static solve within 2 % of the elastic deflection"
            f" ({deflection * 1e6:.1f} um) at {f.index[i]:.1f} deg"
        )
        assert force[i] == pytest.approx(F_s, rel=2e-3), (
            f"contact force vs the static solve within 0.2 % at {f.index[i]:.1f} deg"
        )
    assert omega > 0


def test_contact_force_never_negative_and_frame_consistent(run_1500, case):
    f = run_1500.frame
    assert f.index.name == "cam_angle [deg]"
    for column in dynamics.COLUMNS:
        assert column in f.columns
    assert (f["contact force [N]"] >= 0).all(), "a contact never pulls"
    for joint in ("tappet-pushrod", "pushrod-rocker", "lash", "seat"):
        assert (f[f"{joint} force [N]"] >= 0).all(), f"the {joint} contact pulls"
    np.testing.assert_allclose(
        f["DTE [m]"],
        f["valve lift [m]"] - f["kinematic valve lift [m]"],
        atol=1e-15,
        err_msg="DTE = dynamic - kinematic valve lift",
    )
    area = math.pi / 4 * (0.008**2 - (0.008 - 2 * 0.0012) ** 2)
    np.testing.assert_allclose(
        f["pushrod stress (compression +) [Pa]"] * area,
        f["pushrod axial force (compression +) [N]"],
        rtol=1e-6,
        err_msg="pushrod stress = axial force over the 8 x 1.2 mm tube's area",
    )
    # film values are missing exactly where the contact is unloaded, and the flag says why
    loaded = ~f["unloaded"]
    assert f.loc[loaded, ["h_c [m]", "K_oil [N/m]", "K_c [N/m]"]].notna().all().all()
    assert f.loc[~loaded, "h_c [m]"].isna().all()
    assert f.loc[~loaded, "film flag"].str.startswith("unloaded").all()
    # K_c is the series combination of K_fa (film and asperities, K_oil + K_asp) and K_d
    kc = f.loc[loaded, "K_c [N/m]"]
    kf, kd = f.loc[loaded, "K_fa [N/m]"], f.loc[loaded, "K_d [N/m]"]
    np.testing.assert_allclose(
        kc, kf * kd / (kf + kd), rtol=1e-9, err_msg="K_c = K_fa K_d/(K_fa + K_d)"
    )
    np.testing.assert_allclose(
        kf, f.loc[loaded, "K_oil [N/m]"] + f.loc[loaded, "K_asp [N/m]"], rtol=1e-9,
        err_msg="K_fa = K_oil + K_asp (a parallel pair)",
    )  # fmt: skip
    # below the jump speed the main event repeats. The valve lash chatters on the base
    # circle after the closing impact (it closes at about 12, 67 and 99 deg at 0.01-0.03
    # m/s); those light impacts settle slowly and whether they lock in within the cycle limit
    # is sensitive to round-off (this run: periodic after 4 cycles; with rounding changes of
    # 1e-11 in the film it stayed at 3e-3 to 9e-3 over 8), so the test asks only what repeats
    # either way (docs/model.md section 6)
    before, last = run_1500.cycle_frames[-2:]
    force = last["contact force [N]"]
    change = float((force - before["contact force [N]"]).abs().max() / force.max())
    assert change <= 2e-3, f"the cam force repeats to 0.2 % of its peak: {change:.2g}"
    assert run_1500.periodicity_error < 2e-2, (
        f"the lash chatter repeats to 2 %: {run_1500.periodicity_error:.2g}"
    )


@pytest.mark.parametrize("oil_film", [True, False])
def test_joints_never_pull_at_any_speed_of_the_sweep(dyn, law, oil_film):
    """The tappet-pushrod and pushrod-cup joints only push (docs/model.md section 1): over the
    sweep's range, below and far above the jump, their forces are never tensile beyond
    round-off. (Bilateral joints pulled with -202 N at 1925 r/min, -547 N at 3000.)"""
    opts = dict(law=law) if oil_film else dict(oil_film=False)
    for rpm in (300.0, 1300.0, 2300.0, 3200.0, 4000.0):
        r = dynamics.simulate(
            dynamics=dyn,
            cam_speed_rpm=rpm,
            cam_step_deg=0.5,
            max_cycles=2,
            warn=False,
            **opts,
        )
        f = r.frame
        scale = f["contact force [N]"].max()
        for joint in ("tappet-pushrod", "pushrod-rocker"):
            low = f[f"{joint} force [N]"].min()
            assert low >= -1e-9 * scale, f"{joint} pulls with {low:.3g} N at {rpm:.0f} r/min"
        if rpm >= 2300.0:
            assert (f["pushrod-rocker force [N]"] == 0.0).any(), "above the jump the cup opens"


def test_dry_run_has_no_film(dyn, case):
    r = dynamics.simulate(
        dynamics=dyn, cam_speed_rpm=1000.0, cam_step_deg=0.2, oil_film=False, warn=False
    )
    f = r.frame
    assert not r.settings.oil_film
    assert f["h_c [m]"].isna().all() and f["K_oil [N/m]"].isna().all()
    loaded = ~f["unloaded"]
    np.testing.assert_allclose(
        f.loc[loaded, "K_c [N/m]"], f.loc[loaded, "K_d [N/m]"], err_msg="dry: K_c = K_d"
    )
    assert (f["contact force [N]"] >= 0).all()


@pytest.mark.parametrize(
    "rpm, oil_film",
    [
        # main-event peak at 0.1 -> 0.05 deg (its cycle spread): dry 1000 r/min 693.9 -> 694.0
        # N; dry 1500 882.5 (0.6) -> 886.0 N; film 1500 880.2 -> 883.2 N; film 1800 1313.6 ->
        # 1306.7 (6.1) N
        (1000.0, False),
        (1500.0, False),
        (1500.0, True),
        pytest.param(
            1800.0,
            True,
            marks=pytest.mark.xfail(
                strict=True,
                reason="with the law on h_s and the surge spring, halving the 0.1 deg step "
                "moves the 1800 r/min peak by 0.62 % (1309.8 -> 1301.6 N), above the 0.5 % "
                "the step is meant to hold this close to the jump",
            ),
        ),
    ],
)
def test_halving_the_step_changes_the_peak_force_little(dyn, law, rpm, oil_film):
    """Below the jump speed (2190 r/min with the film) the main event's peak contact force
    (the flank, kinematic lift above 10 %) changes by less than 0.5 % on halving the step,
    beyond its cycle-to-cycle spread where a run does not repeat (the tossed tappet and
    pushrod still bouncing when the next opening ramp takes them up)."""
    from vtlib import studies

    key = "peak contact force, main event [N]"
    opts = dict(law=law) if oil_film else dict(oil_film=False)
    peaks, spreads = [], []
    for step in (0.1, 0.05):
        r = dynamics.simulate(
            dynamics=dyn, cam_speed_rpm=rpm, cam_step_deg=step, warn=False, **opts
        )
        assert not r.jumped, f"{rpm:.0f} r/min is below the jump speed"
        peaks.append(studies.summarise_frame(r.frame)[key])
        spreads.append(studies.cycle_spread(r.cycle_frames)[key])
    change = abs(peaks[1] / peaks[0] - 1.0)
    allowed = 0.005 + (spreads[0] + spreads[1]) / peaks[0]
    assert change < allowed, f"{peaks} N: {100 * change:.2f} % (allowed {100 * allowed:.2f} %)"


def test_separation_where_the_cam_out_accelerates_the_train(case, dyn, law):
    rigid = dynamics.rigid_jump_speed_rpm(dyn)
    r = dynamics.simulate(
        dynamics=dyn, cam_speed_rpm=1.15 * rigid, cam_step_deg=0.2, law=law, warn=False
    )
    f = r.frame
    assert r.jumped, "at 1.15 times the rigid-train jump speed the follower jumps"
    first = f.index[f["jump"]].min()
    # the cam falls away faster than the spring can pull the train after it: s'' < 0 there
    assert case.cam.acceleration(math.radians(first)) < 0.0, f"s'' < 0 at {first:.1f} deg"
    slow = dynamics.simulate(
        dynamics=dyn, cam_speed_rpm=0.3 * rigid, cam_step_deg=0.2, law=law, warn=False
    )
    assert not slow.jumped, "at 0.3 times the rigid-train jump speed it follows the cam"


def test_valve_bounce_is_flagged(dyn, law):
    r = dynamics.simulate(dynamics=dyn, cam_speed_rpm=3500.0, cam_step_deg=0.2, law=law, warn=False)
    f = r.frame
    assert r.bounced
    bounce = f["bounce"].values
    # a bounce is off the seat, after the valve had closed once following the maximum lift
    assert not f["seat contact"].values[bounce].any()
    first = np.argmax(bounce)
    assert f["seat contact"].values[:first].any()
    # above the jump speed the valve slams onto its seat and bounces well off it ...
    assert r.bounce_height > 50e-6, f"bounce of tens of um: {r.bounce_height * 1e6:.1f} um"
    assert r.bounce_count >= 1, "it leaves its seat again"
    assert r.seating_velocity > 1.0, f"seats at over 1 m/s: {r.seating_velocity:.2f} m/s"
    # ... at low speed it lands on the closing ramp (0.30 mm over 20 deg: the valve's ramp
    # speed r omega ds/dtheta is 0.16 m/s at 1000 r/min): at most a rebound of microns
    slow = dynamics.simulate(
        dynamics=dyn, cam_speed_rpm=1000.0, cam_step_deg=0.2, law=law, warn=False
    )
    assert slow.bounce_height < 10e-6, f"rebound of microns: {slow.bounce_height * 1e6:.2f} um"
    assert slow.seating_velocity < 0.2, (
        f"seats on the ramp, near its speed: {slow.seating_velocity:.3f} m/s"
    )


def test_seating_velocity_is_the_closing_impact_at_the_ramp_velocity(case, dyn, law):
    """At 300 r/min the valve closes on the closing ramp: its seating velocity, the valve's
    closing speed at the closing impact (the first seat closure after the maximum lift), is
    the ramp's velocity through the rocker ratio, r |s'(theta)| omega, at the closing angle,
    less the train's unloading: the valve side's compliance C_v (the static deflection under
    the preload over the preload) gives back k C_v of every metre the spring extends, so
    v = r |s'| omega / (1 + k C_v) (0.992 of the ramp's; measured 0.9925 at 100 and 200
    r/min), to 0.5 % (the spring's surge rings a little at 300 r/min: 0.9895). The studies
    read the same number; the bounce after it is counted and measured."""
    from vtlib import modal, studies

    rpm = 300.0
    r = dynamics.simulate(dynamics=dyn, cam_speed_rpm=rpm, cam_step_deg=0.1, law=law, warn=False)
    ev = r.events
    closures = ev[(ev["contact"] == "valve seat") & (ev["to"] == "True")]
    peak = r.frame["valve lift [m]"].idxmax()
    after = closures[closures["cam_angle [deg]"] > peak]
    theta = after["cam_angle [deg]"].iloc[0]
    omega = rpm * 2 * math.pi / 60
    train = case.train
    ramp = train.rocker_ratio * abs(case.cam.velocity(math.radians(theta))) * omega
    compliance = modal.static_response(train).static_valve_deflection / train.spring_preload
    expected = ramp / (1.0 + train.spring_rate * compliance)
    assert 230.0 < theta < 250.0, "on the closing ramp"
    assert r.seating_velocity == pytest.approx(expected, rel=0.005), (
        f"the ramp velocity through the ratio, unloading included, to 0.5 %: "
        f"{r.seating_velocity:.5f} vs {expected:.5f} m/s"
    )
    assert studies.summarise_frame(r.frame)["seating velocity [m/s]"] == r.seating_velocity
    # bounces: the seat reopening after the closing impact, counted; microns high here
    reopen = ev[(ev["contact"] == "valve seat") & (ev["to"] == "False")]
    assert r.bounce_count == int((reopen["cam_angle [deg]"] > theta).sum())
    assert r.bounce_count >= 1 and 0.0 < r.bounce_height < 5e-6


def test_a_slender_pushrod_gets_a_buckling_warning(case, dyn, law):
    """The result carries the pushrod's smallest buckling margin over the cycle (its critical
    load over its compression, the frame's column) and a warning below
    vtlib.modal.BUCKLING_MARGIN: the default 8 x 1.2 mm tube keeps a margin above 2 at
    1000 r/min; a 5 x 0.8 mm tube (Euler's load 784 N) does not."""
    from vtlib import modal, studies

    r = dynamics.simulate(dynamics=dyn, cam_speed_rpm=1000.0, cam_step_deg=0.2, law=law, warn=False)
    margin = r.frame["pushrod buckling margin [-]"]
    assert r.buckling_margin == margin.min() > modal.BUCKLING_MARGIN and r.buckling_warning is None
    compression = r.frame["pushrod axial force (compression +) [N]"].max()
    assert r.buckling_margin == pytest.approx(
        dyn.pushrod_column.critical_load / compression, rel=1e-12
    ), "critical load over the largest compression"
    assert studies.summarise_frame(r.frame)["pushrod buckling margin min [-]"] == r.buckling_margin
    slim = dataclasses.replace(
        case,
        train=case.train.with_changes(pushrod_outer_diameter=0.005, pushrod_wall_thickness=8e-4),
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        # the step check left to the result: the buckling warning is the one given
        thin = dynamics.simulate(
            slim, cam_speed_rpm=1000.0, cam_step_deg=0.2, max_cycles=2, step_warning=False
        )
    assert [str(w.message).split(" (")[0] for w in caught] == [
        thin.buckling_warning.split(" (")[0]
    ], "one warning, the buckling margin's"
    assert thin.step_warning, "the step check is in the result"
    assert thin.buckling_margin < modal.BUCKLING_MARGIN and "Euler" in thin.buckling_warning
    # the lateral mode under the compression, f sqrt(1 - P/P_cr), beside the train
    f = r.frame["pushrod lateral mode [Hz]"]
    assert f.min() < dyn.pushrod_column.lateral_frequency_hz < f.max() + 1e-9


def test_the_coil_force_at_retainer_and_seat_is_the_spring_law_at_low_speed(case):
    """The coil's internal force (notebook 05): at 100 r/min, quasi-static, the retainer-end
    element's force follows F_closed + k z_valve within 0.3 % of its peak (the valve stem's
    compliance and the parts' inertia); with the valve closed the seat-end element's force
    exceeds it by the weight of the coil between their midpoints, m g (N - 1)/N."""
    train = case.train
    r = dynamics.simulate(case, cam_speed_rpm=100.0, cam_step_deg=0.5, warn=False)
    f = r.frame
    retainer = f["valve spring force, retainer (compression +) [N]"].to_numpy()
    seat = f["valve spring force, seat (compression +) [N]"].to_numpy()
    lift = f["valve lift [m]"].to_numpy()
    closed = lift <= 0.0
    at_rest = float(np.median(retainer[closed]))
    law = at_rest + train.spring_rate * lift
    assert np.max(np.abs(retainer - law)) < 3e-3 * retainer.max()
    n = len(train.spring.elements)
    weight = train.spring_mass * train.gravity * (n - 1) / n
    # (the median over the closed angles: the coil rings by a milli-newton after the closing)
    assert float(np.median((seat - retainer)[closed])) == pytest.approx(weight, rel=1e-3)


def test_a_spring_that_closes_beyond_its_solid_length_is_refused(case):
    """Coil bind: the installed 40 mm less the largest valve lift (8.75 mm) must stay above
    the solid length; 35 mm would close the coils."""
    train = case.train.with_changes(spring_solid_length=0.035)
    bound = dataclasses.replace(case, train=train)
    with pytest.raises(ValueError, match=r"'solid length \[m\]' 0.035 m.*coil bind.*0.03125"):
        dynamics.prepare(bound)
    dynamics.prepare(dataclasses.replace(case, train=case.train.with_changes(
        spring_solid_length=0.031)))  # fmt: skip


def test_a_case_file_that_binds_the_coils_is_refused_on_loading(tmp_path):
    """The same check when the case is loaded (vtlib.load_case), not only when simulated."""
    import json
    import shutil

    from vtlib._paths import DATA_DIR
    from vtlib.case import CASE_FILES

    for name in CASE_FILES:
        shutil.copy(DATA_DIR / name, tmp_path / name)
    train = json.loads((tmp_path / "valvetrain.json").read_text())
    train["valve spring"]["solid length [m]"] = 0.035
    (tmp_path / "valvetrain.json").write_text(json.dumps(train))
    with pytest.raises(ValueError, match=r"valvetrain.json.*coil bind"):
        vtlib.load_case(tmp_path)


def test_a_valve_tossed_beyond_the_coil_bind_lift_is_warned_of(case):
    """Above the jump speed the tossed valve can rise beyond the kinematic lift: where it
    closes the spring to its solid length (here 31.2 mm, 8.8 mm of lift against the cam's
    8.75) the result warns, as the linear spring does not stop the coils; below the jump it
    does not."""
    tight = dataclasses.replace(case, train=case.train.with_changes(spring_solid_length=0.0312))
    calm = dynamics.simulate(tight, cam_speed_rpm=1500.0, cam_step_deg=0.5, warn=False,
                             max_cycles=3)  # fmt: skip
    assert calm.coil_bind_warning is None
    with pytest.warns(UserWarning, match="coil bind"):
        tossed = dynamics.simulate(tight, cam_speed_rpm=3000.0, cam_step_deg=0.5,
                                   step_warning=False, max_cycles=3)  # fmt: skip
    assert tossed.frame["valve lift [m]"].max() > 0.0088
    assert "8.80 mm" in tossed.coil_bind_warning


def test_step_check_names_the_step_that_resolves(dyn, law):
    # a fixed cam step is a longer time step at a lower speed
    rpm = 1000.0

    def run(cam_step_deg, **kw):
        return dynamics.simulate(
            dynamics=dyn, cam_speed_rpm=rpm, cam_step_deg=cam_step_deg, law=law, max_cycles=1,
            min_cycles=1, **kw,
        )  # fmt: skip

    with pytest.warns(UserWarning, match="cam step of"):
        r = run(0.1)
    step = r.resolved_step_deg
    assert step < 0.1
    f_top = max(f for f in r.natural_frequencies_hz if f <= r.settings.cutoff_frequency_hz)
    dt = math.radians(step) / (rpm * 2 * math.pi / 60)
    assert dt == pytest.approx(1.0 / (r.settings.steps_per_period * f_top), rel=1e-9), (
        "the named step gives 20 steps per period of the highest mode below the cut-off"
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the named step resolves it: no warning
        fine = run(0.999 * step)
        # a notebook's runs leave the check to its one note: no warning, the message kept
        quiet = run(0.1, step_warning=False)
    assert quiet.step_warning == r.step_warning
    # one note for a notebook's runs instead of a warning per run; none where all resolve
    note = dynamics.step_note([r, fine])
    assert note.startswith("1 of 2 runs (cam step 0.1 deg)"), note
    assert f"up to {1.0 / (20 * r.settings.time_step):.0f} Hz" in note, "the resolved frequency"
    assert dynamics.step_note([fine]) is None
    assert dynamics.step_note([quiet]).startswith("The run (cam step 0.1 deg) resolves")
    # the same check without a run, for a notebook's settings
    assert dynamics.step_check(dyn, rpm, 0.1) == dynamics.step_entry(r)
    assert dynamics.step_check(dyn, rpm, 0.999 * step) is None


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"cam_speed_rpm": -5.0}, "cam_speed_rpm"),
        ({"cam_step_deg": 0.0}, "cam_step_deg"),
        ({"film": "slow"}, "film"),
    ],
)
def test_bad_input_names_the_argument(dyn, kwargs, name):
    with pytest.raises(ValueError, match=name):
        dynamics.simulate(dynamics=dyn, **kwargs)


def test_direct_film_is_the_solver_and_falls_back_flagged(case):
    from vtlib import ehl
    from vtlib.dynamics.train import direct_film

    ep = case.train.cam_tappet.e_prime
    film = direct_film(case.lubricant, ep)
    w, R, u, us = 4e4, 0.03, 2.0, 4.0
    state = film(w, R, u, us)
    ref = ehl.solve_line_contact(w, R, ep, u, us, case.lubricant)
    assert state.h_c == pytest.approx(ref.h_c, rel=1e-6), "the solver's film (its tolerance)"
    assert film.failures == 0
    # u_e = 0 has no steady film (the solver needs a squeeze term): the evaluator's state,
    # flagged, and never an exception mid-cycle
    stalled = film(w, R, 0.0, us)
    assert stalled.flag.startswith("direct failed")
    assert film.failures == 1
    assert stalled.h_c > 0


def test_squeeze_dashpot_is_the_rigid_cylinder_on_the_film_share_and_never_pulls(case, law):
    from vtlib.ehl.reference import rigid_squeeze_film_damping

    L = case.train.cam_tappet.cam_width
    kin = (0.0195, 5.0, 10.0)  # base-circle radius [m], u_e, u_s [m/s]
    F = 0.74  # the cam-side parts' weight at the tappet [N]
    _, _, info = law.law(F, kin)
    h_c, K_fa, K_d = info.h_c, info.K_fa, info.K_d
    # light load: a thick rigid-isoviscous film, much softer than the dry contact
    assert h_c > 10e-6 and K_fa < 1e-3 * K_d, "a thick, soft rigid-isoviscous film"
    expected = L * rigid_squeeze_film_damping(kin[0], h_c, case.lubricant.eta0)
    assert law.squeeze_damping(info, kin) == pytest.approx(expected * K_d / (K_d + K_fa)), (
        "the rigid cylinder's squeeze dashpot times the separation's share K_d/(K_d + K_fa)"
    )
    # a film thickening with load (K_fa < 0) is taken as rigid by the law: no squeeze share
    assert law.squeeze_damping(info._replace(K_fa=-K_fa), kin) == 0.0
    # one Newmark step from rest on the film (approach -h_c) at the approach rate V [m/s]; the
    # condensed flexibility w [m/N] of a free 0.3 kg mass: dt^2/(4 m)
    dt, c_sq = 1e-5, 1e3
    w = dt**2 / (4 * 0.3)
    for V, approaching in ((0.1, True), (-0.1, False)):
        a, d0 = -h_c + dt * V, 2.0 * h_c / dt - V
        off = law._solve_at(a, w, d0, dt, 0.0, F, kin, 0.0)  # no squeeze dashpot
        on = law.solve(a, w, d0, dt, 0.0, F, kin, c_sq)
        rate = d0 + 2.0 * on.approach / dt
        if approaching:
            # the dashpot carries its coefficient times the approach rate on top of the
            # film's force; c_sq is only the first estimate: the coefficient is that of the
            # step's own film, to the law's tolerance on the total dashpot (here c = 0)
            assert rate > 0.0 and on.force > off.force and on.converged
            c_own = law.squeeze_damping(on.info, kin)
            assert c_own != pytest.approx(c_sq, rel=0.1), "the first estimate is far off"
            c_used = (on.force - on.elastic_force) / rate
            assert c_used == pytest.approx(c_own, rel=2 * law.squeeze_rtol), (
                f"the dashpot used is the step's own film's, to the law's tolerance"
                f" (squeeze_rtol {law.squeeze_rtol:g} on the total): {c_used:.5g} vs {c_own:.5g}"
            )
            # with a single solve allowed the mismatch is flagged, not hidden
            capped = copy.copy(law)
            capped.squeeze_max_iterations = 1
            assert not capped.solve(a, w, d0, dt, 0.0, F, kin, c_sq).converged
        else:
            # separating: the film cavitates, the solution is that without the dashpot
            assert rate < 0.0 and on.force == pytest.approx(off.force, rel=1e-9), (
                "separating: the film cavitates, no squeeze force"
            )
        assert on.force >= 0.0, "the contact never pulls"
