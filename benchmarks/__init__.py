"""Benchmarks of purcell: ``python -m benchmarks`` (see :mod:`benchmarks.run`)."""
