"""Runs on a Ray cluster (`.[ray]`): the driver keeps the run's one store; actors, each with its own model, engine
threads, GL contexts and distance network, compute its work units."""

from .connection import ClusterError, VersionSkewError, connect, shutdown
from .executor import RayExecutor

__all__ = ["ClusterError", "RayExecutor", "VersionSkewError", "connect", "shutdown"]
