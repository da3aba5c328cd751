"""Numbers and tables for people: engineering units and a few significant digits.

vtlib computes in SI and names its columns with their units (``K_d [N/m]``); these helpers
turn such a column or a table of named quantities into MN/m, MPa or GPa, mm, µm or nm, ms and
r/min, rounded to a stated number of significant digits, for printing and display only;
and warnings shown as one plain line each (:func:`plain_warnings`).
"""

from __future__ import annotations

import re
import warnings

import numpy as np
import pandas as pd

# SI unit -> candidate display units (name, factor from SI), largest first; the first in which
# the typical (median) magnitude is at least 1 is taken
_DISPLAY = {
    "Pa": (("GPa", 1e-9), ("MPa", 1e-6), ("kPa", 1e-3), ("Pa", 1.0)),
    "N/m": (("MN/m", 1e-6),),
    "m": (("mm", 1e3), ("µm", 1e6), ("nm", 1e9)),
    "m/N": (("nm/N", 1e9),),
    "s": (("s", 1.0), ("ms", 1e3), ("µs", 1e6)),
    "rpm": (("r/min", 1.0),),
}
_UNIT = re.compile(r"^(?P<stem>.*)\[(?P<unit>[^\]]+)\](?P<tail>[^\[]*)$")


def number(value, digits=3) -> str:
    """``value`` with ``digits`` significant digits, positional where that stays short
    (0.000123 to 999 999), else in e-notation: 59300000.0 -> '5.93e+07', 41312.3 -> '41300'."""
    x = float(value)
    if not np.isfinite(x) or x == 0.0:
        return f"{x:g}"
    if 1e-4 <= abs(x) < 1e6:
        return np.format_float_positional(
            x, precision=digits, unique=False, fractional=False, trim="-"
        )
    return f"{x:.{digits - 1}e}"


def round_significant(value, digits=3):
    """A float rounded to ``digits`` significant digits (checked notebook outputs use 3, so
    that a solver change within its accuracy does not change them)."""
    x = float(value)
    return float(f"{x:.{digits}g}") if np.isfinite(x) else x


def _display_unit(name, magnitude):
    """(new name, factor) for a quantity named with its SI unit, or (name, 1.0)."""
    m = _UNIT.match(str(name))
    if m is None or m["unit"] not in _DISPLAY:
        return str(name), 1.0
    choices = _DISPLAY[m["unit"]]
    unit, factor = choices[-1]
    for unit_i, factor_i in choices:
        if magnitude * factor_i >= 1.0:
            unit, factor = unit_i, factor_i
            break
    return f"{m['stem']}[{unit}]{m['tail']}", factor


def _is_number(v):
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(
        v, (bool, np.bool_)
    )


def engineering(data, digits=4):
    """A copy of ``data`` in engineering units, rounded to ``digits`` significant digits.

    Parameters
    ----------
    data : DataFrame, Series or dict
        A DataFrame converts column by column (by the unit in each column's name); a Series
        or dict of named scalars (``"peak pushrod stress [Pa]": 5.93e7``) converts entry by
        entry. Entries that are not numbers (flags, labels) pass through unchanged.
    digits : int
        Significant digits kept.

    Returns
    -------
    The same kind of object, with renamed columns or keys (``[Pa]`` -> ``[MPa]`` ...).
    """
    if isinstance(data, pd.DataFrame):
        out = {}
        for col in data.columns:
            values = data[col]
            if pd.api.types.is_integer_dtype(values) or pd.api.types.is_bool_dtype(values):
                out[str(col)] = values  # counts and flags are exact
            elif pd.api.types.is_numeric_dtype(values):
                finite = np.abs(values.to_numpy(dtype=float))
                finite = finite[np.isfinite(finite) & (finite > 0)]
                magnitude = float(np.median(finite)) if finite.size else 0.0
                name, factor = _display_unit(col, magnitude)
                out[name] = (values * factor).map(lambda v: round_significant(v, digits))
            else:
                out[str(col)] = values
        frame = pd.DataFrame(out, index=data.index)
        names = [None if n is None else _display_unit(n, 1.0)[0] for n in frame.index.names]
        frame.index = frame.index.set_names(names)
        return frame
    items = dict(data)
    converted = {}
    for key, v in items.items():
        if _is_number(v):
            name, factor = _display_unit(key, abs(float(v)))
            converted[name] = round_significant(float(v) * factor, digits)
        else:
            converted[key] = v
    if isinstance(data, pd.Series):
        return pd.Series(converted, name=data.name, dtype=object)
    return converted


def styled(frame, digits=3, caption=None):
    """A pandas Styler of ``frame`` in engineering units: numbers with ``digits`` significant
    digits, integers (counts) in full, missing values as a dash, the index hidden where it is
    a plain range, for a compact notebook table."""
    table = engineering(frame, digits=digits)

    def shown(v):
        if not _is_number(v):
            return str(v)
        if isinstance(v, int | np.integer):
            return str(v)
        return "–" if np.isnan(v) else number(v, digits)

    styler = table.style.format(shown)
    if isinstance(table.index, pd.RangeIndex):
        styler = styler.hide(axis="index")
    if caption:
        styler = styler.set_caption(caption)
    return styler.set_table_styles(
        [{"selector": "th, td", "props": [("padding", "2px 8px"), ("text-align", "right")]}]
    )


def _one_line(message, category, *args, **kwargs):
    return f"{category.__name__}: {message}\n"


def plain_warnings():
    """Show every warning as one line, ``Category: message``, without the file path and
    source line Python adds (which in a notebook name a temporary kernel file): the notebooks'
    setting. Sets ``warnings.formatwarning`` for the session."""
    warnings.formatwarning = _one_line
