"""The bottom layer: exceptions, exact numbers, input limits, JSON output, the strict
text parser and the paper's data. It imports nothing else from the package."""

#: The layer's public modules (``from orthoglide_cas.base import *``
#: imports them).
__all__ = ["checks", "exceptions", "jsonio", "limits", "numbers", "paper", "parse", "provenance",
           "version"]
