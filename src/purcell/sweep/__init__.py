"""Parameter sweeps: one gait over a grid of amplitudes, link-length ratios and drag models, written to
a CSV file as chunks finish, resumable after any interruption, run locally or on a Dask cluster.

- :class:`SweepSpec` (with :class:`Range`, :class:`Ratios`): the grid, its fixed order (drag outermost,
  then ``l1/l0``, ``l2/l0``, amplitude innermost) and its chunks;
- :func:`run_sweep`: compute the rows missing from a file, with an executor (:class:`LocalExecutor`,
  :class:`DaskExecutor`);
- the file's columns are :data:`COLUMNS` (docs/records.md, "Sweep files").

Examples
--------
>>> import math
>>> from purcell import PAPER, gait_preset
>>> from purcell.sweep import Range, Ratios, SweepSpec
>>> spec = SweepSpec(PAPER, gait_preset(1, 1.0), Range(math.radians(5), math.radians(90), 18),
...                  Ratios.parse("0.5:1.5:11x1"), drag=("uniform", "slender"))
>>> spec.points, spec.chunks
(396, 22)
"""

from ._executors import ChunkResult, DaskExecutor, LocalExecutor, compute_chunk
from ._grid import COLUMNS, MAX_CHUNK, MAX_COUNT, MAX_POINTS, ChunkTask, Range, Ratios, SweepSpec
from ._run import SweepResult, run_sweep
from ._store import SweepStore, sidecar_path

__all__ = [
    "COLUMNS",
    "MAX_CHUNK",
    "MAX_COUNT",
    "MAX_POINTS",
    "ChunkResult",
    "ChunkTask",
    "DaskExecutor",
    "LocalExecutor",
    "Range",
    "Ratios",
    "SweepResult",
    "SweepSpec",
    "SweepStore",
    "compute_chunk",
    "run_sweep",
    "sidecar_path",
]
