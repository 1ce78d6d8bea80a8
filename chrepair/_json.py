"""Turning results into JSON-ready values (numpy scalars and arrays, NaN -> null)."""
import numpy as np


def jsonable(value):
    """Recursively convert dicts, sequences, numpy arrays and scalars to plain JSON types.

    Non-finite floats become ``None`` (JSON has no NaN).

    Example
    -------
    >>> jsonable({"a": np.float32(1.5), "b": np.array([1, 2]), "c": float("nan")})
    {'a': 1.5, 'b': [1, 2], 'c': None}
    """
    if isinstance(value, dict):
        return {k: jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [jsonable(v) for v in value]
    if isinstance(value, (np.floating, float)):
        return float(value) if np.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value
