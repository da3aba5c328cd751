"""A case: the train, the cam lift and the oil, loaded together from one folder (docs/model.md).

The three files are ``valvetrain.json`` (the train with the cam–tappet geometry),
``cam_profile.csv`` (tappet lift against cam angle) and ``lubricant.json`` (the oil).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from vtlib._paths import DATA_DIR

CASE_FILES = ("valvetrain.json", "cam_profile.csv", "lubricant.json")


@dataclass(frozen=True, eq=False)
class Case:
    """Everything a simulation needs.

    Attributes
    ----------
    train : vtlib.model.ValveTrain
    cam : vtlib.cam.CamProfile
    lubricant : vtlib.ehl.Lubricant
    path : Path  the folder the case came from
    """

    train: object
    cam: object
    lubricant: object
    path: Path


def load_case(path=None) -> Case:
    """Load the case in a folder (default: the packaged ``data/``).

    Parameters
    ----------
    path : str or Path, optional
        A folder holding ``valvetrain.json``, ``cam_profile.csv`` and ``lubricant.json``.

    Returns
    -------
    Case

    Raises
    ------
    ValueError
        if the folder or one of its files is missing, or a file's values are invalid (the
        message names the file and the value).
    """
    from vtlib import _validate
    from vtlib.cam import load_cam_profile
    from vtlib.ehl import load_lubricant
    from vtlib.train_file import load_valvetrain

    folder = DATA_DIR if path is None else _validate.path("path", path)
    if not folder.is_dir():
        raise ValueError(f"case path must be an existing folder, got {str(folder)!r}")
    missing = [name for name in CASE_FILES if not (folder / name).is_file()]
    if missing:
        raise ValueError(
            f"case folder {str(folder)!r} must hold {list(CASE_FILES)}; missing {missing}"
        )
    case = Case(
        train=load_valvetrain(folder / "valvetrain.json"),
        cam=load_cam_profile(folder / "cam_profile.csv"),
        lubricant=load_lubricant(folder / "lubricant.json"),
        path=folder,
    )
    check_coil_bind(case)
    return case


def check_coil_bind(case):
    """The valve spring must not close to its solid length at the case's largest kinematic
    valve lift (coil bind): a ValueError naming the lengths. Checked on loading a case and
    again by ``dynamics.prepare`` (a case changed in memory)."""
    import math

    import numpy as np

    spring = case.train.spring
    if spring.solid_length is None:
        return
    train = case.train
    s = np.asarray(case.cam.lift(np.linspace(0.0, 2.0 * math.pi, 7201)), float)
    lift = float(train.rocker_ratio * max(s.max() - train.lash_at_tappet, 0.0))
    shortest = spring.installed_length - lift
    if shortest < spring.solid_length:
        raise ValueError(
            f"{train.origin}: valve spring 'solid length [m]' {spring.solid_length!r} m: the "
            f"spring closes beyond it (coil bind): installed length {spring.installed_length:.4g} "
            f"m (its preload of {train.spring_preload:.4g} N already in it) less the largest "
            f"valve lift {lift:.4g} m is {shortest:.4g} m; valid: a solid length below "
            f"{shortest:.4g} m, or less lift"
        )


def as_case(case, name="case") -> Case:
    """``case`` if it is a :class:`Case`, the default case if None, else a ValueError.

    A folder name is refused, not loaded: the message says to call ``vtlib.load_case`` on it.
    """
    if case is None:
        return load_case()
    if not isinstance(case, Case):
        hint = (
            f" (load it with vtlib.load_case({str(case)!r}))"
            if isinstance(case, (str, Path))
            else ""
        )
        raise ValueError(
            f"{name} must be a vtlib.case.Case from vtlib.load_case(folder), or None for the "
            f"default case; got {type(case).__name__} {case!r}{hint}"
        )
    return case
