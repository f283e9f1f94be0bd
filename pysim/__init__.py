"""pysim: the artificial fish of Fukumoto et al. (2010), a batched numpy engine.

Pure Python + numpy; the same code runs under CPython and in Pyodide (a browser worker).
See docs/architecture.md for the module map.
"""

__version__ = "0.1.0"
