"""How fast each notebook's slider view answers: from the callback's call to the figure drawn.

Each panel is built as its notebook builds it (``vtlib.widgets.<topic>_sliders``); a control is
set to a new value, which calls the view (the computation, the figure, its PNG) exactly as a
slider released in the browser does. Targets: notebook 05 (a simulation per change) within 2 s,
the other views within 1 s, on the CI machine (2 cores). Wall time and this process's processor
time are printed: on a shared machine the processor time is the steadier figure.

Baseline, in the same process: notebook 05's view at the 0.2 deg cam step (the notebooks'
fine setting one click away in the panel) against its default coarse step.

Run: ``python benchmarks/sliders.py``
"""

import contextlib
import io
import statistics
import time
import warnings

import matplotlib

matplotlib.use("Agg")

import vtlib  # noqa: E402
from vtlib import studies, widgets  # noqa: E402

TARGET_S = {"05": 2.0}
"""Targets [s] by notebook; 1 s where not named."""


def time_moves(panel, name, values):
    """Wall and processor seconds of each move of control ``name`` to ``values``."""
    control = widgets.control(panel, name)
    walls, cpus = [], []
    for value in values:
        t, c = time.perf_counter(), time.process_time()
        with contextlib.redirect_stdout(io.StringIO()):  # display() prints outside a kernel
            control.value = value
        walls.append(time.perf_counter() - t)
        cpus.append(time.process_time() - c)
    return walls, cpus


def report(label, walls, cpus, baseline=False):
    target = TARGET_S.get(label[:2], 1.0)
    worst = max(cpus)
    verdict = (
        "baseline" if baseline else f"target {target:g} s: {'met' if worst <= target else 'MISSED'}"
    )
    print(
        f"{label:<24} median {statistics.median(walls):6.2f} s wall, "
        f"{statistics.median(cpus):6.2f} s processor, worst {worst:5.2f} s processor; {verdict}"
    )
    return statistics.median(cpus)


def main():
    warnings.simplefilter("ignore", UserWarning)
    case = vtlib.load_case()
    with contextlib.redirect_stdout(io.StringIO()):
        panels = {
            "01 slenderness": (widgets.slenderness_sliders(), "slenderness", [20.0, 50.0, 200.0]),
            "02 modes": (
                widgets.modes_sliders(case),
                "pushrod_outer_diameter_mm",
                [7.0, 9.0, 11.0],
            ),
            "03 film": (widgets.film_sliders(case), "contact_force_N", [400.0, 1200.0, 2000.0]),
            "04 dry stiffness": (
                widgets.dry_stiffness_sliders(case),
                "contact_force_N",
                [100.0, 1000.0, 3000.0],
            ),
            "05 response": (
                widgets.response_sliders(case),
                "cam_speed_rpm",
                [1500.0, 1800.0, 2500.0, 4000.0],  # 4000 r/min: the slowest of the range
            ),
        }
    print(f"vtlib {vtlib.__version__}: one row per view, three or four slider moves each")
    medians = {}
    for label, (panel, name, values) in panels.items():
        medians[label] = report(label, *time_moves(panel, name, values))

    # notebook 07's view reads a sweep and recomputes nothing: a small one serves
    sweep = studies.speed_sweep(case, (1500.0, 2500.0), cam_step_deg=0.5, progress=False)
    with contextlib.redirect_stdout(io.StringIO()):
        panel = widgets.cycle_sliders(sweep)
    report("07 cycle (quantity)", *time_moves(panel, "quantity", ["contact_force", "h_min"]))
    report("07 cycle (speed)", *time_moves(panel, "cam_speed_rpm", [1500.0, 2500.0]))

    # baseline: notebook 05's view at the fine step
    panel = panels["05 response"][0]
    with contextlib.redirect_stdout(io.StringIO()):
        widgets.control(panel, "cam_step_deg").value = 0.2
    moves = time_moves(panel, "cam_speed_rpm", [1500.0, 2000.0])
    fine = report("05 response, 0.2 deg", *moves, baseline=True)
    print(f"ratio, 0.5 deg default against the 0.2 deg step: {medians['05 response'] / fine:.2f}")


if __name__ == "__main__":
    main()
