"""The SCP-guided RL experiment (scp-bench rl): a learner (SAC, TQC, CrossQ or DroQ) with hindsight experience
replay on all DOFs, the SCP-lowest and -highest, the fastest-gripper and random DOF subsets; the scripted ceiling
controllers and the report. RlParameters holds every setting of a run."""

from __future__ import annotations

from .parameters import RlParameters

__all__ = ["RlParameters"]
