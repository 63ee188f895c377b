"""The package's version, in one place: the face and every provenance record read it."""

__all__ = ["__version__"]

__version__ = "0.1.0"
