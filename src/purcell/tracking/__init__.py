"""Motion-capture experiments: a tracker's take -> the swimmer's pose -> per-period net motion beside
the simulation (the paper's Section VII; docs/tracking.md).

The data flow: :func:`read_info` reads a take's header (an OptiTrack Motive CSV export, format 1.21 to
1.24+, or a plain CSV), :func:`read_columns` streams the columns asked for; :func:`pose_from_markers`
(two joint markers) or :func:`yaw_from_rotation` (a rigid body) give the pose of the middle link in the
floor plane; :func:`clean` puts it on every frame, fills short gaps and smooths; :func:`per_period`
composes ``A(q_{k-1})^-1 A(q_k)``. :func:`track` does it all, :func:`compare` sets it beside
:func:`purcell.net_motion`. :func:`synthetic_take` and :func:`write_motive` make a take of a
simulated swimmer, to test the pipeline against a known answer.
"""

from ._clean import Cleaned, Gap, clean
from ._motive import marker, plain_columns, read_columns, read_info, rigid_body, summary
from ._periods import Period, PeriodMotion, per_period
from ._planar import PLANES, planar, pose_from_markers, shape_from_markers, yaw_from_rotation
from ._synth import Synthetic, synthetic_take, write_motive
from ._take import Column, Samples, TakeInfo
from ._track import Comparison, Source, Track, compare, track

__all__ = [
    "PLANES",
    "Cleaned",
    "Column",
    "Comparison",
    "Gap",
    "Period",
    "PeriodMotion",
    "Samples",
    "Source",
    "Synthetic",
    "TakeInfo",
    "Track",
    "clean",
    "compare",
    "marker",
    "per_period",
    "plain_columns",
    "planar",
    "pose_from_markers",
    "read_columns",
    "read_info",
    "rigid_body",
    "shape_from_markers",
    "summary",
    "synthetic_take",
    "track",
    "write_motive",
    "yaw_from_rotation",
]
