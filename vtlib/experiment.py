"""Measured pushrod strain or stress against the simulation: load, average, align, compare, fit.

The paper verified its model against a pushrod dynamic stress measured by strain gauges; those
measurements are not public, so vtlib ships none. This module takes measurements the user
supplies (the file format is documented in :func:`load_measurement` and in
``data/measurements/README.md``) through one pipeline:

1. :func:`load_measurement` reads a CSV of cam angle, crank angle or time against strain,
   microstrain or stress, several cycles, and converts it to SI and to cam angle [rad];
2. :func:`cycle_average` resamples every cycle onto one uniform cam-angle grid and averages;
3. :func:`lowpass` removes gauge noise with a zero-phase Butterworth filter (cut-off stated in
   cam orders, i.e. harmonics per cam revolution);
4. :func:`align_phase` finds the angular lag between measurement and simulation by periodic
   cross-correlation, with sub-sample resolution;
5. :func:`compare` gives the peak error, RMS error and correlation;
6. :func:`identify_parameters` fits model parameters (e.g. a damping ratio and a stiffness scale)
   by least squares through a user-supplied model function, with standard uncertainties from
   the Jacobian and the parameters' correlation matrix.

Sign: vtlib reports the pushrod stress compression positive (docs/model.md section 6). A strain
gauge reads tension positive, so a file is read as tension positive unless its header says
``# sign: compression positive``; the loaded stress is always compression positive.

Any example built from the model plus noise must say ``synthetic`` in its file name, in its
header (``# synthetic: yes``) and in every plot of it; :func:`write_synthetic_measurement`
enforces the first two and :attr:`Measurement.synthetic` carries the label to the plots.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import optimize, signal

from vtlib import _validate as v

ANGLE_COLUMNS = {
    "cam_angle [deg]": "cam",
    "crank_angle [deg]": "crank",
    "time [s]": "time",
}
"""Accepted abscissa columns and what they are."""

SIGNAL_COLUMNS = {
    "strain [-]": ("strain", 1.0),
    "microstrain [-]": ("strain", 1e-6),
    "stress [Pa]": ("stress", 1.0),
    "stress [MPa]": ("stress", 1e6),
}
"""Accepted signal columns: (quantity, factor to SI)."""

MIN_SAMPLES_PER_CYCLE = 36
"""A cycle sampled more coarsely than every 10 degrees of cam cannot show the pushrod stress."""

_TWO_PI = 2.0 * math.pi


# --------------------------------------------------------------------------------------------
# loading
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Measurement:
    """A measured pushrod signal on the cam angle, in SI.

    Attributes
    ----------
    cam_angle : ndarray  [rad]
        Unwrapped cam angle, increasing, spanning ``n_cycles`` cam revolutions or more.
    stress : ndarray  [Pa]
        Pushrod axial stress, compression positive.
    n_cycles : int
        Number of complete cam revolutions in the record.
    abscissa : str
        The file's abscissa column (``cam_angle [deg]``, ``crank_angle [deg]`` or ``time [s]``).
    quantity : str
        ``"strain"`` or ``"stress"``: what the file held (strain converted with the pushrod
        Young's modulus ``youngs_modulus``).
    youngs_modulus : float or None  [Pa]
        Modulus used for strain to stress (None for a stress file).
    cam_speed_rpm : float or None  [r/min]
        Camshaft speed (from the header or the caller; required for a time base).
    synthetic : bool
        True when the header says ``# synthetic: yes`` (an example made from the model).
    metadata : dict
        The header's ``# key: value`` lines.
    source : str
        Where it came from (file path).
    """

    cam_angle: np.ndarray
    stress: np.ndarray
    n_cycles: int
    abscissa: str
    quantity: str
    youngs_modulus: float | None
    cam_speed_rpm: float | None
    synthetic: bool
    metadata: dict = field(default_factory=dict)
    source: str = ""

    @property
    def label(self) -> str:
        """A legend label that says ``synthetic`` whenever the data are synthetic."""
        name = Path(self.source).name if self.source else "measurement"
        return f"SYNTHETIC example ({name})" if self.synthetic else f"measured ({name})"


HEADER_KEYS = ("cam_speed [rpm]", "youngs_modulus [pa]", "sign", "synthetic")
"""Header keys load_measurement reads (lower case); any other key is kept as metadata, but
one that is a near miss of these (``cam speed [rpm]``) is refused as a likely typo."""


def _read_header(path: Path) -> tuple[dict, int]:
    """``# key: value`` lines at the top of the file, and how many lines they take."""
    metadata: dict[str, str] = {}
    n = 0
    try:
        with open(path, encoding="utf-8") as fh:
            for line in fh:
                stripped = line.strip()
                if not stripped.startswith("#") and stripped:
                    break
                n += 1
                body = stripped.lstrip("#").strip()
                if ":" in body:
                    key, value = body.split(":", 1)
                    metadata[key.strip().lower()] = value.strip()
            fh.read()  # the whole file must be text
    except UnicodeDecodeError as err:
        raise ValueError(
            f"measurement file {path} is not a UTF-8 text CSV ({err.reason} at byte {err.start})"
        ) from None
    for key in metadata:
        close = difflib.get_close_matches(key, HEADER_KEYS, n=1, cutoff=0.75)
        if key not in HEADER_KEYS and close:
            raise ValueError(
                f"measurement file {path}: header key '# {key}:' is not one vtlib reads; did "
                f"you mean '# {close[0]}:'? (other keys are kept as metadata)"
            )
    return metadata, n


def _float_from_header(metadata, key, path):
    if key not in metadata:
        return None
    text = metadata[key]
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"header line '# {key}: {text}' in {path} must hold a number") from None


def strain_to_stress(strain, youngs_modulus):
    """Uniaxial stress of the pushrod from the gauge strain, sigma = E epsilon.

    Parameters
    ----------
    strain : array_like  [-]
    youngs_modulus : float  [Pa]
        Young's modulus of the pushrod.

    Returns
    -------
    ndarray  [Pa]
    """
    E = v.positive("youngs_modulus", youngs_modulus, "Pa")
    return E * v.finite_array("strain", strain, "-")


def load_measurement(
    path,
    *,
    youngs_modulus=None,
    cam_speed_rpm=None,
    sign=None,
) -> Measurement:
    """Read a measured pushrod strain or stress record (CSV).

    File format (also in ``data/measurements/README.md``):

    - optional header lines ``# key: value`` before the column row; recognised keys:
      ``cam_speed [rpm]`` (camshaft speed), ``youngs_modulus [Pa]`` (pushrod, for strain),
      ``sign`` (``tension positive``, the default, or ``compression positive``),
      ``synthetic`` (``yes`` for an example made from the model, which must also say
      ``synthetic`` in its file name); any other key is kept in ``metadata``;
    - exactly one abscissa column: ``cam_angle [deg]``, ``crank_angle [deg]`` (four-stroke:
      cam angle = crank angle / 2) or ``time [s]`` (needs the camshaft speed);
    - exactly one signal column: ``strain [-]``, ``microstrain [-]``, ``stress [Pa]`` or
      ``stress [MPa]``;
    - the abscissa increasing, or an angle that wraps back at each cycle (0..360, 0..360, ...);
      at least one complete cam revolution, sampled at least every 10 degrees of cam.

    Parameters
    ----------
    path : str or Path
    youngs_modulus : float, optional  [Pa]
        Pushrod modulus for a strain file (overrides the header).
    cam_speed_rpm : float, optional  [r/min]
        Camshaft speed (overrides the header); required for a ``time [s]`` file.
    sign : {"tension positive", "compression positive"}, optional
        Sign convention of the file's signal (overrides the header).

    Returns
    -------
    Measurement
        Stress compression positive [Pa] on the unwrapped cam angle [rad].

    Raises
    ------
    ValueError
        Missing file, missing or unitless columns, non-numeric values, too short a record,
        a time base without a speed, a strain file without a modulus.
    """
    path = v.path("path", path)
    if not path.is_file():
        raise ValueError(f"measurement file {str(path)!r} does not exist")
    metadata, n_header = _read_header(path)
    try:
        table = pd.read_csv(path, skiprows=n_header, skipinitialspace=True)
    except (pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise ValueError(f"measurement file {path} is not a readable CSV: {exc}") from None
    columns = [str(c).strip() for c in table.columns]
    table.columns = columns

    def _pick(accepted, what):
        found = [c for c in columns if c in accepted]
        if len(found) == 1:
            return found[0]
        if len(found) > 1:
            raise ValueError(
                f"measurement file {path} has several {what} columns {found}; keep one"
            )
        unitless = [c for c in columns if "[" not in c]
        hint = f"; columns without a unit in brackets: {unitless}" if unitless else ""
        raise ValueError(
            f"measurement file {path} has no {what} column: found {columns}, "
            f"expected one of {sorted(accepted)}{hint}"
        )

    abscissa = _pick(ANGLE_COLUMNS, "abscissa (cam angle, crank angle or time)")
    signal_col = _pick(SIGNAL_COLUMNS, "signal (strain or stress)")
    known = [*ANGLE_COLUMNS, *SIGNAL_COLUMNS]
    for c in columns:
        if c not in (abscissa, signal_col):
            close = difflib.get_close_matches(c, known, n=2, cutoff=0.6)
            hint = f"did you mean {' or '.join(map(repr, close))}? " if close else ""
            raise ValueError(
                f"measurement file {path}: unknown column {c!r}; {hint}a record holds one "
                f"abscissa of {list(ANGLE_COLUMNS)} and one signal of {list(SIGNAL_COLUMNS)}"
            )
    where = f"measurement file {path}"
    x = v.table_column(table, abscissa, where)
    y = v.table_column(table, signal_col, where, at=(abscissa, x))

    # speed, modulus, sign: argument wins over header
    header_speed = _float_from_header(metadata, "cam_speed [rpm]", path)
    speed = cam_speed_rpm if cam_speed_rpm is not None else header_speed
    if speed is not None:
        speed = v.positive("cam_speed_rpm", speed, "r/min")
    header_E = _float_from_header(metadata, "youngs_modulus [pa]", path)
    E = youngs_modulus if youngs_modulus is not None else header_E
    if E is not None:
        E = v.positive("youngs_modulus", E, "Pa")
    sign = sign if sign is not None else metadata.get("sign", "tension positive")
    v.choice("sign", sign, {"tension positive", "compression positive"})
    synthetic = v.choice(
        f"measurement file {path}: header '# synthetic:'",
        metadata.get("synthetic", "no").lower(),
        ("yes", "no", "true", "false"),
    ) in ("yes", "true")
    if synthetic and "synthetic" not in path.name.lower():
        raise ValueError(
            f"measurement file {path} says '# synthetic: yes' but its file name does not "
            "say synthetic; rename it so that nobody takes it for a measurement"
        )

    kind = ANGLE_COLUMNS[abscissa]
    if kind == "time":
        if speed is None:
            raise ValueError(
                f"measurement file {path} is on a time base: give cam_speed_rpm or a header "
                "line '# cam_speed [rpm]: ...' to turn time into cam angle"
            )
        theta = x * speed / 60.0 * _TWO_PI
        theta = theta - theta[0]
    else:
        period_deg = 360.0 if kind == "cam" else 720.0
        step = np.diff(x)
        drops = step < 0.0
        # an angle that wraps at each cycle (0..360, 0..360): unwrap it; across a wrap the
        # step is at most the coarsest sampling allowed, anything else is out of order
        across = step + period_deg
        max_step = period_deg / MIN_SAMPLES_PER_CYCLE
        stray = drops & ~((across > 0.0) & (across <= max_step))
        if stray.any():
            i = int(np.argmax(stray)) + 1
            raise ValueError(
                f"{where}: row {i + 1}, {abscissa!r} = {x[i].item()!r} runs back from "
                f"{x[i - 1].item()!r}; "
                f"the angle must increase, or wrap back once per cycle (from near "
                f"{period_deg:g} to near 0)"
            )
        x = x + period_deg * np.concatenate([[0.0], np.cumsum(drops)])
        theta = np.deg2rad(x) * (1.0 if kind == "cam" else 0.5)
    if np.any(np.diff(theta) <= 0.0):
        i = int(np.argmax(np.diff(theta) <= 0.0)) + 1
        raise ValueError(
            f"{where}: row {i + 1}, {abscissa!r} = {x[i].item()!r} repeats or runs back from "
            f"{x[i - 1].item()!r}; it must increase (an angle may wrap back once per cycle)"
        )
    # each sample stands for the interval up to the next one, so N samples of one revolution
    # sampled every 2 pi / N cover the whole revolution
    span = theta[-1] - theta[0] + float(np.median(np.diff(theta))) if theta.size > 1 else 0.0
    n_cycles = int(math.floor(span / _TWO_PI + 1e-9))
    if n_cycles < 1:
        raise ValueError(
            f"measurement file {path} is too short: it spans {math.degrees(span):.1f} deg of "
            "cam, at least one complete cam revolution (360 deg cam) is needed, several for "
            "a cycle average"
        )
    spacing = np.max(np.diff(theta))
    if spacing > _TWO_PI / MIN_SAMPLES_PER_CYCLE:
        raise ValueError(
            f"measurement file {path} is too coarse: a gap of {math.degrees(spacing):.1f} deg "
            f"of cam; at least {MIN_SAMPLES_PER_CYCLE} samples per cam revolution "
            "(every 10 deg) are needed"
        )

    quantity, factor = SIGNAL_COLUMNS[signal_col]
    values = y * factor
    if quantity == "strain":
        if E is None:
            raise ValueError(
                f"measurement file {path} holds strain: give youngs_modulus [Pa] of the "
                "pushrod, or a header line '# youngs_modulus [Pa]: ...'"
            )
        stress = strain_to_stress(values, E)
        E = float(E)
    else:
        stress = values
        E = None
    if sign == "tension positive":
        stress = -stress
    return Measurement(
        cam_angle=theta,
        stress=stress,
        n_cycles=n_cycles,
        abscissa=abscissa,
        quantity=quantity,
        youngs_modulus=E,
        cam_speed_rpm=speed,
        synthetic=synthetic,
        metadata=metadata,
        source=str(path),
    )


def write_synthetic_measurement(
    path,
    cam_angle_deg,
    stress,
    *,
    cam_speed_rpm,
    how_made,
    youngs_modulus=None,
):
    """Write a SYNTHETIC pushrod record in the user format, labelled as such.

    For examples and tests only: the file name must contain ``synthetic`` and the header says
    ``# synthetic: yes`` and how the data were made. The signal is written as the gauge reads
    it (tension positive): as strain in microstrain when ``youngs_modulus`` is given, else as
    stress in MPa.

    Parameters
    ----------
    path : str or Path
        Must contain ``synthetic`` in its file name.
    cam_angle_deg : array_like  [deg]
        Cam angle, increasing over several cycles.
    stress : array_like  [Pa]
        Pushrod stress, compression positive (as vtlib reports it).
    cam_speed_rpm : float  [r/min]
    how_made : str
        One line saying how the data were made (model, settings, noise).
    youngs_modulus : float, optional  [Pa]

    Returns
    -------
    Path
    """
    path = Path(path)
    if "synthetic" not in path.name.lower():
        raise ValueError(
            f"path {str(path)!r}: a synthetic record's file name must contain 'synthetic'"
        )
    theta = v.finite_array("cam_angle_deg", cam_angle_deg, "deg")
    stress = v.finite_array("stress", stress, "Pa")
    lines = [
        "# SYNTHETIC example, NOT a measurement: made from the vtlib model plus noise",
        "# synthetic: yes",
        f"# how made: {how_made}",
        f"# cam_speed [rpm]: {v.positive('cam_speed_rpm', cam_speed_rpm, 'r/min'):.6g}",
        "# sign: tension positive",
    ]
    if youngs_modulus is not None:
        E = v.positive("youngs_modulus", youngs_modulus, "Pa")
        lines.append(f"# youngs_modulus [Pa]: {E:.6g}")
        frame = pd.DataFrame({"cam_angle [deg]": theta, "microstrain [-]": -stress / E * 1e6})
    else:
        frame = pd.DataFrame({"cam_angle [deg]": theta, "stress [MPa]": -stress / 1e6})
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("\n".join(lines) + "\n")
        frame.to_csv(fh, index=False, float_format="%.8g")
    return path


# --------------------------------------------------------------------------------------------
# cycle averaging, filtering
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class CycleAverage:
    """The measurement resampled per cycle on one cam-angle grid, and its average.

    Attributes
    ----------
    cam_angle : ndarray  [rad]
        Grid over one revolution, ``[0, 2 pi)``, uniform.
    mean : ndarray  [Pa]
        Cycle-averaged stress (compression positive).
    std : ndarray  [Pa]
        Cycle-to-cycle standard deviation (ddof=1; zeros for one cycle).
    cycles : ndarray  [Pa]
        Every complete cycle, shape (n_cycles, n_points).
    synthetic : bool
        Carried from the measurement.
    label : str
        Legend label (says ``SYNTHETIC`` for synthetic data).
    """

    cam_angle: np.ndarray
    mean: np.ndarray
    std: np.ndarray
    cycles: np.ndarray
    synthetic: bool = False
    label: str = "measured"

    @property
    def n_cycles(self) -> int:
        return self.cycles.shape[0]

    @property
    def standard_error(self) -> np.ndarray:
        """Standard error of the cycle mean [Pa] (std / sqrt(n_cycles))."""
        return self.std / math.sqrt(self.n_cycles)

    def to_frame(self) -> pd.DataFrame:
        """Tidy table: ``cam_angle [deg]`` index, mean and std in MPa."""
        return pd.DataFrame(
            {
                "stress mean [MPa]": self.mean / 1e6,
                "stress std [MPa]": self.std / 1e6,
            },
            index=pd.Index(np.rad2deg(self.cam_angle), name="cam_angle [deg]"),
        )


def cycle_average(measurement: Measurement, n_points=720) -> CycleAverage:
    """Resample each complete cam revolution on a uniform grid and average the cycles.

    Cycle k covers cam angle [theta0 + 2 pi k, theta0 + 2 pi (k + 1)) from the record's first
    sample theta0; the grid keeps the file's angle (modulo 2 pi; for a time base, zero is the
    first sample). Linear interpolation.

    Parameters
    ----------
    measurement : Measurement
    n_points : int
        Grid points per revolution (default 720: 0.5 degree).

    Returns
    -------
    CycleAverage
    """
    if not isinstance(measurement, Measurement):
        raise ValueError(
            f"measurement must be a Measurement (load_measurement(path)), got {measurement!r}"
        )
    n_points = v.integer("n_points", n_points, 8)
    grid = np.arange(n_points) * (_TWO_PI / n_points)
    theta0 = measurement.cam_angle[0]
    # cycle k holds the absolute angles theta0 + 2 pi k + [0, 2 pi), each grid angle taken at
    # its congruent angle inside that window, so the file's angle keeps its meaning
    offset = np.mod(grid - theta0, _TWO_PI)
    cycles = np.array(
        [
            np.interp(theta0 + _TWO_PI * k + offset, measurement.cam_angle, measurement.stress)
            for k in range(measurement.n_cycles)
        ]
    )
    mean = cycles.mean(axis=0)
    std = cycles.std(axis=0, ddof=1) if cycles.shape[0] > 1 else np.zeros(n_points)
    return CycleAverage(
        cam_angle=grid,
        mean=mean,
        std=std,
        cycles=cycles,
        synthetic=measurement.synthetic,
        label=measurement.label,
    )


def lowpass(values, cutoff_order, *, order=4, periodic=True, samples_per_revolution=None):
    """Zero-phase Butterworth low-pass filter on a cam-angle signal.

    The cut-off is stated in cam orders (harmonics per cam revolution): at ``cutoff_order`` the
    gain is 1/2 (-6 dB), because the filter acts forward and backward (squared Butterworth
    magnitude, no phase shift).

    Parameters
    ----------
    values : array_like
        Uniformly sampled in cam angle.
    cutoff_order : float  [1/rev]
        Cut-off in harmonics per cam revolution (a cam-speed-independent choice; to cut at
        f_c [Hz] at n [r/min], use f_c * 60 / n).
    order : int
        Butterworth order of one pass (default 4).
    periodic : bool
        True: ``values`` is one revolution of a periodic signal (a cycle average); filtered in
        the Fourier domain, exactly periodic. False: a long record; ``scipy.signal.sosfiltfilt``.
    samples_per_revolution : float, optional
        Needed when ``periodic`` is False.

    Returns
    -------
    ndarray
    """
    y = v.finite_array("values", values, "")
    kc = v.positive("cutoff_order", cutoff_order, "1/rev")
    order = v.integer("order", order, 1)
    if v.boolean("periodic", periodic):
        n = y.size
        k = np.fft.rfftfreq(n, d=1.0 / n)
        gain = 1.0 / (1.0 + (k / kc) ** (2 * order))
        return np.fft.irfft(np.fft.rfft(y) * gain, n)
    if samples_per_revolution is None:
        raise ValueError("samples_per_revolution is needed for periodic=False")
    fs = v.positive("samples_per_revolution", samples_per_revolution, "1/rev")
    if kc >= fs / 2:
        raise ValueError(
            f"cutoff_order must lie below half the sampling rate, {fs / 2:g} 1/rev, got {kc:g}"
        )
    sos = signal.butter(order, kc, fs=fs, output="sos")
    return signal.sosfiltfilt(sos, y)


# --------------------------------------------------------------------------------------------
# alignment and comparison
# --------------------------------------------------------------------------------------------


def resample_periodic(cam_angle, values, grid):
    """Periodic linear interpolation of one revolution onto ``grid`` [rad]."""
    theta = np.mod(v.finite_array("cam_angle", cam_angle, "rad"), _TWO_PI)
    y = v.finite_array("values", values, "")
    grid = v.finite_array("grid", grid, "rad")
    if theta.ndim != 1 or theta.shape != y.shape or theta.size < 2:
        raise ValueError(
            f"cam_angle and values must be 1-D of one length >= 2, got {theta.shape}, {y.shape}"
        )
    order = np.argsort(theta)
    theta, y = theta[order], y[order]
    return np.interp(np.mod(grid, _TWO_PI), theta, y, period=_TWO_PI)


def shift_periodic(values, lag):
    """The periodic signal delayed by ``lag`` [rad]: out(theta) = values(theta - lag).

    Exact for a band-limited signal (Fourier shift), so the lag needs no grid point.
    """
    y = v.finite_array("values", values, "")
    lag = v.finite("lag", lag, "rad")
    n = y.size
    k = np.fft.rfftfreq(n, d=1.0 / n)
    return np.fft.irfft(np.fft.rfft(y) * np.exp(-1j * k * lag), n)


def align_phase(reference, signal_values, *, max_lag=None):
    """Angular lag of ``signal_values`` behind ``reference`` by periodic cross-correlation.

    Both are one revolution on the same uniform grid. The lag maximises
    c(d) = sum_theta s(theta) r(theta - d) (means removed); c is evaluated exactly between
    grid points through its Fourier series, so the result is not limited to the grid step.

    Parameters
    ----------
    reference, signal_values : array_like
        Same length, uniform over [0, 2 pi).
    max_lag : float, optional  [rad]
        Search only |lag| <= max_lag (default: the whole revolution).

    Returns
    -------
    float  [rad]
        Lag in [-pi, pi): ``signal(theta) ~ reference(theta - lag)``; pass
        ``shift_periodic(reference, lag)`` to overlay the reference on the signal.
    """
    r = v.finite_array("reference", reference, "")
    s = v.finite_array("signal_values", signal_values, "")
    if r.shape != s.shape or r.ndim != 1 or r.size < 2:
        raise ValueError(
            f"reference and signal_values must be 1-D of one length >= 2, got {r.shape}, {s.shape}"
        )
    n = r.size
    R = np.fft.rfft(r - r.mean())
    S = np.fft.rfft(s - s.mean())
    cross = S * np.conj(R)
    c = np.fft.irfft(cross, n)
    lags = np.arange(n) * (_TWO_PI / n)
    lags = np.where(lags > math.pi, lags - _TWO_PI, lags)
    if max_lag is not None:
        limit = v.positive("max_lag", max_lag, "rad")
        c = np.where(np.abs(lags) <= limit, c, -np.inf)
    i = int(np.argmax(c))
    k = np.fft.rfftfreq(n, d=1.0 / n)
    weight = np.where((k == 0) | ((n % 2 == 0) & (k == n // 2)), 1.0, 2.0)

    def negative_correlation(d):
        return -np.sum(weight * np.real(cross * np.exp(1j * k * d)))

    step = _TWO_PI / n
    best = optimize.minimize_scalar(
        negative_correlation,
        bounds=(lags[i] - step, lags[i] + step),
        method="bounded",
        options={"xatol": step * 1e-6},
    )
    return float((best.x + math.pi) % _TWO_PI - math.pi)


@dataclass(frozen=True)
class Comparison:
    """Simulation against measurement on one cam-angle grid (stress [Pa]).

    Attributes
    ----------
    peak_measured, peak_simulated : float  [Pa]
        Largest compressive stress of each.
    peak_error : float  [Pa]
        peak_simulated - peak_measured.
    peak_error_relative : float  [-]
        peak_error / peak_measured.
    peak_angle_error : float  [rad]
        Angle of the simulated peak minus that of the measured one, wrapped to (-pi, pi].
    rms_error : float  [Pa]
        Root-mean-square of simulated - measured over the revolution.
    rms_error_relative : float  [-]
        rms_error over the measurement's RMS about zero.
    correlation : float  [-]
        Pearson correlation coefficient.
    lag : float  [rad]
        Lag removed before comparing (0 if none).
    """

    peak_measured: float
    peak_simulated: float
    peak_error: float
    peak_error_relative: float
    peak_angle_error: float
    rms_error: float
    rms_error_relative: float
    correlation: float
    lag: float = 0.0

    def to_series(self) -> pd.Series:
        """The metrics with units in their names (MPa, deg)."""
        return pd.Series(
            {
                "peak measured [MPa]": self.peak_measured / 1e6,
                "peak simulated [MPa]": self.peak_simulated / 1e6,
                "peak error [MPa]": self.peak_error / 1e6,
                "peak error [%]": 100 * self.peak_error_relative,
                "peak angle error [deg]": math.degrees(self.peak_angle_error),
                "RMS error [MPa]": self.rms_error / 1e6,
                "RMS error [%]": 100 * self.rms_error_relative,
                "correlation [-]": self.correlation,
                "lag removed [deg]": math.degrees(self.lag),
            }
        )


def compare(measured, simulated, *, lag=0.0) -> Comparison:
    """Peak error, RMS error and correlation of a simulated against a measured stress.

    Parameters
    ----------
    measured, simulated : array_like  [Pa]
        One revolution each on the same uniform grid (compression positive).
    lag : float  [rad]
        Lag already removed from ``simulated`` (recorded only).
    """
    m = v.finite_array("measured", measured, "Pa")
    s = v.finite_array("simulated", simulated, "Pa")
    lag = v.finite("lag", lag, "rad")
    if m.shape != s.shape or m.ndim != 1 or m.size < 2:
        raise ValueError(
            f"measured and simulated must be 1-D of one length >= 2, got {m.shape}, {s.shape}"
        )
    n = m.size
    im, is_ = int(np.argmax(m)), int(np.argmax(s))
    peak_m, peak_s = float(m[im]), float(s[is_])
    dtheta = (is_ - im) * _TWO_PI / n
    dtheta = (dtheta + math.pi) % _TWO_PI - math.pi
    err = s - m
    rms = float(np.sqrt(np.mean(err**2)))
    rms_m = float(np.sqrt(np.mean(m**2)))
    return Comparison(
        peak_measured=peak_m,
        peak_simulated=peak_s,
        peak_error=peak_s - peak_m,
        peak_error_relative=(peak_s - peak_m) / peak_m if peak_m != 0 else math.nan,
        peak_angle_error=dtheta,
        rms_error=rms,
        rms_error_relative=rms / rms_m if rms_m > 0 else math.nan,
        correlation=float(np.corrcoef(m, s)[0, 1]),
        lag=float(lag),
    )


# --------------------------------------------------------------------------------------------
# parameter identification
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Identification:
    """Least-squares estimate of model parameters from a measured stress.

    Attributes
    ----------
    names : tuple of str
        Parameter names (``"lag"`` last when the lag was fitted, in rad).
    values : ndarray
        Estimates.
    standard_uncertainty : ndarray
        One standard uncertainty each, from s^2 (J^T J)^-1 (see :func:`identify_parameters`).
    correlation : ndarray
        The parameters' correlation matrix.
    residual_rms : float  [Pa]
        RMS of the residual at the estimate.
    n_independent : float
        Number of independent residuals the uncertainty assumed.
    success : bool
        scipy's convergence flag.
    message : str
    nfev, njev : int
        Residual and Jacobian evaluations of the optimiser (model runs are fewer when the lag
        is fitted: a change of the lag alone reuses a previous run).
    fitted : ndarray  [Pa]
        Model output at the estimate (shifted by the lag when fitted).
    """

    names: tuple
    values: np.ndarray
    standard_uncertainty: np.ndarray
    correlation: np.ndarray
    residual_rms: float
    n_independent: float
    success: bool
    message: str
    nfev: int
    njev: int
    fitted: np.ndarray

    def table(self) -> pd.DataFrame:
        """Estimate, standard uncertainty and relative uncertainty per parameter."""
        rel = np.abs(self.standard_uncertainty / np.where(self.values == 0, np.nan, self.values))
        return pd.DataFrame(
            {
                "estimate": self.values,
                "standard uncertainty": self.standard_uncertainty,
                "relative uncertainty [%]": 100 * rel,
            },
            index=pd.Index(self.names, name="parameter"),
        )

    def correlation_table(self) -> pd.DataFrame:
        """The correlation matrix with parameter names."""
        return pd.DataFrame(self.correlation, index=self.names, columns=self.names)

    def poorly_determined(self, *, max_correlation=0.95, max_relative=0.5) -> list:
        """Parameters the data cannot determine: |correlation| with another above
        ``max_correlation`` or relative uncertainty above ``max_relative``."""
        out = []
        rel = np.abs(self.standard_uncertainty / np.where(self.values == 0, np.nan, self.values))
        for i, name in enumerate(self.names):
            others = np.delete(np.abs(self.correlation[i]), i)
            if (others.size and np.max(others) > max_correlation) or not rel[i] <= max_relative:
                out.append(name)
        return out


def identify_parameters(
    model: Callable[[Mapping[str, float]], np.ndarray],
    measured,
    initial: Mapping[str, float],
    *,
    bounds: Mapping[str, tuple] | None = None,
    fit_lag=False,
    initial_lag=0.0,
    n_independent=None,
    diff_step=1e-3,
    max_nfev=None,
) -> Identification:
    """Fit model parameters to a measured stress by least squares (scipy ``least_squares``).

    Minimises sum (model(p)(theta) - measured(theta))^2 over one revolution, optionally with an
    angular lag d as an extra unknown (model output delayed by d through :func:`shift_periodic`).
    If the measurement was filtered, the model output must be filtered the same way
    (``simulation_model(..., cutoff_order=...)``).

    Uncertainty: with J the Jacobian of the residual at the estimate and
    s^2 = sum r^2 / (n - p), the covariance is s^2 (J^T J)^-1 (Gauss-Newton, residuals
    independent with equal variance, model adequate). Cycle averaging and filtering correlate
    neighbouring residuals; pass ``n_independent`` (e.g. 2 x the filter's cut-off order, the
    number of independent Fourier coefficients kept) and the covariance is scaled by
    n / n_independent, with s^2 taken over n_independent - p degrees of freedom.
    A correlation near +-1 says the data fix only a combination of two parameters.

    Parameters
    ----------
    model : callable
        ``model(params)`` with ``params`` a dict name -> value returns the simulated stress
        [Pa] on the measurement's grid (same length as ``measured``). It may be a cheap
        stand-in or wrap ``vtlib.dynamics.simulate`` (see :func:`simulation_model`).
    measured : array_like  [Pa]
        One revolution, uniform grid (e.g. a filtered cycle average).
    initial : mapping name -> float
        Starting values; their order is the order of the result.
    bounds : mapping name -> (low, high), optional
    fit_lag : bool
        Also fit the angular lag [rad] (reported as parameter ``"lag"``).
    initial_lag : float  [rad]
        Start for the lag (e.g. from :func:`align_phase`).
    n_independent : float, optional
        Number of independent residuals (default: every grid point).
    diff_step : float
        Relative finite-difference step for the Jacobian (a simulation with a solver
        tolerance needs one well above its noise).
    max_nfev : int, optional
        Limit on model evaluations.

    Returns
    -------
    Identification
    """
    y = v.finite_array("measured", measured, "Pa")
    names = tuple(initial)
    if not names:
        raise ValueError("initial must name at least one parameter")
    x0 = [v.finite(f"initial[{n!r}]", initial[n]) for n in names]
    bounds = dict(bounds or {})
    unknown = set(bounds) - set(names) - {"lag"}
    if unknown:
        raise ValueError(f"bounds name parameters not in initial: {sorted(unknown)}")
    lo = [bounds.get(n, (-np.inf, np.inf))[0] for n in names]
    hi = [bounds.get(n, (-np.inf, np.inf))[1] for n in names]
    if not callable(model):
        raise ValueError(f"model must be a callable model(params) -> stress, got {model!r}")
    if n_independent is not None:
        v.positive("n_independent", n_independent, "-")
    v.positive("diff_step", diff_step, "-")
    if max_nfev is not None:
        v.integer("max_nfev", max_nfev, 1)
    if v.boolean("fit_lag", fit_lag):
        names = names + ("lag",)
        x0.append(v.finite("initial_lag", initial_lag, "rad"))
        lo.append(bounds.get("lag", (-math.pi, math.pi))[0])
        hi.append(bounds.get("lag", (-math.pi, math.pi))[1])
    p = len(names)

    # the lag needs no new model run: keep the last few runs' outputs, keyed by the other values
    last = {}

    def predict(x):
        params = dict(zip(names, x, strict=True))
        lag = params.pop("lag", 0.0)
        key = tuple(params.values())
        if key not in last:
            out = np.asarray(model(params), dtype=float)
            if out.shape != y.shape:
                raise ValueError(
                    f"model returned shape {out.shape}, the measurement has shape {y.shape}"
                )
            if len(last) >= 8:
                last.pop(next(iter(last)))
            last[key] = out
        out = last[key]
        return shift_periodic(out, lag) if fit_lag else out

    fit = optimize.least_squares(
        lambda x: predict(x) - y,
        np.array(x0),
        bounds=(np.array(lo), np.array(hi)),
        x_scale="jac",
        diff_step=diff_step,
        max_nfev=max_nfev,
    )
    r = fit.fun
    J = fit.jac
    n = y.size
    n_ind = float(n if n_independent is None else v.positive("n_independent", n_independent))
    if n_ind <= p:
        raise ValueError(f"n_independent must exceed the {p} parameters, got {n_ind:g}")
    s2 = float(r @ r) / n * n_ind / (n_ind - p)
    JTJ = J.T @ J
    try:
        cov = np.linalg.inv(JTJ) * s2 * (n / n_ind)
    except np.linalg.LinAlgError:
        cov = np.linalg.pinv(JTJ) * s2 * (n / n_ind)
    sd = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sd, sd)
    return Identification(
        names=names,
        values=np.asarray(fit.x, dtype=float),
        standard_uncertainty=sd,
        correlation=corr,
        residual_rms=float(np.sqrt(np.mean(r**2))),
        n_independent=n_ind,
        success=bool(fit.success),
        message=str(fit.message),
        nfev=int(fit.nfev),
        njev=int(fit.njev or 0),
        fitted=predict(fit.x),
    )


def _stress_column(frame: pd.DataFrame) -> str:
    """The pushrod-stress column of a simulation frame (its name states compression positive)."""
    found = [c for c in frame.columns if re.match(r"(?i)pushrod.*stress", str(c))]
    if not found:
        raise ValueError(
            f"simulation frame has no pushrod stress column; columns: {list(frame.columns)}"
        )
    return found[0]


def simulated_stress(frame: pd.DataFrame, grid) -> np.ndarray:
    """Pushrod stress [Pa] of a simulation frame, compression positive, on ``grid`` [rad].

    The frame is indexed by ``cam_angle [deg]`` over one revolution. The stress column's unit
    (Pa or MPa) is read from its name; a column saying "tension positive" is negated.
    """
    col = _stress_column(frame)
    values = frame[col].to_numpy(dtype=float)
    if "[mpa]" in col.lower():
        values = values * 1e6
    if "tension positive" in col.lower():
        values = -values
    theta = np.deg2rad(frame.index.to_numpy(dtype=float))
    return resample_periodic(theta, values, grid)


def simulation_model(
    case,
    cam_speed_rpm,
    grid,
    *,
    changes: Callable | None = None,
    cutoff_order=None,
    simulate=None,
    **simulate_kwargs,
) -> Callable[[Mapping[str, float]], np.ndarray]:
    """A model function for :func:`identify_parameters` that runs the coupled simulation.

    Compare like with like: a measurement low-pass filtered at ``cutoff_order`` must be fitted
    by the simulation filtered the same way, else the fit bends the parameters to make up for
    the content the filter took out of the measurement only.

    Parameters
    ----------
    case : vtlib.case.Case
    cam_speed_rpm : float  [r/min]
    grid : ndarray  [rad]
        The measurement's grid (uniform over one revolution).
    cutoff_order : float, optional  [1/rev]
        Filter the simulated stress with :func:`lowpass` at this cut-off (as the measurement).
    changes : callable, optional
        ``changes(case, params) -> case``: apply the parameters to the case (e.g.
        ``dataclasses.replace(case, train=case.train.with_changes(damping_ratio=...))``).
        Default: each parameter name is passed to ``case.train.with_changes``.
    simulate : callable, optional
        Default ``vtlib.dynamics.simulate``.
    **simulate_kwargs
        Passed on (``cam_step_deg``, ``oil_film``, ...).
    """
    import dataclasses

    if simulate is None:
        from vtlib.dynamics import simulate

    def apply(case_, params):
        return dataclasses.replace(case_, train=case_.train.with_changes(**params))

    changes = changes or apply

    def model(params):
        result = simulate(changes(case, params), cam_speed_rpm=cam_speed_rpm, **simulate_kwargs)
        stress = simulated_stress(result.frame, grid)
        return stress if cutoff_order is None else lowpass(stress, cutoff_order)

    return model


@dataclass(frozen=True)
class SimulationMatch:
    """A measurement against the simulation, both low-pass filtered alike and aligned.

    Attributes
    ----------
    average : CycleAverage  the measurement's cycles on one grid
    filtered : ndarray  [Pa]  the cycle mean, low-pass filtered
    simulated : ndarray  [Pa]  the simulated stress, filtered the same way, shifted by ``lag``
    lag : float  [rad]  where the periodic cross-correlation peaks
    comparison : Comparison  of ``filtered`` and ``simulated``
    cam_speed_rpm : float  [r/min]  the simulation's
    cutoff_order : float  [1/rev]
    simulation : SimulationResult  the run compared (its step check: ``step_warning``)
    """

    average: CycleAverage
    filtered: np.ndarray
    simulated: np.ndarray
    lag: float
    comparison: Comparison
    cam_speed_rpm: float
    cutoff_order: float
    simulation: object = None


def compare_with_simulation(
    measurement,
    case,
    *,
    cam_speed_rpm=None,
    cam_step_deg=0.1,
    n_points=720,
    cutoff_order=40.0,
    simulate=None,
    step_warning=True,
):
    """Average a measurement, simulate the case at its speed, and compare them like with like.

    The cycle mean and the simulated pushrod stress go through the same zero-phase low-pass
    filter (:func:`lowpass` at ``cutoff_order``; a filter on one side only would take content
    out of it that the other keeps); the simulation is then shifted to the lag where the
    periodic cross-correlation peaks (:func:`align_phase`) and compared (:func:`compare`).

    Parameters
    ----------
    measurement : Measurement
    case : vtlib.case.Case
    cam_speed_rpm : float, optional  [r/min]  default the measurement's
    cam_step_deg : float  [deg]  the simulation's step
    n_points : int  grid points per revolution of the average
    cutoff_order : float  [1/rev]
    simulate : callable, optional  default ``vtlib.dynamics.simulate``
    step_warning : bool
        Passed to the simulation: False leaves its step check to the match's
        ``simulation.step_warning`` (``vtlib.dynamics.step_note`` gives it once for a notebook).

    Returns
    -------
    SimulationMatch
    """
    speed = cam_speed_rpm if cam_speed_rpm is not None else measurement.cam_speed_rpm
    if speed is None:
        raise ValueError("cam_speed_rpm: the measurement states no camshaft speed; give it [r/min]")
    if simulate is None:
        from vtlib.dynamics import simulate
    average = cycle_average(measurement, n_points=n_points)
    filtered = lowpass(average.mean, cutoff_order)
    run = simulate(case, cam_speed_rpm=speed, cam_step_deg=cam_step_deg, step_warning=step_warning)
    simulated = lowpass(simulated_stress(run.frame, average.cam_angle), cutoff_order)
    lag = align_phase(simulated, filtered)
    aligned = shift_periodic(simulated, lag)
    return SimulationMatch(
        average=average,
        filtered=filtered,
        simulated=aligned,
        lag=float(lag),
        comparison=compare(filtered, aligned, lag=lag),
        cam_speed_rpm=float(speed),
        cutoff_order=float(cutoff_order),
        simulation=run,
    )


# --------------------------------------------------------------------------------------------
# the synthetic example
# --------------------------------------------------------------------------------------------

SYNTHETIC_TRUTH = {"damping_ratio": 0.08, "pivot stiffness scale": 0.6}
"""The synthetic example's train: a damping ratio of 0.08 and the pivot bearing at 60 % of the
case's stiffness, so that the identification of notebook 06 has a known answer."""

SYNTHETIC_LAG_DEG = 4.2
"""The synthetic example's delay [deg of cam]."""

SYNTHETIC_SPEED_RPM = 1500.0
"""The synthetic example's camshaft speed [r/min], below the default train's jump speed."""

SYNTHETIC_CAM_STEP_DEG = 0.2
"""The synthetic example's simulation step [deg], of the record and of the fit: at 1500 r/min
the run repeats at 0.2 deg (three cycles) and its filtered stress follows the two parameters
smoothly; at 1 deg it does not repeat and a 2 % change of the pivot stiffness moves the stress
more than a 10 % change (0.30 % against 0.17 % of the peak), so a fit there misses the truth by
8 and 20 of its own standard uncertainties (0.074 and 0.81 for 0.08 and 0.6)."""


def with_damping_and_pivot(case, params):
    """``case`` with ``params["damping_ratio"]`` and the pivot bearing stiffness (both
    directions) at ``params["pivot stiffness scale"]`` times the case's vertical one: the two
    parameters the synthetic example changes and notebook 06 identifies."""
    import dataclasses

    train = case.train.with_changes(
        damping_ratio=params["damping_ratio"],
        pivot_stiffness=params["pivot stiffness scale"] * case.train.pivot_stiffness["z"],
    )
    return dataclasses.replace(case, train=train)


def synthetic_record(
    case,
    folder,
    *,
    cam_speed_rpm=SYNTHETIC_SPEED_RPM,
    cam_step_deg=SYNTHETIC_CAM_STEP_DEG,
    n_points=360,
    n_cycles=8,
    lag_deg=SYNTHETIC_LAG_DEG,
    noise_fraction=0.03,
    seed=2018,
    truth=SYNTHETIC_TRUTH,
    step_warning=True,
):
    """Write the SYNTHETIC example record: the model at ``truth`` plus a lag and noise.

    The simulated pushrod stress of ``with_damping_and_pivot(case, truth)`` on ``n_points``
    per revolution, delayed by ``lag_deg``, repeated ``n_cycles`` times, plus white noise of
    ``noise_fraction`` of its peak (seeded), written by :func:`write_synthetic_measurement` as
    microstrain (the pushrod's Young's modulus in the header).

    Parameters
    ----------
    case : vtlib.case.Case
    folder : str or Path  where the file goes (its name says ``synthetic``)
    cam_speed_rpm : float  [r/min]
    cam_step_deg : float  [deg]  the simulation's step
    n_points : int  samples per revolution
    n_cycles : int
    lag_deg : float  [deg]
    noise_fraction : float  [-]  noise standard deviation over the peak stress
    seed : int
    truth : mapping  ``damping_ratio``, ``pivot stiffness scale``
    step_warning : bool  passed to the simulation (False: its step check is not warned of)

    Returns
    -------
    Path of the written CSV
    """
    from vtlib.dynamics import simulate

    for name, value, least in (("n_points", n_points, 8), ("n_cycles", n_cycles, 1)):
        if not isinstance(value, (int, np.integer)) or value < least:
            raise ValueError(f"{name} must be a whole number >= {least} [-], got {value!r}")
    grid = np.arange(n_points) * (2 * math.pi / n_points)
    run = simulate(
        with_damping_and_pivot(case, truth),
        cam_speed_rpm=cam_speed_rpm,
        cam_step_deg=cam_step_deg,
        step_warning=step_warning,
    )
    clean = shift_periodic(simulated_stress(run.frame, grid), math.radians(lag_deg))
    rng = np.random.default_rng(seed)
    noisy = np.tile(clean, n_cycles) + rng.normal(
        0.0, noise_fraction * clean.max(), n_cycles * n_points
    )
    pushrod = case.train.element(case.train.roles["pushrod element"])
    return write_synthetic_measurement(
        Path(folder) / f"synthetic_pushrod_strain_{cam_speed_rpm:.0f}rpm.csv",
        np.arange(n_cycles * n_points) * (360.0 / n_points),
        noisy,
        cam_speed_rpm=cam_speed_rpm,
        how_made=(
            f"vtlib simulate at {dict(truth)}, lag {lag_deg:g} deg, white noise "
            f"{100 * noise_fraction:g}% of peak, seed {seed}"
        ),
        youngs_modulus=pushrod.material.E,
    )


__all__ = [
    "ANGLE_COLUMNS",
    "SIGNAL_COLUMNS",
    "Measurement",
    "CycleAverage",
    "Comparison",
    "Identification",
    "load_measurement",
    "write_synthetic_measurement",
    "strain_to_stress",
    "cycle_average",
    "lowpass",
    "resample_periodic",
    "shift_periodic",
    "align_phase",
    "compare",
    "identify_parameters",
    "simulated_stress",
    "simulation_model",
    "SimulationMatch",
    "compare_with_simulation",
    "SYNTHETIC_TRUTH",
    "SYNTHETIC_LAG_DEG",
    "SYNTHETIC_SPEED_RPM",
    "SYNTHETIC_CAM_STEP_DEG",
    "with_damping_and_pivot",
    "synthetic_record",
]
