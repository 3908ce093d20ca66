"""Work units over Ray actors, with the driver as the only writer: units go out two at a time per actor, results
come back in any order, and an actor that dies has its unfinished units sent to the others while a replacement
starts beside the run (the run never waits on it)."""

from __future__ import annotations

import os
import socket
import time
from collections import deque
from typing import Any, Iterable, Iterator

from .. import __version__
from ..errors import InvalidArgumentError
from .connection import ClusterError, VersionSkewError, _ray, connect, shutdown

UNITS_IN_FLIGHT_PER_ACTOR = 2  # one computing, one waiting, so an actor never idles while the driver records
HANDSHAKE_TIMEOUT_S = 600.0    # an actor builds its model, GL contexts and network before it answers


class UnitWorker:
    """One actor: a run's job (the class its kind of run names, e.g. scpcore.sc.run.ScpTrials: built from the
    run's parameters and a thread count, with a `setup` and a `run(unit)`), built once the actor's version matches
    the driver's, computing units on request. The job class travels by reference (its module and name), so this
    module knows no kind of run."""

    def __init__(self, job: type, parameters: dict[str, Any], threads: int) -> None:
        self.job_type, self.parameters, self.threads = job, parameters, threads
        self.job: Any = None

    def handshake(self, driver: dict[str, Any]) -> dict[str, Any]:
        """This actor's version, then (if it matches) its resolved setup, against the driver's: the fields that
        differ (none: ready)."""
        answer = {"pid": os.getpid(), "host": socket.gethostname()}
        if driver.get("scpcore_version") != __version__:  # before building anything another version may not read
            return {**answer, "differing": {"scpcore_version": [driver.get("scpcore_version"), __version__]}}
        self.job = self.job_type(self.parameters, self.threads)
        mine = {**self.job.setup, "scpcore_version": __version__}
        differing = {k: [driver.get(k), mine.get(k)] for k in sorted(set(mine) | set(driver))
                     if driver.get(k) != mine.get(k)}
        return {**answer, "differing": differing}

    def run(self, unit: Any) -> Any:
        return self.job.run(unit)


def _checked_count(name: str, value: Any) -> None:
    if value is not None and (not isinstance(value, int) or isinstance(value, bool) or value < 1):
        raise InvalidArgumentError(f"{name}: expected an integer >= 1, got {value!r}")


class RayExecutor:
    """address: as for connect() (None: a local cluster, stopped by close()). actors: how many (default: the
    cluster's CPUs / threads_per_actor); each reserves threads_per_actor CPUs and runs that many engine threads.
    max_replacements: actors started in place of lost ones in one run (default: 2 x actors); past it the run goes
    on with the actors left."""

    def __init__(self, address: str | None = None, *, actors: int | None = None, threads_per_actor: int = 1,
                 num_cpus: int | None = None, max_replacements: int | None = None) -> None:
        ray = _ray()
        _checked_count("actors", actors)
        _checked_count("threads_per_actor", threads_per_actor)
        self.owns_cluster = address is None and not ray.is_initialized()
        self.cluster = connect(address, num_cpus=num_cpus)
        self.threads = threads_per_actor
        self.actor_count = actors or max(1, self.cluster["cpus"] // threads_per_actor)
        if self.actor_count * threads_per_actor > self.cluster["cpus"]:
            self.close()
            raise InvalidArgumentError(
                f"--ray-actors {self.actor_count} x --ray-threads {threads_per_actor} needs "
                f"{self.actor_count * threads_per_actor} CPUs; the cluster at {self.cluster['address']} has "
                f"{self.cluster['cpus']}")
        self.max_replacements = 2 * self.actor_count if max_replacements is None else max_replacements
        self.workers: dict[int, dict[str, Any]] = {}  # actor key -> handshake (pid, host) of the live actors
        self.lost_actors = 0  # of the last run
        self.reruns = 0
        self._next_key = 0

    def _launch(self, job: type, parameters: dict[str, Any], setup: dict[str, Any]) -> tuple[int, Any, Any]:
        """A new actor and its handshake reference (answered once it has built its job)."""
        ray = _ray()
        actor = ray.remote(num_cpus=self.threads, max_restarts=0)(UnitWorker).remote(job, parameters, self.threads)
        key, self._next_key = self._next_key, self._next_key + 1
        return key, actor, actor.handshake.remote({**setup, "scpcore_version": __version__})

    def _accept(self, key: int, answer: dict[str, Any]) -> None:
        """Records a ready actor; refuses one that differs from the driver."""
        if answer["differing"]:
            field, (driver, actor) = next(iter(answer["differing"].items()))
            others = list(answer["differing"])[1:]
            raise VersionSkewError(
                f"actor on {answer['host']} (pid {answer['pid']}): {field} is {actor!r}, the driver's {driver!r}; "
                "every unit of a run must come from one version, model and setup"
                + (f" (also differing: {', '.join(others)})" if others else ""))
        self.workers[key] = {"pid": answer["pid"], "host": answer["host"]}

    def map_unordered(self, job: type, parameters: dict[str, Any], setup: dict[str, Any],
                      units: Iterable[Any]) -> Iterator[Any]:
        """Each unit's result, in the order they finish; a unit whose actor was lost is run again elsewhere (the
        caller, the run's only writer, records each unit once). setup: the driver's resolved setup, which every
        actor must resolve to as well. A unit's own error is raised as the unit raised it."""
        ray = _ray()
        queue = deque(units)
        if not queue:
            return
        self.lost_actors = self.reruns = 0
        actors: dict[int, Any] = {}
        starting: dict[Any, tuple[int, Any, float]] = {}  # handshake ref -> (key, actor, deadline)
        in_flight: dict[Any, tuple[int, Any]] = {}        # result ref -> (actor key, unit)
        busy: dict[int, int] = {}                          # actor key -> units in flight

        def feed(key: int) -> None:
            while queue and busy[key] < UNITS_IN_FLIGHT_PER_ACTOR:
                unit = queue.popleft()
                in_flight[actors[key].run.remote(unit)] = (key, unit)
                busy[key] += 1

        def lose(key: int) -> None:
            """A dead (or unreachable) actor: its units go back to the front of the queue, a replacement starts."""
            lost = [(ref, unit) for ref, (k, unit) in in_flight.items() if k == key]
            for ref, _ in lost:
                del in_flight[ref]
            queue.extendleft(reversed([unit for _, unit in lost]))
            self.reruns += len(lost)
            self.lost_actors += 1
            ray.kill(actors.pop(key))
            busy.pop(key)
            self.workers.pop(key, None)
            if self.lost_actors <= self.max_replacements:
                new_key, actor, ref = self._launch(job, parameters, setup)
                starting[ref] = (new_key, actor, time.monotonic() + HANDSHAKE_TIMEOUT_S)

        try:
            # The first actors are awaited: a run whose actors cannot start (or differ) stops before any unit.
            launched = [self._launch(job, parameters, setup) for _ in range(min(self.actor_count, len(queue)))]
            for key, actor, _ in launched:
                actors[key], busy[key] = actor, 0
            for key, _, ref in launched:
                self._accept(key, self._handshake(ref))
            for key in actors:
                feed(key)
            while in_flight or starting:
                if not actors and not starting:
                    break
                timeout = None if in_flight else max(0.0, min(d for _, _, d in starting.values()) - time.monotonic())
                ready, _ = ray.wait(list(in_flight) + list(starting), num_returns=1, timeout=timeout)
                if not ready:  # only replacements left, and none answered in time
                    for key, actor, _ in starting.values():
                        ray.kill(actor)
                    starting.clear()
                    break
                waiting = [r for r in list(in_flight) + list(starting) if r not in ready]
                if waiting:  # whatever else has finished meanwhile, in one call
                    ready += ray.wait(waiting, num_returns=len(waiting), timeout=0)[0]
                for ref in ready:
                    if ref in starting:
                        key, actor, _ = starting.pop(ref)
                        try:
                            self._accept(key, ray.get(ref))
                        except (ray.exceptions.RayError, VersionSkewError):
                            ray.kill(actor)  # a replacement that fails: the run goes on with the others
                            continue
                        actors[key], busy[key] = actor, 0
                        feed(key)
                        continue
                    if ref not in in_flight:  # dropped with its lost actor in this pass
                        continue
                    key, unit = in_flight.pop(ref)
                    busy[key] -= 1
                    try:
                        result = ray.get(ref)
                    except ray.exceptions.RayTaskError as error:
                        cause = getattr(error, "cause", None)
                        if isinstance(cause, Exception):
                            raise cause from None  # the unit's own error, as it raised it
                        raise ClusterError(f"unit {unit!r} failed on its actor: {error}") from None
                    except ray.exceptions.RayError:  # the actor died, its node went, or its result was lost
                        in_flight[ref] = (key, unit)
                        busy[key] += 1
                        lose(key)
                        for live in actors:
                            feed(live)
                        continue
                    feed(key)
                    yield result
            if queue or in_flight:
                raise ClusterError(f"{len(queue) + len(in_flight)} units left and no actor to run them "
                                   f"({self.lost_actors} lost); the finished ones are recorded, --resume continues")
        finally:
            for actor in list(actors.values()) + [a for _, a, _ in starting.values()]:
                ray.kill(actor)
            self.workers.clear()

    @staticmethod
    def _handshake(ref: Any) -> dict[str, Any]:
        ray = _ray()
        try:
            return ray.get(ref, timeout=HANDSHAKE_TIMEOUT_S)
        except ray.exceptions.GetTimeoutError:
            raise ClusterError(f"an actor did not start within {HANDSHAKE_TIMEOUT_S:g} s") from None
        except ray.exceptions.RayActorError as error:
            raise ClusterError(f"an actor failed to start: {error}") from None

    def describe(self) -> dict[str, Any]:
        """For a run's outputs: where its units ran and what was lost on the way (in the last run)."""
        return {"kind": "ray", "address": self.cluster["address"], "actors": self.actor_count,
                "threads_per_actor": self.threads, "lost_actors": self.lost_actors, "reruns": self.reruns}

    def close(self) -> None:
        """Shuts down the Ray cluster if this executor started it (a connected cluster is left running)."""
        if self.owns_cluster:
            shutdown()

    def __enter__(self) -> "RayExecutor":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
