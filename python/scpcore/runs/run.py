"""The loop every resumable run shares (an SCP run, an object-discovery run, an RL experiment): run.json with the
parameters a resume takes and the setup it must match, the trial log, resume and --force, and the hand-off of work
units to this process or to a cluster executor. A kind of run says what its parameters, units and records are;
this module is the only place that decides what a directory holds and when a result is on disk."""

from __future__ import annotations

import json
import shutil
import time
from contextlib import closing
from dataclasses import asdict
from pathlib import Path
from typing import Any, Callable, ClassVar, Generic, Iterable, Iterator, TypeVar

from ..errors import InvalidArgumentError, ProvenanceError
from .files import TrialLog, prepare_directory, progress_bar, read_trial_log, software_versions, write_json

Parameters = TypeVar("Parameters")
Unit = TypeVar("Unit")
Result = TypeVar("Result")

RUN_FILE = "run.json"


def with_drives_of_before(stored: dict[str, Any]) -> dict[str, Any]:
    """A run's stored parameters, with the drive profile that runs made before the profiles existed (0.13) had:
    "urdf", the robot file's drives."""
    return {"drives": "urdf", **stored}


class ResumableRun(Generic[Parameters]):
    """A run in a directory: its parameters (given, or on resume those stored in run.json), the records of its
    finished units in an append-only log (LOG_NAME; one JSON object with a "trial" number per line), the setup
    pinned at its start. Subclasses check everything they need, then call create(); nothing is written before."""

    LOG_NAME: ClassVar[str]

    def __init__(self, directory: str | Path, parameters: Parameters | None, *, resume: bool, force: bool,
                 from_stored: Callable[[dict[str, Any]], Parameters], executor: Any = None,
                 progress: bool = True) -> None:
        """force: resume even where what the parameters resolve to differs from the run's start (recorded in
        run.json under "overrides"). executor: a scpcore.cluster.RayExecutor to compute the units on a Ray
        cluster (None: in this process)."""
        if force and not resume:
            raise InvalidArgumentError("--force only applies to --resume")
        self.directory = Path(directory)
        self.resume, self.force, self.executor, self.progress = resume, force, executor, progress
        self.parameters: Parameters = self._parameters(parameters, from_stored)

    @property
    def run_file(self) -> Path:
        return self.directory / RUN_FILE

    @property
    def log_path(self) -> Path:
        return self.directory / self.LOG_NAME

    def _parameters(self, given: Parameters | None, from_stored: Callable[[dict[str, Any]], Parameters]) -> Parameters:
        if self.resume:
            if not self.run_file.is_file():
                raise InvalidArgumentError(f"--resume: '{self.directory}' holds no run (no {RUN_FILE})")
            return from_stored(json.loads(self.run_file.read_text())["parameters"])
        if given is None:
            raise InvalidArgumentError("parameters are required for a new run")
        if self.run_file.exists() or self.log_path.exists():
            raise InvalidArgumentError(f"'{self.directory}' already holds a run: use --resume to continue it, or "
                                       "choose another --out")
        return given

    def create(self) -> None:
        """The directory, and for a new run its run.json (parameters and software versions)."""
        existed = self.directory.is_dir()
        before = {entry.name for entry in self.directory.iterdir()} if existed else set()
        prepare_directory(self.directory)
        if not self.resume:
            self._written_into = (existed, before)
            write_json(self.run_file, {"parameters": asdict(self.parameters), "software": software_versions()})

    def run(self) -> Any:
        """Computes the run's units (those not yet on disk) and writes its results; what the kind of run returns.
        A new run that fails or is interrupted before its first unit is on disk leaves nothing behind."""
        try:
            return self._run()
        except BaseException:
            self.discard_if_unstarted()
            raise

    def _run(self) -> Any:
        raise NotImplementedError

    def units_done(self) -> int:
        """Whole lines in the log: the units on disk (read without trimming, safe at any moment)."""
        return self.log_path.read_bytes().count(b"\n") if self.log_path.is_file() else 0

    def discard_if_unstarted(self) -> bool:
        """For a new run none of whose units is on disk: removes what it wrote (its directory too, if it made
        it), so that the same command starts it afresh. True if it did."""
        written = getattr(self, "_written_into", None)
        if written is None or self.units_done() > 0:
            return False
        existed, before = written
        for entry in self.directory.iterdir():
            if entry.name in before:
                continue
            if entry.is_dir() and not entry.is_symlink():
                shutil.rmtree(entry)
            else:
                entry.unlink()
        if not existed and not any(self.directory.iterdir()):
            self.directory.rmdir()
        self._written_into = None
        return True

    def stored(self, key: str) -> Any:
        """A field of run.json (None where absent)."""
        return json.loads(self.run_file.read_text()).get(key)

    def store(self, key: str, value: Any) -> None:
        """Sets a field of run.json, written whole."""
        data = json.loads(self.run_file.read_text())
        data[key] = value
        write_json(self.run_file, data)

    def finished_records(self) -> dict[int, dict[str, Any]]:
        """The logged records by trial number (a line cut short by a kill is dropped)."""
        return read_trial_log(self.log_path)

    def pin(self, setup: dict[str, Any], trials_done: int, model_options: dict[str, Any]) -> None:
        """Stores the resolved setup and every option the run's model was made with (Model.options) at the run's
        start; on resume, refuses any change of the setup, naming the field, unless forced (then each change is
        recorded under "overrides")."""
        self.store("model_options", model_options)
        pinned = self.stored("resolved")
        if pinned is None:
            self.store("resolved", setup)
            return
        changed = [(key, pinned.get(key), value) for key, value in setup.items() if pinned.get(key) != value]
        if not changed:
            return
        if not self.force:
            key, was, now = changed[0]
            more = f" (and {', '.join(k for k, _, _ in changed[1:])})" if len(changed) > 1 else ""
            raise ProvenanceError(f"--resume: {key} was {was!r} when the run started, now {now!r}{more}; the "
                                  "results of one run must come from one setup. Resume on the machine and setup "
                                  "that started it, or add --force to go on and record the change in run.json")
        overrides = self.stored("overrides") or []
        overrides.append({"at": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "trials_done_before": trials_done,
                          "changes": [{"field": key, "was": was, "now": now} for key, was, now in changed]})
        self.store("overrides", overrides)

    def execute(self, *, job: type, setup: dict[str, Any], units: list[Unit],
                local: Callable[[list[Unit]], Iterator[Result]], records_of: Callable[[Result], Iterable[dict[str, Any]]],
                keep: Callable[[dict[str, Any]], None], finished: Iterable[int], total: int, pending: int) -> None:
        """Computes the units, here (local) or on the executor's actors (each builds job(parameters, threads)
        and must resolve to setup), and logs each record of each result once, on disk before keep() sees it.
        total and pending count records (trials) for the progress bar."""
        bar = progress_bar(total, total - pending) if self.progress and pending else None
        results = (self.executor.map_unordered(job, asdict(self.parameters), setup, units) if self.executor
                   else local(units))
        try:
            with TrialLog(self.log_path, finished) as log, closing(results):
                for result in results:
                    for record in records_of(result):
                        if not log.record(record):
                            continue
                        keep(record)
                        if bar:
                            bar.update()
        finally:
            if bar:
                bar.close()

    def executor_description(self, threads: int) -> dict[str, Any]:
        return self.executor.describe() if self.executor else {"kind": "local", "threads": threads}
