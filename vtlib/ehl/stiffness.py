"""Oil film stiffness of a line contact (MODEL.md section 4), three named definitions.

- ``"central"`` (default): K_oil = -L dw/dh_c > 0, load increment over central film change,
  the definition of the oil film stiffness literature the paper builds on.
- ``"minimum"``: -L dw/dh_min.
- ``"approach"``: L dw/d(delta), the total normal approach of points at ``reference_depth``
  in both bodies; it contains the elastic compliance of the bodies and must not be put in
  series with a dry contact stiffness.

Sign: in the piezoviscous-rigid regime (light load, fast entrainment; Moes M of about 1-3
with L of about 8 and more, e.g. ramps and flanks of the default cam) h_c hardly depends on the
load and can even grow with it (elastic flattening at the centre) while h_min still falls:
K_oil ("central") is then huge or negative, K_oil ("minimum") stays positive. Such values are
reported as computed, never clipped.

The derivative comes from the solver (``route="newton"``: the implicit function theorem on
the converged Newton system, Richardson extrapolated; in thick films, Moes's H above about
2.5, a secant of two solves at +-10 % of the load, see ``solve_line_contact``) or from two
solves at w (1 +- eps) (``route="increment"``). The increments follow the Newton route's
path: for h_c on the base solution's nodes fixed in space (with its Richardson partner, except
in the thick films of the secant), for h_min and the approach on its grid in Hertz units
(``solve_line_contact`` says why). They agree within 0.1 % in elastic films (tests). In thick
films a small increment measures the local slope of the discrete film, which carries the
sawtooth of the pinned cavitation node: at eps = 1e-3 it can be a few % off the solver's
value; at eps = 0.1 it is the secant's construction (tests).
"""

from __future__ import annotations

import math

from vtlib import _validate as V
from vtlib.ehl.solver import _on_physical_nodes, _secant_weight, solve_line_contact

DEFINITIONS = ("central", "minimum", "approach")


def oil_film_stiffness(
    load_per_length,
    radius,
    e_prime,
    entrainment_velocity,
    cam_width,
    sliding_velocity=0.0,
    lubricant=None,
    definition="central",
    route="newton",
    eps=1e-3,
    n_nodes="auto",
    result=None,
    **solver_kw,
):
    """Oil film stiffness [N/m] of a line contact of width ``cam_width`` [m].

    Parameters
    ----------
    load_per_length, radius, e_prime, entrainment_velocity, sliding_velocity, lubricant :
        as :func:`vtlib.ehl.solve_line_contact` (SI).
    cam_width : float
        Contact length L [m].
    definition : {"central", "minimum", "approach"}
    route : {"newton", "increment"}
        Newton: from the converged system; increment: central difference of two solves at
        w (1 +- eps).
    result : EHLResult, optional
        An already converged solution at this load (saves the solve on the Newton route).

    Returns
    -------
    float
        K [N/m], positive.
    """
    L = V.positive("cam_width", cam_width, "m")
    V.choice("definition", definition, DEFINITIONS)
    V.choice("route", route, ("newton", "increment"))
    args = (radius, e_prime, entrainment_velocity, sliding_velocity, lubricant)
    if route == "newton":
        r = result or solve_line_contact(load_per_length, *args, n_nodes=n_nodes, **solver_kw)
        d = {"central": r.dh_c_dw, "minimum": r.dh_min_dw, "approach": -r.d_approach_dw}
        return -L / d[definition]
    w = V.positive("load_per_length", load_per_length, "N/m")
    base = result or solve_line_contact(w, *args, n_nodes=n_nodes, **solver_kw)
    if definition == "central":
        # on the base's nodes fixed in space, the path of the Newton route's dh_c/dw, and with
        # its Richardson partner where the Newton route extrapolates (not in the thick films
        # of the secant, which is taken on the fine grid)
        pair = math.isfinite(base.grid_correction) and _secant_weight(base) < 1.0
        rp = _on_physical_nodes(base, 1 + eps, extrapolate=pair)
        rm = _on_physical_nodes(base, 1 - eps, extrapolate=pair)
    else:
        # on the base's grid in Hertz units, the path of dh_min/dw and of the approach
        n = base._state["n"]
        rp = solve_line_contact(w * (1 + eps), *args, n_nodes=n, previous=base, **solver_kw)
        rm = solve_line_contact(w * (1 - eps), *args, n_nodes=n, previous=base, **solver_kw)
        if rp._state["X"] is not rm._state["X"]:
            raise RuntimeError("load increment changed the grid; use a smaller eps")

    def q(r):
        from vtlib.ehl.solver import approach

        return {"central": r.h_c, "minimum": r.h_min, "approach": -approach(r)}[definition]

    return -L * 2 * eps * w / (q(rp) - q(rm))
