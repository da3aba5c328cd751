"""vtlib.experiment's synthetic example and its comparison with the simulation (notebook 06):
the pipeline recovers what the record was made with."""

import math

import numpy as np
import pytest

from vtlib import experiment


def test_with_damping_and_pivot_sets_both_parameters(case):
    changed = experiment.with_damping_and_pivot(
        case, {"damping_ratio": 0.08, "pivot stiffness scale": 0.6}
    )
    assert changed.train.damping_ratio == 0.08
    k_z = case.train.pivot_stiffness["z"]
    for direction, k in changed.train.pivot_stiffness.items():
        assert k == pytest.approx(0.6 * k_z, rel=1e-12), f"pivot stiffness {direction}"
    assert case.train.damping_ratio != 0.08, "the case itself is left unchanged"


@pytest.mark.filterwarnings("ignore:time step")  # the step check: the notebook prints it
def test_the_pipeline_recovers_the_lag_of_the_synthetic_record(case, tmp_path):
    path = experiment.synthetic_record(case, tmp_path, n_cycles=4)
    assert "synthetic" in path.name
    measurement = experiment.load_measurement(path)
    assert measurement.synthetic and measurement.n_cycles == 4
    assert measurement.cam_speed_rpm == experiment.SYNTHETIC_SPEED_RPM
    # the simulation at the record's own parameters: only the lag and the noise differ
    truth = experiment.with_damping_and_pivot(case, experiment.SYNTHETIC_TRUTH)
    match = experiment.compare_with_simulation(
        measurement,
        truth,
        cam_step_deg=experiment.SYNTHETIC_CAM_STEP_DEG,
        n_points=360,
        cutoff_order=40.0,
        step_warning=False,
    )
    assert match.simulation.step_warning, "the step check kept with the run compared"
    # within a tenth of the 1 degree grid step (the noise is 3 % of the peak per sample)
    assert math.degrees(match.lag) == pytest.approx(experiment.SYNTHETIC_LAG_DEG, abs=0.1)
    assert match.comparison.correlation > 0.99, "the same model: only noise between them"
    assert abs(match.comparison.peak_error_relative) < 0.03, "peak within the noise level"
    assert np.all(np.isfinite(match.simulated)) and match.simulated.shape == (360,)


def test_synthetic_record_refuses_a_bad_grid(case, tmp_path):
    with pytest.raises(ValueError, match="n_points"):
        experiment.synthetic_record(case, tmp_path, n_points=2.5)
