"""Coupled elastic dynamics of the valve train (docs/model.md sections 5 and 6).

``simulate(case, cam_speed_rpm, cam_step_deg=0.1, oil_film=True, ...) -> SimulationResult``:
Newmark average-acceleration integration of the train (the paper's 20 DOFs, the valve spring
in 8 elements for its surge) with the cam-tappet total law (dry contact and oil film in
series, solved by Newton at every step), unilateral joints, lash and seat contacts, damping on
the elastic motion relative to the rigid train (none across an open gap), cycles until
periodic. Submodules: ``newmark`` (the integrator, independent of the valve train),
``contact_law`` (the cam-tappet law inside a step), ``train`` (the case wiring and the
output frame).
"""

from vtlib.dynamics.train import (
    COLUMNS,
    SimulationResult,
    SimulationSettings,
    TrainDynamics,
    cam_law,
    case_with,
    jump_speed,
    prepare,
    rigid_jump_speed_rpm,
    rigid_train_force,
    simulate,
    static_rest,
    step_check,
    step_entry,
    step_note,
    time_one_cycle,
)

__all__ = [
    "COLUMNS",
    "SimulationResult",
    "SimulationSettings",
    "TrainDynamics",
    "cam_law",
    "case_with",
    "jump_speed",
    "prepare",
    "rigid_jump_speed_rpm",
    "rigid_train_force",
    "simulate",
    "static_rest",
    "step_check",
    "step_entry",
    "step_note",
    "time_one_cycle",
]
