"""Random seeds for LIGGGHTS, which wants primes above 10000, derived reproducibly."""

from __future__ import annotations

import functools
import hashlib

import numpy as np


@functools.lru_cache(maxsize=1)
def _primes() -> np.ndarray:
    limit = 400_000
    sieve = np.ones(limit, dtype=bool)
    sieve[:2] = False
    for k in range(2, int(limit**0.5) + 1):
        if sieve[k]:
            sieve[k * k :: k] = False
    primes = np.flatnonzero(sieve)
    return primes[primes > 10_000]


def first_primes(count: int) -> list[int]:
    """The ``count`` smallest primes above 10000 (distinct LIGGGHTS seeds)."""
    primes = _primes()
    if count > len(primes):
        raise ValueError(f"first_primes: at most {len(primes)}, asked for {count}")
    return [int(q) for q in primes[:count]]


def prime_seed(*keys: object) -> int:
    """A prime in (10000, 400000) determined by ``keys`` (same keys, same prime)."""
    digest = hashlib.sha256(repr(keys).encode()).digest()
    primes = _primes()
    return int(primes[int.from_bytes(digest[:8], "little") % len(primes)])


def is_prime(n: int) -> bool:
    """Trial division; for checking seeds."""
    if n < 2:
        return False
    return all(n % k for k in range(2, int(n**0.5) + 1))
