"""Cam profiles and flat-tappet kinematics (docs/model.md section 3, docs/validation.md)."""

import math

import numpy as np
import pytest

from vtlib import cam
from vtlib._paths import data_path

RB = 0.019  # default base radius [m] (docs/model.md section 8)
TH = np.linspace(0.0, 2 * np.pi, 3600, endpoint=False)


def _numeric_derivative(f, th, h=1e-5):
    return (f(th + h) - f(th - h)) / (2 * h)


@pytest.mark.parametrize(
    "profile",
    [
        cam.default_cam(),
        cam.PolynomialCam(6e-3, math.radians(70)),
        cam.CycloidalCam(6e-3, math.radians(70)),
        cam.EccentricCam(3e-3),
    ],
    ids=lambda p: p.name,
)
def test_derivatives_are_consistent(profile):
    # central differences, step 1e-5 rad: error O(h^2 s''') << tolerance away from the
    # (finite) jerk jumps; the jerk is compared only where it is continuous
    th = TH + 1e-4  # avoid landing exactly on a piece boundary
    for f, df in [
        (profile.lift, profile.velocity),
        (profile.velocity, profile.acceleration),
    ]:
        scale = np.max(np.abs(df(th)))
        err = np.max(np.abs(_numeric_derivative(f, th) - df(th))) / scale
        assert err < 1e-6, (
            f"{df.__name__} vs central difference (h = 1e-5 rad, truncation h^2 f'''/6 ~ 1e-11)"
            f" within 1e-6 of its largest value: {err:.2g}"
        )
    num = _numeric_derivative(profile.acceleration, th)
    jk = profile.jerk(th)
    ok = np.abs(num - jk) < 1e-3 * np.max(np.abs(jk))
    assert ok.mean() > 0.99, (
        f"jerk vs central difference of s'' within 1e-3 at 99 % of the angles (it jumps only at"
        f" a handful of piece boundaries): {100 * ok.mean():.2f} %"
    )


def test_default_profile_shape_and_flat_tappet_limits():
    c = cam.default_cam()
    s = c.lift(TH)
    # nose at pi, 6.0 mm lift, event 2 (58 + 20) = 156 deg, symmetric
    assert c.max_lift == pytest.approx(6.0e-3, rel=1e-9), "6.0 mm lift (round-off)"
    assert c.lift(np.pi) == pytest.approx(6.0e-3, rel=1e-9), "the nose at 180 deg"
    deg = np.degrees(TH[s > 0])
    assert deg[-1] - deg[0] == pytest.approx(156.0, abs=0.25), (
        f"event 2 (58 + 20) = 156 deg within 0.25 deg (2.5 steps of the 0.1 deg grid):"
        f" {deg[-1] - deg[0]:.2f} deg"
    )
    assert np.allclose(c.lift(np.pi - TH[:100]), c.lift(np.pi + TH[:100]), atol=1e-15), (
        "symmetric about the nose (round-off)"
    )
    kin = cam.flat_tappet_kinematics(c, RB, 100.0, TH)
    # docs/model.md section 8: R_min at least 4 mm; contact offset below the 12 mm face radius
    r_min, e_max = kin.radius_of_curvature.min(), np.max(np.abs(kin.contact_offset))
    assert r_min >= 4.0e-3, f"design limit R_min >= 4 mm: {r_min * 1e3:.2f} mm"
    assert e_max < 12.0e-3, f"contact offset below the 12 mm face radius: {e_max * 1e3:.2f} mm"
    # u_e reverses over the nose (docs/model.md section 3)
    u_nose = kin.entrainment_velocity[np.argmin(np.abs(TH - np.pi))]
    assert u_nose < 0, f"u_e reversed at the nose: {u_nose:.3g} m/s"


def test_ramp_takes_up_the_lash():
    # lash at the tappet 0.167 mm is reached on the 0.30 mm ramp, at constant velocity
    c = cam.default_cam()
    th = np.radians(np.linspace(102.0, 122.0, 2001))
    s = c.lift(th)
    i = np.argmax(s > 0.25e-3 / 1.5)
    v = c.velocity(th[i])
    assert s[-1] == pytest.approx(0.30e-3, rel=1e-9), "0.30 mm ramp (round-off)"
    # constant-velocity ramp after a 6 deg half-sine blend: height v (20 - 6/2) deg
    assert v == pytest.approx(0.30e-3 / math.radians(20.0 - 3.0), rel=1e-9), (
        f"ramp velocity 0.30 mm / 17 deg at the lash (round-off): {v:.6g} m/rad"
    )


def test_eccentric_circle_has_constant_radius_of_curvature():
    e = 2.5e-3
    kin = cam.flat_tappet_kinematics(cam.EccentricCam(e), RB, 50.0, TH)
    assert np.allclose(kin.radius_of_curvature, RB + e, rtol=1e-12, atol=0.0), (
        "eccentric circle: R = r_b + e exactly (round-off)"
    )


@pytest.mark.parametrize("deg", [30.0, 115.0, 140.0, 180.0, 230.0])
def test_entrainment_velocity_formula(deg):
    c = cam.default_cam()
    omega = 2 * np.pi * 2000 / 60
    th = math.radians(deg)
    kin = cam.flat_tappet_kinematics(c, RB, omega, th)
    # u_e = omega (r_b + s + 2 s'')/2 with s'' from finite differences of the lift
    h = 1e-4
    s2 = (c.lift(th + h) - 2 * c.lift(th) + c.lift(th - h)) / h**2
    expected = omega * (RB + c.lift(th) + 2 * s2) / 2
    # the second difference's truncation h^2 s''''/12 and round-off eps s/h^2: about 1e-6
    assert kin.entrainment_velocity[0] == pytest.approx(expected, rel=1e-5, abs=1e-6), (
        f"u_e = omega (r_b + s + 2 s'')/2 with s'' by second differences (h = 1e-4 rad) within"
        f" 1e-5: {kin.entrainment_velocity[0]:.6g} vs {expected:.6g} m/s"
    )
    assert kin.sliding_velocity[0] == pytest.approx(omega * (RB + c.lift(th)), rel=1e-12), (
        "u_s = omega (r_b + s) (round-off)"
    )


def test_polynomial_and_cycloidal_fail_on_a_flat_tappet():
    # docs/model.md section 3: 7 mm over 60 deg on a 16 mm base circle gives R about -14 mm
    p = cam.PolynomialCam(7e-3, math.radians(60))
    r = p.radius_of_curvature(TH, 0.016)
    assert r.min() == pytest.approx(-14e-3, abs=0.5e-3), (
        f"3-4-5 rise: R_min 'about -14 mm' (to its stated 0.5 mm): {r.min() * 1e3:.2f} mm"
    )
    for prof in (p, cam.CycloidalCam(7e-3, math.radians(60))):
        with pytest.raises(ValueError, match="cam angle"):
            cam.flat_tappet_kinematics(prof, 0.016, 100.0, 0.0)


def test_committed_profile_matches_the_default_family():
    t = cam.load_cam_profile(data_path("cam_profile.csv"))
    c = cam.default_cam()
    assert "source" in t.source
    lift_err = np.max(np.abs(t.lift(TH) - c.lift(TH)))
    assert lift_err < 1e-8, (
        f"tabulated lift vs the analytic family within 10 nm (the CSV's 13 digits and the spline"
        f" through 0.25 deg points): {lift_err:.2g} m"
    )
    # R from the spline (s'' is what the EHL sees): the quintic spline through 0.25 deg
    # points rounds the analytic jerk jumps (largest at the start of the main rise), which
    # moves R by up to 0.25 mm there; elsewhere within 0.5 %
    ra = c.radius_of_curvature(TH, RB)
    rt = t.radius_of_curvature(TH, RB)
    assert np.max(np.abs(rt - ra)) < 0.25e-3, (
        f"spline R within 0.25 mm of the analytic R (the rounded jerk jumps):"
        f" {np.max(np.abs(rt - ra)) * 1e3:.3f} mm"
    )
    assert np.median(np.abs(rt - ra) / ra) < 5e-3, "spline R within 0.5 % away from the jumps"
    assert rt.min() >= 4.0e-3, f"design limit R_min >= 4 mm: {rt.min() * 1e3:.2f} mm"


def test_crank_angle_column_is_halved(tmp_path):
    deg = np.arange(0.0, 720.0, 1.0)
    s = 2e-3 * (1 - np.cos(np.radians(deg) / 2))
    f = tmp_path / "crank.csv"
    f.write_text(
        "# test\ncrank_angle [deg],lift [m]\n"
        + "".join(f"{a},{v}\n" for a, v in zip(deg, s, strict=True))
    )
    t = cam.load_cam_profile(f)
    # s = 2 mm (1 - cos theta) on 0.5 deg of cam: the quintic spline's error ~ h^6 s^(6)
    assert t.lift(np.pi) == pytest.approx(4e-3, rel=1e-6), "crank angle halved: 4 mm at 180 deg"
    assert t.acceleration(0.3) == pytest.approx(2e-3 * np.cos(0.3), rel=1e-5), (
        "s'' of the spline within 1e-5 of 2 mm cos(theta)"
    )


def test_bad_tables_raise_naming_the_angle(tmp_path):
    th = np.linspace(0, 2 * np.pi, 361)
    s = 1e-3 * (1 - np.cos(th))
    with pytest.raises(ValueError, match="not periodic"):
        cam.TabulatedCam(th, s + th * 1e-4)
    bad = s.copy()
    bad[90] = -1e-4
    with pytest.raises(ValueError, match="90.000 deg"):
        cam.TabulatedCam(th, bad)
    with pytest.raises(ValueError, match="gap"):
        cam.TabulatedCam(th[:200], s[:200])
    f = tmp_path / "x.csv"
    f.write_text("angle,lift [m]\n0,0\n")
    with pytest.raises(ValueError, match="cam_angle"):
        cam.load_cam_profile(f)


def test_rigid_train_force():
    c = cam.default_cam()
    k, f0, r, lash, m = 30e3, 250.0, 1.5, 0.25e-3 / 1.5, 0.36
    # at (almost) zero speed: spring only, r (F0 + k r (s - lash)) at the nose
    f = cam.rigid_train_contact_force(c, np.pi, 1e-6, k, f0, r, lash, m)
    assert f == pytest.approx(r * (f0 + k * r * (6e-3 - lash)), rel=1e-9), (
        "spring force r (F0 + k r (s - lash_t)) at the nose (inertia at 1e-6 r/min: < 1e-15 N)"
    )
    # base circle: lash open, no load; a contact never pulls
    assert cam.rigid_train_contact_force(c, 0.5, 3000.0, k, f0, r, lash, m) == 0.0
    fs = cam.rigid_train_contact_force(c, TH, 6000.0, k, f0, r, lash, m)
    assert fs.min() >= 0.0, "a contact never pulls"
    # inertia: the force at the nose falls by m omega^2 |s''|
    omega = 2 * np.pi * 2000 / 60
    f2 = cam.rigid_train_contact_force(c, np.pi, 2000.0, k, f0, r, lash, m)
    assert f - f2 == pytest.approx(-m * omega**2 * c.acceleration(np.pi), rel=1e-6), (
        "the inertia m omega^2 s'' at the nose (round-off of the difference of two forces)"
    )
    with pytest.raises(ValueError, match="spring_rate"):
        cam.rigid_train_contact_force(c, 0.0, 100.0, -1.0, f0, r, lash, m)


# --- lift tables as they come: the event alone, in mm, joined to the base circle --------

OMEGA = 2 * np.pi * 2000 / 60  # cam speed for the kinematics comparisons [rad/s]
FINE = np.linspace(0.0, 2 * np.pi, 72000, endpoint=False)  # every 0.005 deg


def _event_table(path, lo_deg, hi_deg, step_deg=0.5, comments=()):
    """The default cam's lift from lo to hi deg about the nose, in mm, as a supplier gives it."""
    rel = np.arange(lo_deg, hi_deg + 1e-9, step_deg)
    lift_mm = cam.default_cam().lift(np.radians(rel + 180.0)) * 1e3
    lines = [f"# {c}" for c in comments] + ["cam_angle [deg],lift [mm]"]
    lines += [f"{a:.2f},{v:.9f}" for a, v in zip(rel, lift_mm, strict=True)]
    path.write_text("\n".join(lines) + "\n")
    return path


def _assert_kinematics_agree(table, where, step_deg):
    """R, u_e and s'' of a table of the default cam against the analytic cam, at ``where``.

    The quintic spline rounds the analytic jerk jumps, which moves s'' (so R and u_e) by up to
    0.205 mm at 0.25 deg steps and 0.409 mm at 0.5 deg steps (measured, a spline property:
    test_committed_profile_matches_the_default_family); elsewhere within 0.5 %.
    """
    c = cam.default_cam()
    th = FINE[where]
    kt = cam.flat_tappet_kinematics(table, RB, OMEGA, th)
    ka = cam.flat_tappet_kinematics(c, RB, OMEGA, th)
    bound = 0.25e-3 if step_deg == 0.25 else 0.45e-3
    ds2 = np.abs(table.acceleration(th) - c.acceleration(th))
    assert ds2.max() < bound, f"s'' off the analytic cam by {ds2.max():.3g} m/rad^2"
    dr = np.abs(kt.radius_of_curvature - ka.radius_of_curvature)
    assert dr.max() < bound, f"R off the analytic cam by {dr.max() * 1e3:.3f} mm"
    assert np.median(dr / ka.radius_of_curvature) < 5e-3, "R's median error above 0.5 %"
    due = np.abs(kt.entrainment_velocity - ka.entrainment_velocity)
    assert due.max() < OMEGA * bound, f"u_e off the analytic cam by {due.max():.3g} m/s"


def test_an_event_table_ending_on_the_base_circle_loads_with_zero_there(tmp_path):
    # -84 to +80 deg about the nose every 0.5 deg, lift in mm: the default event is +-78 deg,
    # so both ends lie on the base circle
    f = _event_table(tmp_path / "event.csv", -84.0, 80.0)
    with pytest.raises(ValueError, match=r"gap of 196\.000 deg") as info:
        cam.load_cam_profile(f, angle_shift_deg=180.0)
    assert f"{f}, line 330" in str(info.value) and "base_circle='zero'" in str(info.value)
    t = cam.load_cam_profile(f, base_circle="zero", angle_shift_deg=180.0)
    assert np.allclose(np.degrees(t.event_angles), [[102.0, 258.0]], atol=1e-9)
    # exactly zero on the base circle: lift, velocity and acceleration
    deg = np.degrees(FINE)
    base = (deg <= 102.0) | (deg >= 258.0)
    for f_, name in ((t.lift, "lift"), (t.velocity, "velocity"), (t.acceleration, "s''")):
        assert np.all(f_(FINE[base]) == 0.0), f"{name} not exactly zero on the base circle"
    assert t.lift(FINE).min() >= 0.0, "lift below zero"
    assert np.max(np.abs(t.lift(FINE) - cam.default_cam().lift(FINE))) < 2e-8
    _assert_kinematics_agree(t, ~base, 0.5)
    # the same profile as a table of the whole revolution through the same (mm) values
    full = np.arange(0.0, 360.0, 0.5)
    mm = np.round(cam.default_cam().lift(np.radians(full)) * 1e3, 9)
    whole = cam.TabulatedCam(np.radians(full), mm * 1e-3)
    assert np.max(np.abs(whole.acceleration(FINE) - t.acceleration(FINE))) < 1e-12


def test_an_event_table_cut_on_the_ramps_is_blended_into_the_base_circle(tmp_path):
    # cut 2 deg after the opening ramp starts and 1 deg before the closing ramp ends, on the
    # ramps' half-sine acceleration pulses (6 deg, k = 30 /rad); the options are in the file
    comments = ("a supplier's table", "base_circle: blend", "angle shift [deg]: 180")
    f = _event_table(tmp_path / "cut.csv", -76.0, 77.0, comments=comments)
    t = cam.load_cam_profile(f)
    opening, closing = t.joins
    # 3 s/s' of a half-sine pulse a = A sin(k x), x into it: s = A/k (x - sin(kx)/k),
    # s' = A/k (1 - cos kx); the spline's end slope gives it to the 1e-3 shown here
    k = np.pi / math.radians(6.0)
    for join, x_deg in ((opening, 2.0), (closing, 1.0)):
        x = math.radians(x_deg)
        expected = 3 * (x - math.sin(k * x) / k) / (1 - math.cos(k * x))
        assert join.blend_angle == pytest.approx(expected, rel=1e-3), str(join)
        assert join.rule.startswith("3 s/|s'|"), str(join)
    assert "opening: blend of 2.076 deg" in repr(t)
    lo, hi = opening.base_circle_angle, closing.base_circle_angle
    base = (FINE <= lo) | (FINE >= hi)
    assert np.all(t.lift(FINE[base]) == 0.0) and np.all(t.acceleration(FINE[base]) == 0.0)
    assert t.lift(FINE).min() >= 0.0, "lift below zero"
    # C2 at the joins with the base circle: s, s' and s'' run to zero
    for join in t.joins:
        inside = join.base_circle_angle + 1e-7 * (1 if join.side == "opening" else -1)
        assert abs(t.acceleration(inside)) < 1e-4 * np.max(np.abs(t.acceleration(FINE)))
        assert abs(t.velocity(inside)) < 1e-9 and t.lift(inside) < 1e-14
    # in the table, the analytic cam's kinematics; in the blends, its lift within 1 %
    # of the table's end lift
    table = (FINE > opening.table_angle) & (FINE < closing.table_angle)
    _assert_kinematics_agree(t, table, 0.5)
    for join in t.joins:
        a, b = sorted((join.base_circle_angle, join.table_angle))
        blend = (FINE >= a) & (FINE <= b)
        ds = np.abs(t.lift(FINE[blend]) - cam.default_cam().lift(FINE[blend]))
        assert ds.max() < 0.01 * join.table_lift, f"{join.side} blend off by {ds.max():.3g} m"
    # a stated angle is used as stated; a call that contradicts the file is refused
    s = cam.load_cam_profile(f, blend_deg=(2.0, 1.0))
    assert [j.blend_angle for j in s.joins] == [math.radians(2.0), math.radians(1.0)]
    assert {j.rule for j in s.joins} == {"stated"}
    with pytest.raises(ValueError, match=rf"{f}, line 2: .*base_circle.*keep one"):
        cam.load_cam_profile(f, base_circle="zero")
    with pytest.raises(ValueError, match="blend_deg .* is for base_circle='blend'"):
        cam.TabulatedCam(t.cam_angle, t.table_lift, base_circle="zero", blend_deg=2.0)


def test_a_case_folder_with_an_event_table_loads(tmp_path):
    import shutil

    import vtlib

    for name in ("valvetrain.json", "lubricant.json"):
        shutil.copy(data_path(name), tmp_path / name)
    comments = ("base_circle: zero", "angle shift [deg]: 180")
    _event_table(tmp_path / "cam_profile.csv", -84.0, 80.0, comments=comments)
    case = vtlib.load_case(tmp_path)
    default = vtlib.load_case()
    assert case.cam.base_circle == "zero"
    # the committed table is 0.25 deg, this one 0.5 deg: the same cam to the splines' error
    assert np.max(np.abs(case.cam.lift(FINE) - default.cam.lift(FINE))) < 2e-8


def test_a_squeezed_table_no_longer_undershoots(tmp_path):
    # the default event squeezed to 95 % of its angle, every 0.5 deg, lift in mm to 1e-6 mm:
    # its event starts between two table points, where a periodic spline through the table
    # rang to -1.6e-9 m on the base circle and the table was refused; R_min is 4 mm
    deg = np.arange(0.0, 360.0, 0.5)
    th = np.radians(deg)
    inside = np.abs(th - np.pi) < 0.95 * np.pi
    lift = np.where(inside, cam.default_cam().lift(np.pi + (th - np.pi) / 0.95), 0.0)
    f = tmp_path / "squeezed.csv"
    f.write_text(
        "cam_angle [deg],lift [mm]\n"
        + "".join(f"{a},{v * 1e3:.6f}\n" for a, v in zip(deg, lift, strict=True))
    )
    t = cam.load_cam_profile(f)
    ((a, b),) = np.degrees(t.event_angles)
    # the event runs between the table's last and first points of zero lift (in mm to 1e-6
    # mm, the lift 0.1 deg after the true start at 180 - 0.95 * 78 = 105.9 deg is 0)
    zero = deg[np.round(lift * 1e3, 6) == 0.0]
    assert a == pytest.approx(zero[zero < 180.0].max(), abs=1e-9)
    assert b == pytest.approx(zero[zero > 180.0].min(), abs=1e-9)
    base = (FINE <= math.radians(a)) | (FINE >= math.radians(b))
    assert np.all(t.lift(FINE[base]) == 0.0), "lift not exactly zero on the base circle"
    # next to the base circle the spline may round below zero by less than the stated
    # tolerance of 1e-9 m
    assert t.lift(FINE).min() >= -1e-9
    r_min, _ = cam.check_flat_tappet(t, RB)
    assert r_min == pytest.approx(4.03e-3, abs=0.05e-3)


def test_tables_that_cannot_run_are_refused_naming_file_line_and_angle(tmp_path):
    deg = np.arange(0.0, 360.0, 0.5)
    s = cam.default_cam().lift(np.radians(deg))

    def write(name, lift_m, header="cam_angle [deg],lift [m]", angles=deg, cells=None):
        f = tmp_path / name
        body = cells or [f"{a},{v:.12e}" for a, v in zip(angles, lift_m, strict=True)]
        f.write_text("# made by the test\n" + header + "\n" + "\n".join(body) + "\n")
        return f

    # a step of 0.5 mm over the nose: R = r_b + s + s'' < 0 at the step
    step = s + 0.5e-3 * ((deg >= 150.0) & (deg <= 210.0))
    t = cam.load_cam_profile(write("step.csv", step))
    with pytest.raises(ValueError, match=r"not realisable.*near .*step\.csv, line 303"):
        cam.flat_tappet_kinematics(t, RB, OMEGA, 0.0)
    # an event across cam angle 0 (a table about the nose, not shifted)
    f = _event_table(tmp_path / "nose.csv", -84.0, 80.0)
    with pytest.raises(ValueError, match=r"across 0: .*angle_shift_deg=180"):
        cam.load_cam_profile(f, base_circle="zero")
    # 'zero' needs zero lift at the table's ends
    f = _event_table(tmp_path / "cut.csv", -76.0, 77.0)
    with pytest.raises(ValueError, match=rf"{f}, line 2 \(cam angle 104\.000 deg\).*'blend'"):
        cam.load_cam_profile(f, base_circle="zero", angle_shift_deg=180.0)
    # cells: empty, text, NaN, negative; angles out of order; two lift columns
    rows = [f"{a},{v:.12e}" for a, v in zip(deg, s, strict=True)]
    for i, cell, pattern in (
        (
            10,
            "5.0,",
            r"line 13: the cell of column 'lift \[m\]' \(at cam_angle \[deg\] 5\) is empty",
        ),
        (11, "5.5,abc", r"line 14: .*'abc', not a finite number"),
        (12, "6.0,nan", r"line 15: .*'nan', not a finite number"),
        (13, "6.5,-1e-4", r"lift must be >= 0 \[m\]; it is -0\.0001 m at .*line 16 \(cam angle 6"),
        (14, "6.0,0", r"increase strictly; it does not at .*line 17 \(cam angle 6\.000 deg\)"),
    ):
        bad = list(rows)
        bad[i] = cell
        f = write(f"bad{i}.csv", None, cells=bad)
        with pytest.raises(ValueError, match=pattern) as info:
            cam.load_cam_profile(f)
        assert str(f) in str(info.value)
    f = write("two.csv", None, header="cam_angle [deg],lift [m],lift [mm]", cells=["0,0,0"])
    with pytest.raises(ValueError, match="keep one"):
        cam.load_cam_profile(f)


def test_lift_refuses_an_angle_that_is_not_a_finite_number():
    c = cam.default_cam()
    with pytest.raises(ValueError, match="theta must be a finite cam angle"):
        c.lift(float("nan"))
    with pytest.raises(ValueError, match="at index 1"):
        c.acceleration(np.array([0.0, np.inf]))
    for bad in ("1.0", True, None):
        with pytest.raises(ValueError, match="theta must be a cam angle"):
            c.lift(bad)
