"""Regenerate every figure of the workbook headless: ``python -m vtlib reproduce``.

The registry (:func:`registry`) names each figure, the notebook that shows it, and the
vtlib.plots function that draws it, with its settings for the full and the ``--quick`` run;
the notebooks call the same functions, so a figure and its notebook cannot drift. Each figure
is written as ``<name>.png`` with ``<name>.csv`` beside it: the plotted data, under a header of
``#`` lines that records the vtlib version, the figure, its settings, and the case's parameters
with a SHA-256 of each of its data files. ``index.csv`` lists every figure with its status and
run time. A figure whose function is not importable is reported as skipped, not dropped.
``--quick`` draws the same figures from coarser runs so that a check runs within two minutes on
two cores; the full run stays within ten. Matplotlib runs on the Agg backend.
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib
import json
import os
import sys
import time
import traceback
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from vtlib import _validate

FULL = {
    "speeds_rpm": tuple(range(300, 4001, 100)),
    "cam_step_deg": 0.1,
    "jump_tolerance_rpm": 25.0,
    "jump_cam_step_deg": 0.2,
}
"""Run-wide settings of the full run: the speed sweep of notebook 07's figures (every 100
r/min, the simulation's default step) and the jump-speed search of notebook 05's."""

QUICK = {
    "speeds_rpm": (500, 1000, 1500, 2000, 2500, 3000, 3500, 4000),
    "cam_step_deg": 0.5,
    "max_cycles": 4,
    "jump_tolerance_rpm": 100.0,
    "jump_cam_step_deg": 0.5,
}
"""Run-wide settings of ``--quick``: eight speeds at a 0.5 degree step, at most four cycles a
run (the spread of a run that does not repeat is then over cycles 2-4), the jump speed to
100 r/min at 0.5 degrees; each figure's own quick settings are in the registry."""


@dataclass(frozen=True)
class FigureSpec:
    """One figure of the workbook.

    Attributes
    ----------
    name : str
        File stem (``<notebook number>_<what>``; says ``synthetic`` for synthetic data).
    notebook : str
        The notebook that shows it.
    title : str
    figure : str
        ``"module:function"`` of the vtlib.plots function that draws it, which returns
        ``(Figure, DataFrame of what it draws)``.
    inputs : tuple of str
        What the run passes it by keyword: ``case``, ``sweep`` (the run's speed sweep, made
        once), ``sweeps`` (that sweep and the central-film law's, by law name),
        ``jump_speed_rpm`` (made once), ``max_workers``.
    full, quick : dict
        Its settings (keyword arguments) in the full and the quick run; the function's
        defaults, which the notebook uses, where not given.
    """

    name: str
    notebook: str
    title: str
    figure: str
    inputs: tuple = ("case",)
    full: dict = field(default_factory=dict)
    quick: dict = field(default_factory=dict)

    @property
    def requires(self) -> tuple:
        """``"module:attribute"`` that must be importable (else the figure is skipped)."""
        return (self.figure,)

    @property
    def uses_case(self) -> bool:
        """Whether it depends on the case (its parameters go into the CSV header)."""
        return bool({"case", "sweep", "sweeps", "jump_speed_rpm"} & set(self.inputs))

    def settings(self, quick: bool) -> dict:
        """Its settings in this run (quick ones over the full ones)."""
        return {**self.full, **(self.quick if quick else {})}


def _available(requirement: str) -> bool:
    module, _, attribute = requirement.partition(":")
    try:
        mod = importlib.import_module(module)
    except ImportError:
        return False
    return not attribute or hasattr(mod, attribute)


def _function(requirement: str):
    module, _, attribute = requirement.partition(":")
    return getattr(importlib.import_module(module), attribute)


@dataclass
class Run:
    """State of one reproduce run: its settings and the inputs figures share (the speed sweep
    and the jump speed are computed once). Made fresh by :func:`reproduce`."""

    settings: dict
    case_given: object = None
    simulate: object = None
    max_workers: int | None = None
    progress: bool = True
    memo: dict = field(default_factory=dict)

    def case(self):
        if "case" not in self.memo:
            if self.case_given is not None:
                self.memo["case"] = self.case_given
            else:
                from vtlib.case import load_case

                self.memo["case"] = load_case()
        return self.memo["case"]

    def _cycles(self):
        """The run's cycle limit as a keyword of the sweeps' simulations (none: theirs, or a
        stand-in ``simulate`` that takes no such keyword)."""
        import inspect

        limit = self.settings.get("max_cycles")
        if limit is None or (
            self.simulate is not None
            and "max_cycles" not in inspect.signature(self.simulate).parameters
        ):
            return {}
        return {"max_cycles": limit}

    def sweep(self):
        """The speed sweep with and without the oil film (computed once per run)."""
        if "sweep" not in self.memo:
            from vtlib.studies import speed_sweep

            kw = {} if self.simulate is None else {"simulate": self.simulate}
            self.memo["sweep"] = speed_sweep(
                self.case(),
                self.settings["speeds_rpm"],
                progress=self.progress,
                max_workers=self.max_workers,
                cam_step_deg=self.settings["cam_step_deg"],
                **self._cycles(),
                **kw,
            )
        return self.memo["sweep"]

    def sweeps(self):
        """The speed sweep under each cam-tappet law (``vtlib.studies.LAWS``): the run's sweep
        and the same speeds with the central-film law (computed once per run). A stand-in
        ``simulate`` without the law's keywords runs the same law twice."""
        if "sweeps" not in self.memo:
            import inspect

            from vtlib.studies import LAWS, speed_sweep

            kw = {} if self.simulate is None else {"simulate": self.simulate}
            params = inspect.signature(self.simulate).parameters if self.simulate else None
            sweeps = {}
            for name, law in LAWS.items():
                if not law:
                    sweeps[name] = self.sweep()
                    continue
                if params is not None and not all(k in params for k in law):
                    law = {}
                sweeps[name] = speed_sweep(
                    self.case(),
                    self.settings["speeds_rpm"],
                    progress=self.progress,
                    max_workers=self.max_workers,
                    cam_step_deg=self.settings["cam_step_deg"],
                    **self._cycles(),
                    **kw,
                    **law,
                )
            self.memo["sweeps"] = sweeps
        return self.memo["sweeps"]

    def jump_speed_rpm(self):
        """The train's jump speed [r/min] for notebook 05's figures (computed once per run)."""
        if "jump" not in self.memo:
            from vtlib.plots.dynamics import search_jump_speed

            self.memo["jump"] = search_jump_speed(
                self.case(),
                tolerance_rpm=self.settings["jump_tolerance_rpm"],
                cam_step_deg=self.settings["jump_cam_step_deg"],
            )
        return self.memo["jump"]

    def input(self, name):
        if name == "max_workers":
            return self.max_workers
        return getattr(self, name)()

    def make(self, spec: FigureSpec):
        """``(Figure, DataFrame)`` of one figure in this run."""
        kwargs = {name: self.input(name) for name in spec.inputs}
        kwargs.update(spec.settings(self.settings["quick"]))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # step checks: the settings say them
            return _function(spec.figure)(**kwargs)

    def header_settings(self, spec: FigureSpec):
        """The settings a figure's CSV header records."""
        out = dict(spec.settings(self.settings["quick"]))
        if "sweep" in spec.inputs or "sweeps" in spec.inputs:
            out["sweep"] = {k: self.settings[k] for k in ("speeds_rpm", "cam_step_deg")}
        if "jump_speed_rpm" in spec.inputs:
            out["jump speed search"] = {
                k: self.settings[k] for k in ("jump_tolerance_rpm", "jump_cam_step_deg")
            }
        return out or "the figure function's defaults"


def registry() -> list[FigureSpec]:
    """Every figure of the workbook, in notebook order."""
    nb = {
        1: "01_element_derivation.ipynb",
        2: "02_natural_frequencies.ipynb",
        3: "03_ehl.ipynb",
        4: "04_contact_stiffness.ipynb",
        5: "05_dynamics.ipynb",
        6: "06_experiment_comparison.ipynb",
        7: "07_speed_studies.ipynb",
    }
    p = "vtlib.plots."
    event = {"cam_step_deg": 16.0}  # the EHL cycles' quick step (1 degree in the full run)
    # fmt: off
    return [
        FigureSpec("01_cantilever_convergence", nb[1],
                   "Slender cantilever against the Euler-Bernoulli roots",
                   p + "elements:convergence_figure", inputs=()),
        FigureSpec("01_slenderness", nb[1], "What rotary inertia and shear take away",
                   p + "elements:slenderness_figure", inputs=()),
        FigureSpec("02_train_outline", nb[2], "The train in the XOZ plane",
                   p + "modes:train_outline_figure"),
        FigureSpec("02_mode_shapes", nb[2], "The first four mode shapes",
                   p + "modes:mode_shapes_figure"),
        FigureSpec("02_compliance_budget", nb[2],
                   "Each part's share of the compliance at the cam (reference stiffnesses)",
                   p + "modes:compliance_budget_figure"),
        FigureSpec("02_cam_orders", nb[2], "Cam harmonic orders against the first modes",
                   p + "modes:cam_orders_figure"),
        FigureSpec("02_slider_defaults", nb[2], "The modes slider view at its defaults",
                   p + "modes:mode_figure"),
        FigureSpec("02_surge", nb[2],
                   "Spring surge beside the train's modes, the pushrod's lateral mode, cam orders",
                   p + "modes:surge_figure"),
        FigureSpec("03_cam_kinematics", nb[3],
                   "Lift, radius of curvature and surface velocities of the cam, 2000 r/min",
                   p + "ehl:cam_kinematics_figure"),
        FigureSpec("03_ehl_contacts", nb[3],
                   "Pressure and film at four cam angles, 2000 r/min (rigid-train force)",
                   p + "ehl:contacts_figure"),
        FigureSpec("03_ehl_cycle", nb[3],
                   "h_s, h_min and K_oil(h_s) over the cam event at three speeds",
                   p + "ehl:cycle_figure", inputs=("case", "max_workers"), quick=event),
        FigureSpec("03_film_definitions", nb[3],
                   "h_s, h_c, h_min and their K_oil over the event, 2000 r/min",
                   p + "ehl:film_definitions_figure", quick=event),
        FigureSpec("03_central_film_probe", nb[3],
                   "Why K_oil(h_c) turns negative: film profiles at three loads, 124 deg",
                   p + "ehl:central_film_probe_figure"),
        FigureSpec("03_reversal", nb[3],
                   "The entrainment reversal: squeeze film against the quasi-steady films",
                   p + "ehl:reversal_figure",
                   quick={"cam_angles_deg": (153.0, 154.0, 155.0, 156.0, 157.0)}),
        FigureSpec("03_ehl_references", nb[3],
                   "Solver films against Moes, Pan-Hamrock, Dowson-Higginson",
                   p + "ehl:film_formulas_figure", quick={"n_loads": 3}),
        FigureSpec("03_evaluator_vs_direct", nb[3],
                   "h_s over the event at 2000 r/min: fast evaluator against the direct solver",
                   p + "ehl:evaluator_figure", quick=event),
        FigureSpec("03_slider_defaults", nb[3], "The film explorer slider view at its defaults",
                   p + "ehl:single_contact_figure"),
        FigureSpec("04_contact_mesh", nb[4],
                   "The FE bodies of the dry contact (10 kN at the nose radius)",
                   p + "contact:contact_mesh_figure"),
        FigureSpec("04_contact_pressure", nb[4],
                   "FE contact pressure against Hertz (10 kN, nose radius)",
                   p + "contact:contact_pressure_figure"),
        FigureSpec("04_dry_stiffness_table", nb[4],
                   "K_d from the committed FE table over force and radius",
                   p + "contact:dry_stiffness_table_figure"),
        FigureSpec("04_reference_points", nb[4], "K_d for several choices of reference points",
                   p + "contact:reference_points_figure"),
        FigureSpec("04_dry_stiffness_over_cycle", nb[4],
                   "K_d over the cam event, quasi-static force, cam axis at r_b and r_b + s",
                   p + "contact:dry_stiffness_over_cycle_figure"),
        FigureSpec("04_series_stiffness", nb[4], "K_c / K_d over K_oil / K_d (springs in series)",
                   p + "contact:series_stiffness_figure", inputs=()),
        FigureSpec("04_stiffness_over_cycle", nb[4],
                   "K_oil, K_d and K_c over the cam cycle, rigid-train force, 1000 and 3000 r/min",
                   p + "contact:stiffness_over_cycle_figure"),
        FigureSpec("04_stribeck", nb[4],
                   "Friction and asperity share against entrainment speed: Stribeck curves",
                   p + "contact:stribeck_figure",
                   quick={"entrainment_speeds": (0.01, 0.1, 1.0, 10.0)}),
        FigureSpec("04_slider_defaults", nb[4],
                   "The K_d slider view at its defaults (375 N, R = 19 mm)",
                   p + "contact:dry_stiffness_lookup_figure"),
        FigureSpec("05_response", nb[5],
                   "Contact force, valve lift, DTE, film and pushrod stress at 1500 r/min, "
                   "film and dry", p + "dynamics:response_figure", quick={"cam_step_deg": 0.5}),
        FigureSpec("05_spring_force", nb[5],
                   "The coil's force at retainer and seat, and the closing impact, 1500 r/min",
                   p + "dynamics:spring_force_figure", quick={"cam_step_deg": 0.5}),
        FigureSpec("05_speed", nb[5],
                   "Peak and lowest event contact force against cam speed, jump speed marked",
                   p + "dynamics:speed_figure", inputs=("case", "jump_speed_rpm"),
                   quick={"cam_step_deg": 0.5, "max_cycles": 4}),
        FigureSpec("05_step_convergence", nb[5],
                   "Contact force above the jump speed for three cam steps",
                   p + "dynamics:step_convergence_figure", inputs=("case", "jump_speed_rpm"),
                   quick={"cam_steps_deg": (0.4, 0.2, 0.1)}),
        FigureSpec("05_mixed_lubrication", nb[5],
                   "Lambda, asperity share, film, stiffnesses and friction over the cycle, "
                   "2000 r/min", p + "dynamics:mixed_lubrication_figure",
                   quick={"cam_step_deg": 0.5}),
        FigureSpec("05_reversal", nb[5],
                   "The film and the force at the entrainment reversals, 2000 r/min",
                   p + "dynamics:reversal_figure", quick={"cam_step_deg": 0.5}),
        FigureSpec("05_slider_defaults", nb[5],
                   "The dynamics slider view at its defaults (2000 r/min)",
                   p + "dynamics:response_summary_figure"),
        FigureSpec("06_synthetic_pushrod_stress", nb[6],
                   "SYNTHETIC example: pushrod stress against the simulation",
                   p + "experiment:pushrod_stress_figure"),
        FigureSpec("07_speed_study", nb[7], "K_oil, contact force, h_min and DTE against cam speed",
                   p + "studies:speed_study_figure", inputs=("sweep",)),
        FigureSpec("07_critical_speed", nb[7], "Peak contact force against cam speed (log-log)",
                   p + "studies:critical_speed_figure", inputs=("sweep",)),
        FigureSpec("07_cycle", nb[7], "One cycle with and without the oil film, 2000 r/min",
                   p + "studies:cycle_figure", inputs=("sweep",),
                   full={"cam_speed_rpm": 2000.0}),
        FigureSpec("07_K_oil_over_speeds", nb[7], "K_oil over the cam event at four speeds",
                   p + "studies:speeds_overlay_figure", inputs=("sweep",)),
        FigureSpec("07_surge_comparison", nb[7],
                   "Peak force, critical speed and C1-C4 with and without spring surge",
                   p + "studies:surge_comparison_figure", inputs=("case", "max_workers"),
                   full={"cam_step_deg": 0.5},
                   quick={"speeds_rpm": (1500, 3000), "cam_step_deg": 2.0}),
        FigureSpec("07_friction_vs_speed", nb[7],
                   "Camshaft friction torque, power and energy per cycle against cam speed",
                   p + "studies:friction_speed_figure", inputs=("sweep",)),
        FigureSpec("07_conclusions_both_laws", nb[7],
                   "C1-C4 under the new law and the central-film law; compliance budget",
                   p + "studies:laws_conclusions_figure", inputs=("sweeps", "case"),
                   full={"cam_speed_rpm": 2000.0}),
        FigureSpec("07_conclusions", nb[7],
                   "The paper's conclusions C1-C4 and the compliance budget at 2000 r/min",
                   p + "studies:conclusions_figure", inputs=("sweep", "case"),
                   full={"cam_speed_rpm": 2000.0}),
    ]
    # fmt: on


# --------------------------------------------------------------------------------------------
# writing
# --------------------------------------------------------------------------------------------


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _scalars(obj, prefix, out, depth=0):
    if dataclasses.is_dataclass(obj) and depth < 2:
        for f in dataclasses.fields(obj):
            _scalars(getattr(obj, f.name), f"{prefix}{f.name}.", out, depth + 1)
    elif isinstance(obj, (int, float, str, bool)) and not isinstance(obj, type):
        out[prefix.rstrip(".")] = obj


def case_parameters(case) -> dict:
    """The case's parameters for a CSV header: key numbers of the train, the cam-tappet
    geometry, the oil, and a SHA-256 of each data file (which pins every other value)."""
    out = {"case path": str(getattr(case, "path", ""))}
    train = getattr(case, "train", None)
    for name in (
        "rocker_ratio",
        "valve_lash",
        "lash_at_tappet",
        "spring_rate",
        "spring_preload",
        "damping_ratio",
        "damping_modes",
        "n_dof",
    ):
        try:
            value = getattr(train, name)
        except Exception:  # a property that cannot be computed for this train
            continue
        out[f"train.{name}"] = value
    geometry = getattr(train, "cam_tappet", None)
    if geometry is not None:
        _scalars(geometry, "cam_tappet.", out)
    lubricant = getattr(case, "lubricant", None)
    if lubricant is not None:
        _scalars(lubricant, "lubricant.", out)
    cam = getattr(case, "cam", None)
    try:
        out["cam.max_lift [m]"] = float(cam.max_lift)
    except Exception:  # no cam, or a profile without max_lift
        pass
    folder = Path(getattr(case, "path", "") or "")
    for name in ("valvetrain.json", "cam_profile.csv", "lubricant.json"):
        p = folder / name if folder.is_dir() else None
        if p is not None and p.is_file():
            out[f"sha256 {name}"] = _sha256(p)
    return out


def _atomic_write(targets: dict):
    """Write each ``path`` of ``targets`` (path -> ``write(tmp)``) to a temporary name beside
    it; once all are whole, rename them onto their paths.

    An interrupt, a full disk or any error while writing leaves every path as it was (the old
    file or none, the old pair of a figure's PNG and CSV together) and no temporary file.
    """
    tmps = {path: path.with_name(f".{path.name}.part") for path in targets}
    try:
        for path, write in targets.items():
            write(tmps[path])
        for path, tmp in tmps.items():
            os.replace(tmp, path)
    except BaseException:
        for tmp in tmps.values():
            tmp.unlink(missing_ok=True)
        raise


def write_figure(fig, data: pd.DataFrame, folder: Path, spec: FigureSpec, header: dict, dpi=100):
    """Write ``<name>.png`` and ``<name>.csv`` (plotted data under a ``#`` header) together,
    through temporary files renamed when both are whole."""
    import matplotlib.pyplot as plt

    folder = Path(folder)
    png = folder / f"{spec.name}.png"
    csv = folder / f"{spec.name}.csv"
    lines = [f"# {k}: {json.dumps(v) if not isinstance(v, str) else v}" for k, v in header.items()]
    text = "\n".join(lines) + "\n" + data.to_csv(float_format="%.8g")
    try:
        _atomic_write(
            {
                png: lambda t: fig.savefig(t, format="png", dpi=dpi, bbox_inches="tight"),
                csv: lambda t: t.write_text(text, encoding="utf-8"),
            }
        )
    finally:
        plt.close(fig)
    return png, csv


INDEX_COLUMNS = ("name", "notebook", "title", "status", "png", "csv", "seconds")


def _write_index(folder: Path, rows: list, names: list) -> pd.DataFrame:
    """``index.csv``: this run's rows, and those of earlier runs whose files are still there
    (a run with ``only`` keeps the rest of the folder listed), in registry order."""
    path = folder / "index.csv"
    kept = {}
    if path.is_file():
        try:
            old = pd.read_csv(path, keep_default_na=False)
        except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError):
            old = pd.DataFrame(columns=INDEX_COLUMNS)
        for row in old.to_dict("records"):
            files = [row.get(k) for k in ("png", "csv")]
            if row.get("status") == "written" and all(f and (folder / f).is_file() for f in files):
                kept[row["name"]] = row
    kept.update({row["name"]: row for row in rows})
    order = {name: i for i, name in enumerate(names)}
    index = pd.DataFrame(
        sorted(kept.values(), key=lambda r: order.get(r["name"], len(order))),
        columns=list(INDEX_COLUMNS),
    )
    _atomic_write({path: lambda t: index.to_csv(t, index=False)})
    return index


def check_out_folder(out) -> Path:
    """The output folder, made if missing and proved writable; a ValueError naming it if it
    is a file, lies under a file or cannot be written (checked before any computing)."""
    folder = _validate.path("out", out)
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"out {str(folder)!r} is a file, not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f".vtlib-write-test-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as err:
        raise ValueError(
            f"out {str(folder)!r} cannot be made or written: {err.strerror or err}"
        ) from None
    return folder


def reproduce(
    out="figures",
    quick=False,
    *,
    only=None,
    progress=True,
    case=None,
    simulate=None,
    max_workers=None,
) -> pd.DataFrame:
    """Regenerate the workbook's figures as PNG + CSV in ``out``.

    Parameters
    ----------
    out : str or Path
        Output folder (made if missing).
    quick : bool
        Coarser runs (QUICK settings) instead of FULL.
    only : sequence of str, optional
        Figure names (or prefixes such as ``"07_"``) to make; default all.
    progress : bool
        Progress on stderr (one line per figure, the sweep's bar).
    case : vtlib.case.Case, optional
        Default ``vtlib.load_case()``.
    simulate : callable, optional
        Stand-in for ``vtlib.dynamics.simulate`` in the speed sweep (tests).
    max_workers : int, optional
        Process-pool size of the sweep and of notebook 03's EHL cycles (default: all cores).

    Returns
    -------
    DataFrame
        The index also written to ``out/index.csv``: name, notebook, title, status, files,
        seconds.
    """
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    import vtlib

    _validate.boolean("quick", quick)
    _validate.boolean("progress", progress)
    if max_workers is not None:
        max_workers = _validate.integer("max_workers", max_workers, 1)
    if only is not None:
        only = (only,) if isinstance(only, str) else only
        if not all(isinstance(o, str) for o in only):
            raise ValueError(f"only must be figure names or prefixes (strings), got {only!r}")
    folder = check_out_folder(out)
    settings = dict(QUICK if quick else FULL)
    settings["quick"] = bool(quick)
    run = Run(
        settings=settings,
        case_given=case,
        simulate=simulate,
        max_workers=max_workers,
        progress=progress,
    )
    specs = registry()
    if only:
        specs = [s for s in specs if any(s.name.startswith(o) for o in only)]
        if not specs:
            names = [s.name for s in registry()]
            raise ValueError(f"only={list(only)!r} matches no figure; figures: {names}")
    rows = []
    names = [s.name for s in registry()]
    t_start = time.perf_counter()
    with plt.rc_context({"figure.dpi": 100}):
        for i, spec in enumerate(specs, 1):
            missing = [r for r in spec.requires if not _available(r)]
            row = {"name": spec.name, "notebook": spec.notebook, "title": spec.title}
            if missing:
                row.update(
                    status=f"skipped: {', '.join(missing)} not available",
                    png="",
                    csv="",
                    seconds=0.0,
                )
                rows.append(row)
                _write_index(folder, rows, names)
                if progress:
                    print(f"[{i}/{len(specs)}] {spec.name}: {row['status']}", file=sys.stderr)
                continue
            t0 = time.perf_counter()
            try:
                fig, data = run.make(spec)
                header = {
                    "vtlib": vtlib.__version__,
                    "figure": f"{spec.name}: {spec.title}",
                    "notebook": spec.notebook,
                    "made by": "python -m vtlib reproduce" + (" --quick" if quick else ""),
                    "settings": run.header_settings(spec),
                }
                if "synthetic" in spec.name:
                    header["SYNTHETIC"] = "made from the model plus noise, NOT a measurement"
                if spec.uses_case:
                    header.update(case_parameters(run.case()))
                else:
                    header["case"] = "not used by this figure"
                png, csv = write_figure(fig, data, folder, spec, header)
            except Exception as exc:  # report, go on with the other figures, exit 1 at the end
                plt.close("all")
                traceback.print_exc(file=sys.stderr)
                seconds = time.perf_counter() - t0
                row.update(
                    status=f"error: {type(exc).__name__}: {exc}"[:300],
                    png="",
                    csv="",
                    seconds=round(seconds, 2),
                )
                rows.append(row)
                _write_index(folder, rows, names)
                if progress:
                    print(f"[{i}/{len(specs)}] {spec.name}: FAILED", file=sys.stderr)
                continue
            seconds = time.perf_counter() - t0
            row.update(status="written", png=png.name, csv=csv.name, seconds=round(seconds, 2))
            rows.append(row)
            _write_index(folder, rows, names)  # the index follows each figure as it lands
            if progress:
                print(f"[{i}/{len(specs)}] {spec.name}: {seconds:.1f} s", file=sys.stderr)
    index = pd.DataFrame(rows, columns=list(INDEX_COLUMNS))
    _write_index(folder, rows, names)
    if progress:
        total = time.perf_counter() - t_start
        written = int((index["status"] == "written").sum())
        print(
            f"reproduce: {written} of {len(index)} figures in {folder} ({total:.0f} s)",
            file=sys.stderr,
        )
    return index


def _positive_whole_number(text):
    import argparse

    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1 or str(value) != text.strip():
        raise argparse.ArgumentTypeError(f"must be a whole number >= 1, got {text!r}")
    return value


def main(argv=None) -> int:
    """Command line of ``python -m vtlib reproduce``."""
    import argparse

    parser = argparse.ArgumentParser(
        prog="python -m vtlib reproduce",
        description="Regenerate every figure of the workbook (PNG + CSV of the plotted data).",
    )
    parser.add_argument("--out", default="figures", help="output folder (default: figures)")
    parser.add_argument(
        "--quick",
        action="store_true",
        help="coarser runs: 8 speeds, 0.5 degree cam step, at most 4 cycles a run (within 2 min)",
    )
    parser.add_argument(
        "--only", nargs="+", metavar="NAME", help="only the figures whose names start with these"
    )
    parser.add_argument(
        "--workers",
        type=_positive_whole_number,
        default=None,
        help="process-pool size of the speed sweep (default: all cores)",
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress output")
    args = parser.parse_args(argv)
    try:
        check_out_folder(args.out)
    except ValueError as err:
        parser.error(str(err))
    index = reproduce(
        args.out,
        args.quick,
        only=args.only,
        progress=not args.no_progress,
        max_workers=args.workers,
    )
    print(index[["name", "status", "seconds"]].to_string(index=False))
    return 0 if not index["status"].str.startswith("error").any() else 1
