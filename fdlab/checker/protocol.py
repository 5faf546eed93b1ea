"""The JSON protocol between the checker (parent) and the student process (child).

Only *inputs* go to the child and only the student's *computed values* come back; the
references stay in the parent. Values that JSON cannot carry are tagged objects:

``{"__array__": nested list}``
    a real numpy array (NaN and ±inf are written as JSON ``NaN``/``Infinity``);
``{"__complex__": [re, im]}``
    a complex number or array (``re`` and ``im`` nested lists of equal shape);
``{"__params__": {"B1": ..., "m": ..., "b": ...}}``
    a :class:`fdlab.params.DriveParams` with the linear wear law (child side only);
``{"__rng__": seed}``
    a fresh ``numpy.random.default_rng(seed)`` (child side only).

This module imports only the standard library and numpy (the child imports it before
the student's module, so it must stay light).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["encode", "decode", "params_token", "rng_token", "UnencodableError"]


class UnencodableError(TypeError):
    """A value that the protocol cannot carry (e.g. an arbitrary object)."""


def params_token(params: Any) -> dict[str, Any]:
    """Tag a linear-wear :class:`~fdlab.params.DriveParams` for the child."""
    from ..params import DRIVE_FIELDS, LinearWear

    if not isinstance(params.wear, LinearWear):
        raise ValueError("exercises use the linear wear law (eq. 15) only")
    values = {name: float(getattr(params, name)) for name in DRIVE_FIELDS}
    values.update(b=float(params.wear.b), m=float(params.wear.m))
    return {"__params__": values}


def rng_token(seed: int) -> dict[str, int]:
    """Tag a seed that the child turns into ``numpy.random.default_rng(seed)``."""
    return {"__rng__": int(seed)}


def encode(value: Any, _depth: int = 0) -> Any:
    """Turn a value into JSON-able data (numpy arrays, complex numbers, tuples, dicts)."""
    if _depth > 20:
        raise UnencodableError("the value is nested too deeply")
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, (int, np.integer)) and not isinstance(value, np.bool_):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    if isinstance(value, (complex, np.complexfloating)):
        return {"__complex__": [float(value.real), float(value.imag)]}
    if isinstance(value, np.ndarray):
        if value.size > 1_000_000:
            raise UnencodableError(f"an array of {value.size} elements is too large to check")
        if np.iscomplexobj(value):
            return {"__complex__": [value.real.tolist(), value.imag.tolist()]}
        if value.dtype.kind in "biuf":
            return {"__array__": value.astype(float).tolist()}
        raise UnencodableError(f"an array of dtype {value.dtype} cannot be checked")
    if isinstance(value, (list, tuple)):
        return [encode(v, _depth + 1) for v in value]
    if isinstance(value, dict):
        if not all(isinstance(k, str) for k in value):
            raise UnencodableError("dict keys must be strings")
        return {k: encode(v, _depth + 1) for k, v in value.items()}
    if hasattr(value, "__dict__") and hasattr(value, "__dataclass_fields__"):
        from ..params import DriveParams

        if isinstance(value, DriveParams):
            return params_token(value)
    raise UnencodableError(f"a value of type {type(value).__name__} cannot be checked")


def decode(data: Any) -> Any:
    """Inverse of :func:`encode` (parameters and seeds become fdlab objects)."""
    if isinstance(data, list):
        return [decode(v) for v in data]
    if isinstance(data, dict):
        if "__array__" in data and len(data) == 1:
            return np.asarray(data["__array__"], dtype=float)
        if "__complex__" in data and len(data) == 1:
            re, im = data["__complex__"]
            if isinstance(re, (int, float)):
                return complex(re, im)
            return np.asarray(re, dtype=float) + 1j * np.asarray(im, dtype=float)
        if "__params__" in data and len(data) == 1:
            from ..params import DRIVE_FIELDS, DriveParams, LinearWear

            v = data["__params__"]
            return DriveParams(
                **{k: v[k] for k in DRIVE_FIELDS}, wear=LinearWear(b=v["b"], m=v["m"])
            )
        if "__rng__" in data and len(data) == 1:
            return np.random.default_rng(int(data["__rng__"]))
        return {k: decode(v) for k, v in data.items()}
    if isinstance(data, float) and math.isnan(data):
        return data
    return data
