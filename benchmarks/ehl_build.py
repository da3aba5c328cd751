"""Evaluator table build time for the default case's oil and E' (data/).

Target: a different oil or E' rebuilds the table within 2 minutes on two idle cores.

Run from the repository root: ``python benchmarks/ehl_build.py`` (about three minutes). Prints:

1. the whole build, as ``python -m vtlib.ehl.evaluator build`` runs it (two processes, nothing
   written): wall and CPU seconds, and the largest change of each field against the committed
   table;
2. a same-process ratio on eight lines of the table, one after another in this process: the
   solver as it is (the Newton matrix's free block written in one pass by the compiled
   ``vtlib.ehl.solver._assemble_block``), against the same solver with that block assembled
   by whole-array numpy operations (four row-scaled products and sums over the block, then
   the band; in single precision from a single-precision copy of the kernel, made once per
   kernel).

The build's time depends on the machine's load: run it on an idle machine.
"""

import os

# one BLAS thread per process (see benchmarks/ehl.py); must be set before numpy loads
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time  # noqa: E402

import numpy as np  # noqa: E402

import vtlib  # noqa: E402
from vtlib.ehl import solver as S  # noqa: E402
from vtlib.ehl.evaluator import build as E  # noqa: E402

TARGET_S = 120.0
"""The whole build's target [s of wall time], on two idle cores."""

# (U node, SRR node) of the eight lines: low and high speed, sliding from none to the most
LINES = [(0, 0), (3, 1), (6, 4), (8, 6), (11, 2), (12, 5), (4, 8), (9, 3)]


_SINGLE = {}  # id of a kernel -> (the kernel, its single-precision copy)


def _whole_array_block(G, bm1, b0, bp1, bm2, dl, lo, up, lo2, a, b, out):
    """The free block by whole-array operations in ``out``'s precision (the baseline)."""
    c = slice(a, b + 1)
    Gb = G
    if out.dtype != G.dtype:
        kept = _SINGLE.get(id(G))
        if kept is None or kept[0] is not G:
            if len(_SINGLE) >= 8:  # a few kernels at a time: a fine grid, its partner, ...
                del _SINGLE[next(iter(_SINGLE))]
            kept = _SINGLE[id(G)] = (G, G.astype(out.dtype))
        Gb = kept[1]
    cf = [v.astype(out.dtype) for v in (bm1, b0, bp1, bm2)]
    np.multiply(cf[0][c, None], Gb[a : b + 1, c], out=out)
    out += cf[1][c, None] * Gb[a + 1 : b + 2, c]
    out += cf[2][c, None] * Gb[a + 2 : b + 3, c]
    r0 = max(a, 1)
    out[r0 - a :] += cf[3][r0 : b + 1, None] * Gb[r0 - 1 : b, c]
    k = np.arange(b - a + 1)
    out[k, k] += dl[c]
    out[k[1:], k[1:] - 1] += lo[a + 1 : b + 1]
    out[k[:-1], k[:-1] + 1] += up[a:b]
    out[k[2:], k[2:] - 2] += lo2[a + 2 : b + 1]


def _lines_cpu(lub, ep):
    Ms = E.m_nodes({"M": list(E.M_RANGE), "M refine": list(E.M_REFINE), "M drop": E.M_DROP})
    Us = E.axis_nodes({"U": list(E.U_RANGE), "U refine": list(E.U_REFINE)}, "U")
    ax = {
        "SRR": list(E.SRR_RANGE),
        "sliding number U SRR max": E.U_SLIDE_MAX,
        "SRR cluster": E.SRR_CLUSTER,
    }
    cpu = 0.0
    for j, k in LINES:
        srr = E.srr_nodes(Us[j], ax)[k]
        cpu += E._build_line((Ms, Us[j], srr, lub, ep, "auto", np.ones(Ms.size, bool)))[3]
    return cpu


def main():
    case = vtlib.load_case()
    lub, ep = case.lubricant, case.train.cam_tappet.e_prime
    print(
        "Evaluator table build (OPENBLAS_NUM_THREADS =", os.environ.get("OPENBLAS_NUM_THREADS"), ")"
    )
    t = time.perf_counter()
    table, header = E.build_table(lub, ep, workers=2)
    wall = time.perf_counter() - t
    print(
        f"  whole build: {wall:.1f} s wall on 2 processes, {header['build_cpu_seconds']:.1f} CPU s "
        f"of solves ({header['lines (U, SRR)']} lines); cells per grid "
        f"{header['cells per grid size (nodes: cells)']}"
    )
    print(f"  target within {TARGET_S:g} s: {'met' if wall <= TARGET_S else 'MISSED'} (wall)")
    committed = np.load(E.data_path(E.TABLE_FILE), allow_pickle=False)["table"]
    diffs = ", ".join(
        f"{name} {np.nanmax(np.abs(table[f] - committed[f])):.1e}"
        for f, name in enumerate(E.FIELDS)
    )
    print(f"  largest change against the committed table: {diffs}")

    _lines_cpu(lub, ep)  # the kernel compiled (or loaded from its cache) before the timing
    kernel = S._assemble_block
    fast, base = [], []
    try:
        for _ in range(3):  # interleaved, so that a change of the machine's load hits both
            S._assemble_block = kernel
            fast.append(_lines_cpu(lub, ep))
            S._assemble_block = _whole_array_block
            base.append(_lines_cpu(lub, ep))
    finally:
        S._assemble_block = kernel
    fast, base = min(fast), min(base)
    print(
        f"  {len(LINES)} table lines in this process (best of three): {fast:.2f} CPU s with the "
        f"one-pass block assembly, {base:.2f} CPU s with whole-array assembly: ratio "
        f"{fast / base:.2f}"
    )


if __name__ == "__main__":
    main()
