"""Work units over Ray actors, with the driver as the only writer: units go out two at a time per actor, results
come back in any order, an actor that dies has its unfinished units sent to another (a replacement is started),
and a unit is handed back once however often it ran."""

from __future__ import annotations

import os
import socket
from collections import deque
from typing import Any, Iterable, Iterator

from .. import __version__
from ..errors import InvalidArgumentError
from .connect import ClusterError, VersionSkewError, _ray, connect, shutdown
from .jobs import JOBS

UNITS_IN_FLIGHT_PER_ACTOR = 2  # one computing, one waiting, so an actor never idles while the driver records
HANDSHAKE_TIMEOUT_S = 600.0    # an actor builds its model, GL contexts and network before it answers


class UnitWorker:
    """One actor: a job of one kind, built once, computing units on request."""

    def __init__(self, kind: str, parameters: dict[str, Any], threads: int) -> None:
        self.job = JOBS[kind](parameters, threads)

    def handshake(self, driver: dict[str, Any]) -> dict[str, Any]:
        """This actor's version and resolved setup against the driver's: the fields that differ (none: ready)."""
        mine = {**self.job.setup, "scpcore_version": __version__}
        differing = {k: [driver.get(k), mine.get(k)] for k in sorted(set(mine) | set(driver))
                     if driver.get(k) != mine.get(k)}
        return {"differing": differing, "pid": os.getpid(), "host": socket.gethostname()}

    def run(self, unit: Any) -> Any:
        return self.job.run(unit)


class RayExecutor:
    """address: as for connect() (None: a local cluster, stopped by close()). actors: how many (default: the
    cluster's CPUs / threads_per_actor); each reserves threads_per_actor CPUs and runs that many engine threads.
    max_replacements: actors started in place of lost ones before a run gives up (default: 2 x actors)."""

    def __init__(self, address: str | None = None, *, actors: int | None = None, threads_per_actor: int = 1,
                 num_cpus: int | None = None, max_replacements: int | None = None) -> None:
        ray = _ray()
        for name, value in (("threads_per_actor", threads_per_actor), ("actors", actors)):
            if value is not None and (not isinstance(value, int) or isinstance(value, bool) or value < 1):
                raise InvalidArgumentError(f"{name}: expected an integer >= 1, got {value!r}")
        self.owns_cluster = address is None and not ray.is_initialized()
        self.cluster = connect(address, num_cpus=num_cpus)
        self.threads = threads_per_actor
        self.actor_count = actors or max(1, self.cluster["cpus"] // threads_per_actor)
        self.max_replacements = 2 * self.actor_count if max_replacements is None else max_replacements
        self.workers: dict[int, dict[str, Any]] = {}  # actor key -> handshake (pid, host) of the live actors
        self.lost_actors = 0
        self.reruns = 0

    def _start(self, kind: str, parameters: dict[str, Any], setup: dict[str, Any], count: int) -> dict[int, Any]:
        ray = _ray()
        remote = ray.remote(num_cpus=self.threads, max_restarts=0)(UnitWorker)
        actors = {}
        for _ in range(count):
            key = len(self.workers) + self.lost_actors + len(actors)
            actors[key] = remote.remote(kind, parameters, self.threads)
        refs = {key: actor.handshake.remote({**setup, "scpcore_version": __version__})
                for key, actor in actors.items()}
        try:
            answers = {key: self._answer(ref) for key, ref in refs.items()}
        except BaseException:
            for actor in actors.values():
                ray.kill(actor)
            raise
        for key, answer in answers.items():
            self.workers[key] = {"pid": answer["pid"], "host": answer["host"]}
        return actors

    @staticmethod
    def _answer(ref: Any) -> dict[str, Any]:
        """An actor's handshake; refuses one that differs from the driver."""
        ray = _ray()
        try:
            answer = ray.get(ref, timeout=HANDSHAKE_TIMEOUT_S)
        except ray.exceptions.GetTimeoutError:
            raise ClusterError(f"an actor did not start within {HANDSHAKE_TIMEOUT_S:g} s") from None
        except ray.exceptions.RayActorError as error:
            raise ClusterError(f"an actor failed to start: {error}") from None
        if answer["differing"]:
            field, (driver, actor) = next(iter(answer["differing"].items()))
            others = list(answer["differing"])[1:]
            raise VersionSkewError(
                f"actor on {answer['host']} (pid {answer['pid']}): {field} is {actor!r}, the driver's {driver!r}; "
                "every unit of a run must come from one version, model and setup"
                + (f" (also differing: {', '.join(others)})" if others else ""))
        return answer

    def map_unordered(self, kind: str, parameters: dict[str, Any], setup: dict[str, Any],
                      units: Iterable[Any]) -> Iterator[Any]:
        """Each unit's result once, in the order they finish. setup: the driver's resolved setup, which every
        actor must resolve to as well."""
        ray = _ray()
        queue = deque(units)
        if not queue:
            return
        actors = self._start(kind, parameters, setup, min(self.actor_count, len(queue)))
        in_flight: dict[Any, tuple[int, Any]] = {}  # result ref -> (actor key, unit)
        busy = dict.fromkeys(actors, 0)             # actor key -> units in flight
        returned: set[Any] = set()

        def feed(key: int) -> None:
            while queue and busy[key] < UNITS_IN_FLIGHT_PER_ACTOR:
                unit = queue.popleft()
                in_flight[actors[key].run.remote(unit)] = (key, unit)
                busy[key] += 1

        try:
            for key in actors:
                feed(key)
            while in_flight:
                refs = list(in_flight)
                ready, waiting = ray.wait(refs, num_returns=1)
                if waiting:  # whatever else has finished meanwhile, in one call
                    ready += ray.wait(waiting, num_returns=len(waiting), timeout=0)[0]
                for ref in ready:
                    if ref not in in_flight:  # dropped with its lost actor in this pass
                        continue
                    key, unit = in_flight.pop(ref)
                    busy[key] -= 1
                    try:
                        result = ray.get(ref)
                    except ray.exceptions.RayActorError:
                        self._lose(key, unit, actors, in_flight, queue)
                        del busy[key]
                        for new_key, actor in self._replace(kind, parameters, setup, actors).items():
                            actors[new_key], busy[new_key] = actor, 0
                        for live in actors:
                            feed(live)
                        continue
                    except ray.exceptions.RayTaskError as error:
                        raise error.as_instanceof_cause() from None  # the unit's own error, as raised
                    feed(key)
                    if unit in returned:
                        continue
                    returned.add(unit)
                    yield result
            if queue:
                raise ClusterError(f"{len(queue)} units left and no actor to run them; the finished ones are "
                                   "recorded, --resume continues")
        finally:
            for actor in actors.values():
                ray.kill(actor)
            self.workers.clear()

    def _lose(self, key: int, unit: Any, actors: dict[int, Any], in_flight: dict[Any, tuple[int, Any]],
              queue: deque) -> None:
        """A dead actor: its units go back to the front of the queue."""
        lost = [unit] + [u for ref, (k, u) in list(in_flight.items()) if k == key]
        for ref in [ref for ref, (k, _) in in_flight.items() if k == key]:
            del in_flight[ref]
        queue.extendleft(reversed(lost))
        self.reruns += len(lost)
        self.lost_actors += 1
        actors.pop(key, None)
        self.workers.pop(key, None)

    def _replace(self, kind: str, parameters: dict[str, Any], setup: dict[str, Any],
                 actors: dict[int, Any]) -> dict[int, Any]:
        if self.lost_actors > self.max_replacements:
            if actors:
                return {}  # go on with the actors left
            raise ClusterError(f"{self.lost_actors} actors lost, more than the {self.max_replacements} "
                               "replacements allowed; the finished units are recorded, --resume continues")
        return self._start(kind, parameters, setup, 1)

    def describe(self) -> dict[str, Any]:
        """For a run's outputs: where its units ran and what was lost on the way."""
        return {"kind": "ray", "address": self.cluster["address"], "actors": self.actor_count,
                "threads_per_actor": self.threads, "lost_actors": self.lost_actors, "reruns": self.reruns}

    def close(self) -> None:
        if self.owns_cluster:
            shutdown()

    def __enter__(self) -> "RayExecutor":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
