"""LIGGGHTS random seeds: primes above 10000."""

from ricecal.seeds import first_primes, is_prime, prime_seed


def test_first_primes_are_the_consecutive_primes_after_10000():
    primes = first_primes(5)
    assert primes == [10007, 10009, 10037, 10039, 10061]  # tables of primes
    assert all(is_prime(p) for p in first_primes(300))
    assert not any(is_prime(n) for n in range(10001, 10007))


def test_prime_seed_is_a_prime_that_depends_on_its_keys_only():
    assert prime_seed("stacking", 3) == prime_seed("stacking", 3)
    assert is_prime(prime_seed("stacking", 3)) and prime_seed("stacking", 3) > 10000
