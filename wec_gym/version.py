"""The version of wec-gym, defined here once.

The package metadata reads it from this file (``[tool.setuptools.dynamic]`` in
pyproject.toml, without importing the package) and :data:`wec_gym.__version__` re-exports
it; modules of the package import it from here.
"""

__all__ = ["__version__"]

__version__ = "0.1.0"
