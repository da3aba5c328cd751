"""``python -m vtlib <command>``: command-line entry of the workbook.

Commands:
  lab [JUPYTERLAB ARGUMENTS ...]
      open the workbook (notebooks/00_index.ipynb) in JupyterLab; --allow-root is added when
      running as root; every other argument goes to JupyterLab (vtlib.lab)
  reproduce [--out DIR] [--quick] [--only NAME ...] [--workers N]
      regenerate every figure of the workbook as PNG with a CSV of its data (vtlib.reproduce)

Both run with one BLAS thread per process unless OPENBLAS_NUM_THREADS (or OMP_/MKL_) is set:
vtlib runs in parallel by processes, and on two cores a threaded LU of the EHL solver's Newton
matrix is several times slower (the direct-solve cycles of reproduce: 236 s against 90 s).
The notebook kernels JupyterLab starts inherit the setting.
"""

import os
import sys

BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def main(argv=None) -> int:
    for variable in BLAS_THREAD_VARIABLES:  # before numpy loads (import vtlib does not load it)
        os.environ.setdefault(variable, "1")
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in {"-h", "--help"}:
        print(__doc__.strip())
        return 0 if argv else 2
    command, rest = argv[0], argv[1:]
    if command == "lab":
        from vtlib.lab import main as lab_main

        return lab_main(rest)
    if command == "reproduce":
        from vtlib.reproduce import main as reproduce_main

        return reproduce_main(rest)
    print(f"unknown command {command!r}\n\n{__doc__.strip()}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
