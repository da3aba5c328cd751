"""Natural frequencies, Rayleigh damping, static compliance budget (docs/model.md sections 2, 7)."""

import json
import math

import numpy as np
import pytest
import scipy.linalg

from vtlib import ImplausibleValueWarning, modal
from vtlib._paths import data_path
from vtlib.model import load_valvetrain, train_from_dict

E, RHO = 206e9, 7850.0
PUSHROD_A = math.pi / 4 * (0.008**2 - 0.0056**2)


@pytest.fixture(scope="module")
def train():
    # the train's own elastic modes: the paper's layout, the valve spring as one element
    # (its surge: test_valve_spring_surge_modes_against_the_closed_form)
    return load_valvetrain().with_changes(spring_elements=1)


@pytest.fixture(scope="module")
def result(train):
    return modal.natural_frequencies(train)


def test_frequencies_ascending_and_modes_mass_normalised(train, result):
    a = train.assemble(result.cam_contact_stiffness)
    f = result.frequencies
    assert f.shape == (20,) and np.all(f > 0) and np.all(np.diff(f) > 0)
    phi = result.modes
    np.testing.assert_allclose(
        phi.T @ a.M @ phi, np.eye(20), atol=1e-9, err_msg="phi^T M phi = I (round-off)"
    )
    np.testing.assert_allclose(
        phi.T @ a.K @ phi,
        np.diag(result.angular_frequencies**2),
        rtol=1e-9,
        atol=1e-3,
        err_msg="phi^T K phi = diag(omega^2) (round-off of entries up to 1e10 1/s^2)",
    )
    frame = result.frame
    assert list(frame.index[:2]) == [1, 2]
    np.testing.assert_array_equal(frame["frequency [Hz]"].to_numpy(), f)
    # the reference stiffness of the data file is used by default
    assert result.cam_contact_stiffness == train.cam_tappet.reference_stiffness


def test_rayleigh_damping_is_exact_at_the_two_modes(train):
    a = train.assemble(train.cam_tappet.reference_stiffness)
    for modes in ((1, 2), (1, 3), (2, 5)):
        alpha, beta, C = modal.rayleigh_damping(a.M, a.K, 0.05, modes)
        zeta = modal.modal_damping_ratios(a.M, a.K, C)
        i, j = modes[0] - 1, modes[1] - 1
        # zeta_i = (alpha/omega_i + beta omega_i)/2 with the closed-form alpha, beta
        assert zeta[i] == pytest.approx(0.05, rel=1e-10), f"zeta exact at mode {modes[0]}"
        assert zeta[j] == pytest.approx(0.05, rel=1e-10), f"zeta exact at mode {modes[1]}"
        # Rayleigh's curve: below the target between the two modes, above it beyond them
        assert np.all(zeta[i + 1 : j] < 0.05), "below the target between the two modes"
        assert np.all(zeta[j + 1 :] > 0.05), "above the target beyond them"
        np.testing.assert_allclose(
            C, alpha * a.M + beta * a.K, rtol=1e-14, err_msg="C = alpha M + beta K"
        )
    # the train's own target: ratio and modes from the data file
    alpha, beta, C = modal.train_damping(train)
    zeta = modal.modal_damping_ratios(a.M, a.K, C)
    np.testing.assert_allclose(
        zeta[:2], train.damping_ratio, rtol=1e-10, err_msg="the data file's 0.05 on modes 1, 2"
    )


def test_rayleigh_damping_rejects_bad_input(train):
    a = train.assemble(4e8)
    with pytest.raises(ValueError, match="zeta"):
        modal.rayleigh_damping(a.M, a.K, -0.1)
    with pytest.raises(ValueError, match="modes"):
        modal.rayleigh_damping(a.M, a.K, 0.05, modes=(2, 2))


def test_frequencies_converge_as_the_cam_contact_stiffens(train):
    # limit: a rigid cam contact, i.e. the cam DOF clamped
    a = train.assemble(1e8)
    keep = np.setdiff1d(np.arange(20), [a.cam_dof])
    lam = scipy.linalg.eigh(a.K[np.ix_(keep, keep)], a.M[np.ix_(keep, keep)], eigvals_only=True)
    rigid = np.sqrt(lam[:4]) / (2 * np.pi)
    ks = [1e8, 1e9, 1e10, 1e11, 1e12]
    f = np.array([modal.natural_frequencies(train, k).frequencies[:4] for k in ks])
    # a stiffer contact never lowers a mode (Rayleigh quotient); the first two move with it,
    # mode 3 (pushrod lateral) not at all
    assert np.all(np.diff(f, axis=0) >= -1e-9 * f[1:]), "a stiffer contact lowers no mode"
    assert np.all(np.diff(f[:, :2], axis=0) > 0), "modes 1 and 2 rise with it"
    assert np.all(f <= rigid * (1 + 1e-12)), "bounded by the clamped cam DOF"
    err = (rigid - f) / rigid
    assert np.all(np.diff(err[:, :2], axis=0) < 0), "converging to the clamped limit"
    # at 1e12 N/m the contact is over 1000 times the stiffest spring in series with it (the
    # tappet bar, 8.2e8 N/m): it holds under 1e-3 of the train's compliance
    assert np.all(err[-1] < 1e-3), f"within 1e-3 of the clamped limit at 1e12 N/m: {err[-1]}"


def test_limit_case_two_mass_spring_model():
    """Rigid rocker, tappet and valve, stiff contacts, massless pushrod: the train is a tappet
    mass on the cam spring, the pushrod spring, and the valve side reflected through the
    rocker ratio (hand-solved 2-DOF model)."""
    d = json.loads(data_path("valvetrain.json").read_text())
    d["valve spring"]["element count [-]"] = 1  # the paper's layout: no surge
    stiff = 1e5
    d["materials"]["rigid steel"] = dict(d["materials"]["steel"], **{"E [Pa]": E * stiff})
    d["materials"]["light steel"] = dict(d["materials"]["steel"], **{"rho [kg/m^3]": RHO * 1e-6})
    for e in d["elements"]:
        if e["id"] == "II":
            e["material"] = "light steel"
        elif e["type"] != "spring_bar":
            e["material"] = "rigid steel"
    for c in d["connections"]:
        for s in c["directions"].values():
            s["stiffness [N/m]"] *= stiff
    with pytest.warns(ImplausibleValueWarning, match="plausible range"):  # rigid on purpose
        t = train_from_dict(d)
    k_c = 4.5e8
    res = modal.natural_frequencies(t, k_c)

    r, a_arm, b_arm = 1.5, 0.030, 0.045
    b, h = 0.012, 0.014
    inertia = RHO * b * h * (a_arm**3 + b_arm**3) / 3 + RHO * b * h**3 / 12 * (a_arm + b_arm)
    m1 = 0.050 + RHO * 1e-6 * PUSHROD_A * 0.25 / 2  # tappet (the pushrod's mass is ~0)
    m2 = inertia / a_arm**2 + (0.055 + 0.015 + 0.050 / 3) * r**2
    k_p = E * PUSHROD_A / 0.250
    k_s = 30e3 * r**2
    # det(K - w^2 M) = 0 for M = diag(m1, m2), K = [[k_c + k_p, -k_p], [-k_p, k_p + k_s]]
    k11, k22 = k_c + k_p, k_p + k_s
    p = k11 / m1 + k22 / m2
    q = (k11 * k22 - k_p**2) / (m1 * m2)
    w2 = np.array([p - math.sqrt(p * p - 4 * q), p + math.sqrt(p * p - 4 * q)]) / 2
    hand = np.sqrt(w2) / (2 * np.pi)
    # what the hand model leaves out: the 1e5-times-stiff parts' compliance and the light
    # pushrod's mass, each below 1e-4 of the frequencies
    np.testing.assert_allclose(
        res.frequencies[:2],
        hand,
        rtol=2e-4,
        err_msg="the hand-solved 2-DOF model (tappet; valve side through r^2) within 2e-4",
    )


def test_static_budget_adds_up_and_matches_series_closed_forms(train):
    s = modal.static_response(train)
    b = s.budget["compliance [m/N]"]
    # Clapeyron: the parts' strain energies add up to the work of the force at the cam
    assert b.sum() == pytest.approx(s.compliance, rel=1e-9), "Clapeyron: shares add up"
    assert s.budget["share [%]"].sum() == pytest.approx(100.0, rel=1e-9), "to 100 %"
    assert s.cam_stiffness == pytest.approx(1 / s.compliance)
    r = train.rocker_ratio
    # statically determinate chain: each part's compliance reflected to the cam (round-off)
    assert b["pushrod"] == pytest.approx(0.250 / (E * PUSHROD_A), rel=1e-9), "pushrod L/(E A)"
    assert b["tappet-pushrod contact (z)"] == pytest.approx(1 / 2e8, rel=1e-9), "1/k"
    assert b["rocker pad-valve tip contact (z)"] == pytest.approx(1 / (r**2 * 2e8), rel=1e-9), (
        "valve side through r^2: 1/(r^2 k)"
    )
    assert b["pivot bearing (z)"] == pytest.approx((1 + 1 / r) ** 2 / 2e8, rel=1e-9), (
        "the pivot carries (1 + 1/r) times the cam force: (1 + 1/r)^2/k"
    )
    # cantilever arms either side of the pivot: L^3/(3 E I), the valve side through r^2
    EI = E * 0.012 * 0.014**3 / 12
    bending = 0.030**3 / (3 * EI) + 0.045**3 / (3 * EI) / r**2
    assert b["rocker arm bending"] == pytest.approx(bending, rel=1e-9), (
        "cantilever arms a^3/(3 E I) + c^3/(3 E I)/r^2 (cubic Hermite elements are exact here)"
    )
    ct = train.cam_tappet
    assert b["cam–tappet dry contact"] == pytest.approx(1 / ct.reference_dry_stiffness)
    assert b["cam–tappet oil film"] == pytest.approx(1 / ct.reference_oil_stiffness)
    # unloaded lateral springs and the valve stem carry nothing in this load case
    assert "pushrod guide (x)" not in b.index and "valve" not in b.index


def test_timoshenko_rocker_adds_shear_compliance_and_lowers_modes(train):
    s = modal.static_response(train.with_changes(rocker_beam="timoshenko"))
    G, A, I, kappa, r = E / 2.6, 0.012 * 0.014, 0.012 * 0.014**3 / 12, 5 / 6, 1.5
    # cantilever arms with shear (Timoshenko): L^3/(3 E I) + L/(kappa G A)
    arm = lambda L: L**3 / (3 * E * I) + L / (kappa * G * A)  # noqa: E731
    expected = arm(0.030) + arm(0.045) / r**2
    assert s.budget.loc["rocker arm bending", "compliance [m/N]"] == pytest.approx(
        expected, rel=1e-9
    ), "Timoshenko cantilevers L^3/(3 E I) + L/(kappa G A) (exact for this element)"
    f = modal.beam_comparison(train)
    # less mass (no rotary inertia) raises, more flexibility (shear) lowers every mode
    assert np.all(f["euler-bernoulli [Hz]"] >= f["rayleigh [Hz]"] * (1 - 1e-12)), (
        "no rotary inertia raises every mode"
    )
    assert np.all(f["timoshenko [Hz]"] <= f["rayleigh [Hz]"] * (1 + 1e-12)), (
        "shear lowers every mode"
    )
    # mode 1 is nearly the train as one spring on its masses: f scales as sqrt(static stiffness)
    ratio = math.sqrt(modal.static_response(train).compliance / s.compliance)
    got = f.loc[1, "timoshenko / rayleigh [-]"]
    assert got == pytest.approx(ratio, rel=5e-3), (
        f"mode 1 follows sqrt(static stiffness) within 0.5 % (it is nearly one spring on the"
        f" train's masses): {got:.4f} vs {ratio:.4f}"
    )


def test_static_valve_deflection_by_reciprocity(train):
    s = modal.static_response(train)
    # the valve tip sees the train compliance times r^2, in parallel with the valve spring
    c_valve = train.rocker_ratio**2 * s.compliance
    expected = train.spring_preload * c_valve / (1 + train.spring_rate * c_valve)
    assert s.static_valve_deflection == pytest.approx(expected, rel=1e-9), (
        "reciprocity: the train's compliance times r^2, in parallel with the spring"
    )


def test_film_and_dry_split_enter_in_series(train):
    s1 = modal.static_response(train, k_dry=3e8, k_oil=1e9)
    s2 = modal.static_response(train, k_dry=3e8, k_oil=2e9)
    assert s1.compliance - s2.compliance == pytest.approx(1 / 1e9 - 1 / 2e9, rel=1e-9), (
        "the film adds 1/K_oil in series"
    )
    with pytest.raises(ValueError, match="k_oil"):
        modal.static_response(train, k_oil=0.0)


def test_order_crossings_and_cam_harmonics():
    f = np.array([900.0, 5000.0])
    x = modal.order_crossings(f, range(1, 60), (0.0, 4000.0))
    np.testing.assert_allclose(
        x["cam speed [r/min]"], 60 * x["frequency [Hz]"] / x["order"], err_msg="N = 60 f/n"
    )
    assert x["cam speed [r/min]"].between(0, 4000).all()
    assert set(x[x["mode"] == 1]["order"]) == set(range(14, 60))  # 60*900/n <= 4000: n >= 13.5
    # an eccentric cam, s = e (1 - cos theta), is a pure first order
    h = modal.cam_harmonics(lambda th: 2e-3 * (1 - np.cos(th)), n_orders=5)
    assert h.loc[1, "lift amplitude [m]"] == pytest.approx(2e-3, rel=1e-12), "order 1: e"
    assert h.loc[2:, "lift amplitude [m]"].max() < 1e-15, "no other order (round-off)"


# ---------------------------------------------------------------- plots


def test_mode_shape_plot_titles_the_frequency(train, result):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from vtlib.plots.modes import draw_mode_shape

    ax = draw_mode_shape(train, result, mode=2)
    assert ax.get_title() == f"mode 2: {result.frequencies[1]:.0f} Hz"
    assert len(ax.lines) >= 2 * len(train.elements)  # undeformed and deformed
    with pytest.raises(ValueError, match="mode must be an integer in 1..20"):
        draw_mode_shape(train, result, mode=21)
    plt.close("all")


@pytest.mark.parametrize("count", [8, 16])
def test_valve_spring_surge_modes_against_the_closed_form(count):
    """The spring divided into N elements, held at its retainer and seat: its modes against
    a uniform helical spring fixed at both ends, f_n = (n/2) sqrt(k/m) (docs/validation.md);
    linear elements with a consistent mass overestimate mode n by about (n pi / N)^2 / 24."""
    train = load_valvetrain().with_changes(spring_elements=count)
    surge = modal.spring_surge_modes(train, n_modes=3)
    closed = surge["(n/2) sqrt(k/m) [Hz]"].to_numpy()
    k, m = train.spring_rate, train.spring_mass
    np.testing.assert_allclose(closed, [0.5 * n * math.sqrt(k / m) for n in (1, 2, 3)])
    ratio = surge["FE / closed form [-]"].to_numpy()
    if count == 8:  # the default: f1 within 1 %, f2 within 3 %
        assert 1.0 < ratio[0] < 1.01 and 1.0 < ratio[1] < 1.03, f"surge modes: {ratio}"
    estimate = np.array([(n * math.pi / count) ** 2 / 24 for n in (1, 2, 3)])
    np.testing.assert_allclose(
        ratio - 1.0, estimate, rtol=0.1, err_msg="the consistent mass's (n pi/N)^2/24, to 10 %"
    )
    # in the whole train (full contact) they stand below its first mode of the paper's layout
    f = modal.natural_frequencies(train).frequencies
    paper = modal.natural_frequencies(train.with_changes(spring_elements=1)).frequencies
    assert f[0] == pytest.approx(surge["FE [Hz]"].iloc[0], rel=0.02) and f[0] < paper[0]
    with pytest.raises(ValueError, match="more than one element"):
        modal.spring_surge_modes(train.with_changes(spring_elements=1))


def test_damping_law_is_the_papers_for_any_spring_division():
    """alpha and beta are fitted on modes 1 and 2 of the paper's layout (spring as one
    element): the 0.05 holds there, and a divided spring keeps the same coefficients."""
    paper = load_valvetrain().with_changes(spring_elements=1)
    divided = load_valvetrain()
    a1, b1, _ = modal.train_damping(paper)
    a8, b8, C8 = modal.train_damping(divided)
    assert (a8, b8) == (a1, b1), "the same Rayleigh coefficients"
    asm = divided.assemble(divided.cam_tappet.reference_stiffness)
    np.testing.assert_allclose(C8, a8 * asm.M + b8 * asm.K, rtol=1e-14, err_msg="C of the train")


def test_pushrod_column_euler_johnson_and_its_lateral_mode():
    """The pushrod as a pinned-pinned column (ball ends in cups): Euler's load
    pi^2 E I / L^2 above the transition slenderness pi sqrt(2 E / sigma_y), Johnson's
    parabola A (sigma_y - (sigma_y lambda / 2 pi)^2 / E) below it (the two meet there); the
    first lateral mode (pi / 2 L^2) sqrt(E I / rho A) falls as sqrt(1 - P / P_cr) under
    compression, to 0 at the critical load, Johnson's where it governs (docs/validation.md)."""
    train = load_valvetrain()
    col = modal.pushrod_column(train)
    D, t, L = 0.008, 0.0012, 0.250
    inertia = math.pi / 64 * (D**4 - (D - 2 * t) ** 4)
    euler = math.pi**2 * E * inertia / L**2
    assert col.euler_load == pytest.approx(euler, rel=1e-12), "Euler's load (round-off)"
    assert col.euler_load == pytest.approx(4970.0, abs=1.0)
    assert col.slenderness == pytest.approx(L / math.sqrt(inertia / PUSHROD_A), rel=1e-12)
    # the case's tube steel (483 MPa): slenderness 102 above the transition 91.8: Euler
    assert train.pushrod_yield_strength == 483e6
    assert col.method == "Euler" and col.transition_slenderness == pytest.approx(91.75, 1e-3)
    # a weaker steel moves the transition above 102: Johnson, below Euler's load
    weak = modal.pushrod_column(train, yield_strength=300e6)
    lam, sy = weak.slenderness, 300e6
    johnson = PUSHROD_A * (sy - (sy * lam / (2 * math.pi)) ** 2 / E)
    assert weak.method == "Johnson" and weak.critical_load == pytest.approx(johnson, rel=1e-12)
    assert weak.critical_load < weak.euler_load
    at = modal.pushrod_column(train, yield_strength=2 * math.pi**2 * E / lam**2)
    assert at.critical_load == pytest.approx(at.euler_load, rel=1e-9), "they meet at lambda_c"
    f0 = math.pi / (2 * L**2) * math.sqrt(E * inertia / (RHO * PUSHROD_A))
    assert col.lateral_frequency_hz == pytest.approx(f0, rel=1e-12)
    assert col.lateral_frequency_hz == pytest.approx(314.3, abs=0.1)
    P_E = col.euler_load
    P = np.array([-1000.0, 0.0, 0.5 * P_E, P_E, 2 * P_E])
    np.testing.assert_allclose(
        col.loaded_lateral_frequency_hz(P),
        f0 * np.sqrt(np.maximum(1 - P / P_E, 0.0)),
        rtol=1e-12,
        err_msg="f sqrt(1 - P/P_E): tension stiffens, Euler's load takes it to 0",
    )
    np.testing.assert_allclose(col.margin(P[2:]), [2.0, 1.0, 0.5], rtol=1e-12)
    # where Johnson governs, the mode goes to zero at its (lower) critical load
    P_J = weak.critical_load
    np.testing.assert_allclose(
        weak.loaded_lateral_frequency_hz(np.array([0.5 * P_J, P_J, 0.5 * (P_J + weak.euler_load)])),
        [f0 * math.sqrt(0.5), 0.0, 0.0], rtol=1e-12, atol=1e-12,
        err_msg="f sqrt(1 - P/P_cr) with Johnson's load",
    )  # fmt: skip
    assert col.margin(-1.0) == math.inf and col.margin(0.0) == math.inf, "not compressed"
