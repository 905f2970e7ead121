"""Human-likeness report: how closely a dataset's motion resembles real human motion.

1. **Joint-curve correlation** (the study's Figure 6). Each movement's joint curve is time-normalised to
   ``n_points`` samples (onset = 0 %, offset = 100 %). For every real subject, the mean of its curves of a
   (task, joint) is correlated (Pearson r) with the average of the *other* subjects' means (leave that subject
   out); for the synthetic data, the mean synthetic curve is correlated with the average of all real subjects.
   Goal (issue 4): for each elbow joint and task, the synthetic r is at least the median real subject's r.
2. **Kinematic signatures** per movement: fingertip speed profile (bell-shaped), SPARC (Balasubramanian et al.
   2015), path straightness (path length / chord), duration and peak speed, each next to a minimum-jerk movement
   (Flash and Hogan 1985) of the same duration and distance.

Where the movements come from:
- real (``ue-adl``): a trial is one movement (trimmed onset to offset by the database). The speed profile, SPARC,
  duration and peak speed use the database's ``finger_speed`` ("Finger Velocity") column, x 0.1 to m/s (mm per
  frame; forward kinematics of the angles gives 0.06-0.11 m/s per unit across the conventions tried). The
  fingertip itself is not given. Forward kinematics of the angles (``real_fk=True``: angles converted from
  ``ue-adl-v1`` to the simulator's convention, :func:`motionsets.conventions.fingertip_position`, the subject's
  measured upper-arm and forearm lengths, a hand of 0.108 x height) is available but off by default: under
  the estimated convention its speed correlates with the measured finger speed only at r = 0.77 and its
  paths are curved (median straightness 1.5), so it does not locate the fingertip well enough to judge
  straightness. Real straightness is therefore not reported by default; the minimum-jerk reference uses the
  real movements' median duration and path length (the integral of the finger speed).
- synthetic: each ``phase == 1`` (out) run is a movement when a ``phase`` channel exists, else the whole
  episode; speed from ``fingertip_pos_m``. Synthetic angles are converted to the real dataset's convention
  before correlating. The task of a synthetic episode is its ``task`` when the real data has it, else
  ``extra["ue_adl_task"]``, else ``task_map[target_id]`` (default: :data:`DEFAULT_TASK_MAP` when the dataset's
  ``variation["layout"]`` is ``"ue-adl"``, none otherwise); episodes of no real task are left out.

``humanlike_report(real, synthetic, out_dir)`` writes ``humanlike.json`` and PNG figures into ``out_dir``;
``python -m motionsets.humanlike --real ue-adl --synthetic <id>`` does the same from the command line.

Modules: :mod:`.segmentation` (datasets -> movements), :mod:`.curves` (time normalisation, correlation),
:mod:`.report` (correlations, signatures, ``humanlike.json``), :mod:`.models` (what that file holds),
:mod:`.figures` (the PNGs), :mod:`.cli` (the command).
"""

from motionsets.humanlike.cli import HumanlikeConfig, main, run
from motionsets.humanlike.curves import pearson, time_normalise
from motionsets.humanlike.models import HumanlikeReport, JointCorrelation, KinematicSignature
from motionsets.humanlike.report import ELBOW_JOINTS, NoMovementsError, humanlike_report
from motionsets.humanlike.segmentation import (
    DEFAULT_JOINTS,
    DEFAULT_TASK_MAP,
    DEFAULT_TASKS,
    FINGER_SPEED_TO_M_S,
    Movement,
    movements,
)

__all__ = [
    "DEFAULT_JOINTS",
    "DEFAULT_TASKS",
    "DEFAULT_TASK_MAP",
    "ELBOW_JOINTS",
    "FINGER_SPEED_TO_M_S",
    "HumanlikeConfig",
    "HumanlikeReport",
    "JointCorrelation",
    "KinematicSignature",
    "Movement",
    "NoMovementsError",
    "humanlike_report",
    "main",
    "movements",
    "pearson",
    "run",
    "time_normalise",
]
