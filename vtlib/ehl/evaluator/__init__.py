"""The fast film evaluator: the line-contact EHL film from a table of the solver's own solves.

For one oil and one reduced modulus E', the answer of ``solve_line_contact`` depends on three
groups: Moes's load number M = W' U_sum^(-1/2) (W' = w/(E' R), U_sum = 2 U), the speed
number U = eta0 |u_e|/(E' R) and the slide-to-roll ratio SRR = |u_s|/|u_e|. The table
(``data/ehl_film_table.npz``) holds on nodes piecewise uniform in ln M and ln U, and on each
U line uniform in ln(1 + k SRR/S_top(U)): g = ln(h_c/h_c,Moes), the load exponent
n = -d ln h_c/d ln w, ln(h_min/h_c), ln(p_max/p_H) and the traction coefficient T/w.

g is interpolated by quintic Hermite along ln M (nodal slopes from n, curvatures that make
it C3), cubic Hermite along ln U (three-point slopes) and Catmull-Rom along the SRR
coordinate (zero slope at SRR = 0); dh_c/dw is the derivative of that interpolant, so K_oil
is consistent with h_c; the other fields are trilinear. Speed, load and radius are axes:
only another oil or E' needs a rebuild (``python -m vtlib.ehl.evaluator build``).

Accuracy against direct solves: h_s and h_c within 0.5 %; K_oil(h_s), the default law's,
median 0.1-0.3 %, worst 2-4 % over simulated cycles (5.6 % between the nodes; at random
points 2 % against grid-converged solves), K_oil(h_c) within 1.1 % over the cycles
(docs/numerics.md, re-measured by ``python -m vtlib.ehl.evaluator check``, with
``--reference-nodes 4097`` against grid-converged solves).

Modules: ``lookup`` (:class:`FilmEvaluator`, :func:`film_evaluator`), ``build``
(``build_table``, ``save_table``), ``check`` (``measure_error`` and the audits).
"""

from vtlib.ehl.evaluator.lookup import FilmEvaluator, FilmState, film_evaluator

__all__ = ["FilmEvaluator", "FilmState", "film_evaluator"]
