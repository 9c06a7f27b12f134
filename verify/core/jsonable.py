"""Convert evidence (NumPy, SymPy, Fractions, paths, tuples) to plain JSON types."""
from __future__ import annotations

import enum
import math
from fractions import Fraction
from pathlib import Path
from typing import Any


def jsonable(obj: Any) -> Any:
    """A JSON-serializable copy of ``obj``; non-finite floats become strings ("inf", "nan")."""
    if obj is None or isinstance(obj, (bool, str)):
        return obj
    if isinstance(obj, enum.Enum):
        return obj.value
    if isinstance(obj, int):
        return obj
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else str(obj)
    if isinstance(obj, Fraction):
        return str(obj)
    if isinstance(obj, Path):
        return str(obj)
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple, set, frozenset)):
        return [jsonable(v) for v in obj]
    mod = type(obj).__module__
    if mod.startswith("numpy"):
        import numpy as np   # lazily: the value is NumPy's, so NumPy is loaded; the core does not need it otherwise
        if isinstance(obj, np.ndarray):
            return jsonable(obj.tolist())
        if isinstance(obj, np.bool_):
            return bool(obj)
        if isinstance(obj, np.integer):
            return int(obj)
        if isinstance(obj, np.floating):
            return jsonable(float(obj))
    if mod.startswith("sympy"):
        import sympy   # lazily: the value is SymPy's, so SymPy is loaded; the core does not need it otherwise
        if isinstance(obj, sympy.Integer):
            return int(obj)
        if isinstance(obj, sympy.Rational):
            return str(obj)
        if isinstance(obj, sympy.Float):
            return float(obj)
        return str(obj)
    return str(obj)
