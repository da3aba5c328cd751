"""The package itself: light to import, data found beside it."""

import os
import subprocess
import sys

from vtlib._paths import DATA_DIR


def test_import_vtlib_does_not_import_sympy():
    # a fresh interpreter, so that other tests' imports do not mask the answer
    code = "import sys, vtlib, vtlib.elements; print('sympy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False", "import vtlib never imports sympy"


def test_data_folder_is_beside_the_package():
    assert DATA_DIR.is_dir(), f"data/ beside the package: {DATA_DIR}"


def test_command_line_runs_one_blas_thread_unless_told_otherwise():
    """``python -m vtlib`` sets one BLAS thread per process before numpy loads (its parallelism
    is by processes), and keeps a value the caller set."""
    code = (
        "import os, sys; from vtlib.__main__ import main; main(['--help']); "
        "print('numpy' in sys.modules, os.environ['OPENBLAS_NUM_THREADS'])"
    )
    env = {k: v for k, v in os.environ.items() if not k.endswith("_NUM_THREADS")}
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    ).stdout.split()
    assert out[-2:] == ["False", "1"], "unset: one thread, set before numpy loads"
    out = subprocess.run(
        [sys.executable, "-c", code],
        env={**env, "OPENBLAS_NUM_THREADS": "3"},
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    assert out[-1] == "3", "a caller's value is kept"
