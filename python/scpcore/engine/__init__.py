"""The engine from Python: the cffi binding (declarations read from scpcore.h), Model, World and Renderer, the
batch Pool, the bundled assets and the start-state distributions. Everything above it (SC runs, object discovery,
environments) is built on these calls."""

from __future__ import annotations

from . import assets
from .model import DofInfo, Model
from .options import ACTION_INTERFACES, DRIVE_PROFILES, SCENE_CONTENTS, SamplerOptions, task_names
from .renderer import Renderer
from .world import CONTACT_DTYPE, PhysicsCounters, World
from .pool import BatchResult, Pool, StageTimes
from .starts import START_DISTRIBUTIONS, start_seed

__all__ = ["assets", "ACTION_INTERFACES", "DRIVE_PROFILES", "CONTACT_DTYPE", "SCENE_CONTENTS", "DofInfo", "Model",
           "PhysicsCounters",
           "Renderer", "SamplerOptions", "World", "BatchResult", "Pool", "StageTimes", "START_DISTRIBUTIONS",
           "start_seed", "task_names"]
