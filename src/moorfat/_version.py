"""The package version, in one place (``moorfat.__version__`` and every module that records it)."""

__version__ = "0.1.0"
