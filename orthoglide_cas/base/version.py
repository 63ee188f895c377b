"""The package's version, in one place: the face and every provenance record read it."""

__version__ = "0.1.0"
