"""The one ``rng`` argument (SPEC 7) where runs must be reproducible serial or parallel.

An ``rng`` is an int ≥ 0, a :class:`numpy.random.Generator`, a
:class:`numpy.random.SeedSequence` or None, as :func:`numpy.random.default_rng` takes.
Studies that hand units to workers need a :class:`~numpy.random.SeedSequence` to spawn
from (unit ``i`` is child ``i``, whoever computes it): :func:`seed_sequence` returns the
one behind an ``rng``.
"""

from __future__ import annotations

import numpy as np

from ._errors import InputError

__all__ = ["RNGLike", "seed_sequence", "child"]

RNGLike = int | np.random.Generator | np.random.SeedSequence | None
"""What an ``rng`` argument accepts (normalised with :func:`numpy.random.default_rng`)."""


def seed_sequence(rng: RNGLike) -> np.random.SeedSequence:
    """Return the :class:`numpy.random.SeedSequence` behind an ``rng`` argument.

    An int gives the sequence :func:`numpy.random.default_rng` would use,
    ``SeedSequence(rng)`` (so its ``spawn_key + (i,)`` children are reproducible); a
    seed sequence is returned as is; a generator gives a fresh child of its own sequence
    (two calls, two streams); None, fresh entropy from the operating system.

    Parameters
    ----------
    rng : int, numpy.random.Generator, numpy.random.SeedSequence or None
        The randomness argument.

    Returns
    -------
    numpy.random.SeedSequence
        The seed sequence to spawn from.
    """
    if isinstance(rng, np.random.SeedSequence):
        return rng
    if isinstance(rng, bool) or not (
        rng is None or isinstance(rng, (int, np.integer, np.random.Generator))
    ):
        raise InputError(
            f"rng must be an int >= 0, a numpy Generator or SeedSequence, or None, got {rng!r}"
        )
    if isinstance(rng, (int, np.integer)) and rng < 0:
        raise InputError(f"rng must be an int >= 0 (a seed), got {rng!r}")
    gen = rng.spawn(1)[0] if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    ss = gen.bit_generator.seed_seq
    if not isinstance(ss, np.random.SeedSequence):  # pragma: no cover - numpy's default
        raise InputError(f"rng must be seeded by a SeedSequence, got {type(ss).__name__}")
    return ss


def child(root: np.random.SeedSequence, i: int) -> np.random.SeedSequence:
    """Child ``i`` of ``root``, however many children ``root`` has spawned already.

    ``SeedSequence(root.entropy, spawn_key=root.spawn_key + (i,))``: what
    ``root.spawn(n)[i]`` gives for a fresh ``root``, without mutating it.

    Parameters
    ----------
    root : numpy.random.SeedSequence
        The parent.
    i : int
        Index of the child, ≥ 0.
    """
    return np.random.SeedSequence(root.entropy, spawn_key=(*root.spawn_key, int(i)))
