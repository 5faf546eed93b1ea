"""The data that crosses the boundary between the checker and the student's process.

Out: only *inputs* (:func:`encode_inputs`), as JSON with tagged values

``{"__array__": nested list}``        a real numpy array (NaN/±inf as JSON ``NaN``/``Infinity``)
``{"__complex__": [re, im]}``         a complex number or array
``{"__params__": {"B1": ..., "b": ..., "m": ...}}``  a linear-wear DriveParams
``{"__rng__": seed}``                 a fresh ``numpy.random.default_rng(seed)``

Back: the student's values, already plain data (the child converts them,
:func:`fdlab.checker.harness.to_plain`). :func:`parse_results` reads that text with a
size limit, rejects anything malformed, and :func:`decode_value` turns tagged arrays back
into numpy arrays. Nothing of the student's objects is ever unpickled or called here.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

__all__ = [
    "encode_inputs",
    "params_token",
    "rng_token",
    "parse_results",
    "decode_value",
    "MalformedResults",
]


class MalformedResults(ValueError):
    """The text sent back by the student's process is not a results document."""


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


def encode_inputs(value: Any) -> Any:
    """Inputs (numbers, arrays, tuples, dicts and tokens) as JSON-able data."""
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    if isinstance(value, (complex, np.complexfloating)):
        return {"__complex__": [float(value.real), float(value.imag)]}
    if isinstance(value, np.ndarray):
        if np.iscomplexobj(value):
            return {"__complex__": [value.real.tolist(), value.imag.tolist()]}
        return {"__array__": value.astype(float).tolist()}
    if isinstance(value, (list, tuple)):
        return [encode_inputs(v) for v in value]
    if isinstance(value, dict):
        return {str(k): encode_inputs(v) for k, v in value.items()}
    raise TypeError(f"an input of type {type(value).__name__} cannot be sent")


def _check_entry(entry: Any) -> dict[str, Any]:
    if not isinstance(entry, dict) or not isinstance(entry.get("key"), str):
        raise MalformedResults("a result without a key")
    ok = entry.get("ok")
    if ok is True:
        if "value" not in entry:
            raise MalformedResults("a result without a value")
        return {"key": entry["key"], "ok": True, "value": entry["value"]}
    return {"key": entry["key"], "ok": False, "error": str(entry.get("error", "failed"))[:300]}


def parse_results(data: bytes, limit: int) -> dict[str, Any]:
    """The results document: ``{"fatal": reason}`` or ``{"results": [entry, ...]}``.

    Raises :class:`MalformedResults` (one-line message) for anything else: empty, larger
    than ``limit`` bytes, not JSON, nested too deeply, or of the wrong shape.
    """
    if not data:
        raise MalformedResults("no results")
    if len(data) > limit:
        raise MalformedResults("returned results too large to check")
    try:
        doc = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError):
        raise MalformedResults("returned unreadable results") from None
    if not isinstance(doc, dict):
        raise MalformedResults("returned malformed results")
    if "fatal" in doc:
        return {"fatal": " ".join(str(doc["fatal"]).split())[:300]}
    entries = doc.get("results")
    if not isinstance(entries, list):
        raise MalformedResults("returned malformed results")
    return {"results": [_check_entry(e) for e in entries]}


def decode_value(data: Any) -> Any:
    """A plain value from the child, with tagged arrays as numpy arrays.

    Raises ValueError/TypeError for a tag whose content is not numeric (the check that
    reads it turns that into a fail).
    """
    if isinstance(data, list):
        return [decode_value(v) for v in data]
    if isinstance(data, dict):
        if len(data) == 1 and "__array__" in data:
            return np.asarray(data["__array__"], dtype=float)
        if len(data) == 1 and "__complex__" in data:
            re, im = data["__complex__"]
            if isinstance(re, (int, float)) and isinstance(im, (int, float)):
                return complex(re, im)
            return np.asarray(re, dtype=float) + 1j * np.asarray(im, dtype=float)
        return {k: decode_value(v) for k, v in data.items()}
    return data
