"""Exact and certified algebra: elimination over its engines, the cache, balls and
Krawczyk's test, factoring and branch boxes. It imports only :mod:`orthoglide_cas.base`."""

#: The layer's public modules (``from orthoglide_cas.algebra import *``
#: imports them).
__all__ = ["balls", "branch_boxes", "cache", "elimination", "factor", "krawczyk", "newton",
           "real_solving"]
