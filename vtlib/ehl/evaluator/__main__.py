"""``python -m vtlib.ehl.evaluator build|check``: rebuild the film table, or measure it.

- ``build``: the table for the default case's oil and E' (``vtlib.load_case()``), written to
  ``data/ehl_film_table.npz`` with its measured error at random points in its header;
- ``check --points random|midcells|cycles [--reference-nodes auto|N]``: the evaluator
  against direct solves (``vtlib.ehl.evaluator.check``), on the solver's own grid or on N
  nodes.

Run with ``OPENBLAS_NUM_THREADS=1`` (numpy is loaded before this module runs): on two shared
cores a threaded LU of the Newton matrix is slower, and the committed table was built so.
"""

import argparse
import json


def _nodes(text):
    """--reference-nodes: 'auto' or a whole number of nodes (check.reference_grid)."""
    from vtlib.ehl.evaluator.check import reference_grid

    try:
        return reference_grid(int(text) if text.isdigit() else text)
    except ValueError as e:  # its message names the valid range
        raise argparse.ArgumentTypeError(str(e)) from None


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m vtlib.ehl.evaluator", description=__doc__)
    ap.add_argument("command", choices=["build", "check"])
    ap.add_argument(
        "--points",
        choices=["random", "midcells", "cycles"],
        default="random",
        help="check: random points, between the nodes, or the film states of cam cycles",
    )
    ap.add_argument("--count", type=int, default=40, help="random points (default 40)")
    ap.add_argument("--seed", type=int, default=None, help="random points' seed (check: 7)")
    ap.add_argument(
        "--force",
        choices=["simulated", "rigid-train"],
        default="simulated",
        help="cycles: the simulated force (5 speeds) or the rigid-train force (2000 r/min)",
    )
    ap.add_argument("--speeds", type=float, nargs="+", help="cycles: cam speeds [r/min]")
    ap.add_argument("--case", default=None, help="check: a case folder (default: data/)")
    ap.add_argument("--workers", type=int, default=2, help="processes (default 2)")
    ap.add_argument(
        "--reference-nodes",
        type=_nodes,
        default="auto",
        help="check: the direct solves' grid, 'auto' (default: the table's own cells) or a "
        "node count (4097: grid-converged load exponents, about 25 s a point)",
    )
    a = ap.parse_args(argv)

    from vtlib.case import load_case
    from vtlib.ehl.evaluator import build, check, lookup

    if a.command == "build":
        case = load_case()
        lub, ep = case.lubricant, case.train.cam_tappet.e_prime
        table, header = build.build_table(lub, ep, progress=True, workers=a.workers)
        hdr = dict(header, lubricant=lookup._lub_from_dict(header["lubricant"]))
        ev = lookup.FilmEvaluator(table, hdr)
        print("wrote", build.save_table(table, header))
        seed = 1 if a.seed is None else a.seed
        header["measured error"] = check.measure_error(ev, a.count, seed=seed)
        header["measured error, in words"] = check.error_statement(header["measured error"])
        print(json.dumps(header["measured error"], indent=1))
        print("wrote", build.save_table(table, header))
        return
    case = load_case() if a.case is None else load_case(a.case)
    ev = lookup.film_evaluator(case.lubricant, case.train.cam_tappet.e_prime)
    check.check(
        ev,
        a.points,
        case=case,
        count=a.count,
        seed=7 if a.seed is None else a.seed,
        speeds_rpm=a.speeds,
        force=a.force,
        workers=a.workers,
        reference_nodes=a.reference_nodes,
    )


if __name__ == "__main__":
    main()
