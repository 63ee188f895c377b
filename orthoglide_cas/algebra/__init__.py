"""Exact and certified algebra: elimination over its engines, the cache, balls and
Krawczyk's test, factoring and branch boxes. It imports only :mod:`orthoglide_cas.base`."""
