"""Runs on a Ray cluster (`.[ray]`): a local cluster on loopback, started here and always stopped."""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Iterator

import pytest

ray = pytest.importorskip("ray")

import scpcore  # noqa: E402
from scpcore.cluster import ClusterError, RayExecutor, VersionSkewError, connect, shutdown  # noqa: E402
from scpcore.sc.run import RunParameters, ScpRun  # noqa: E402

TRIALS = 6
PARAMETERS = RunParameters.of(trials=TRIALS, features="pixel", threads=1)


@pytest.fixture(scope="module")
def cluster():
    """A 2-CPU local cluster for this module, shut down whatever the tests do."""
    info = connect(None, num_cpus=2)
    try:
        yield info
    finally:
        shutdown()


@pytest.fixture(scope="module")
def local_run(tmp_path_factory) -> Path:
    directory = tmp_path_factory.mktemp("local") / "run"
    ScpRun(directory, PARAMETERS, progress=False).run()
    return directory


def trial_log(directory: Path) -> list[int]:
    return [json.loads(line)["trial"] for line in (directory / "experiments.jsonl").read_text().splitlines()]


def results(directory: Path) -> dict:
    """scp.json without its provenance: the software that wrote it and where the trials ran."""
    summary = json.loads((directory / "scp.json").read_text())
    summary.pop("software"), summary.pop("executor")
    return summary


def trials_by_number(directory: Path, log: str = "experiments.jsonl") -> dict[int, str]:
    return {json.loads(line)["trial"]: line for line in (directory / log).read_text().splitlines()}


@pytest.mark.slow  # a local Ray cluster: about 50 s to start, then 40 s
def test_a_run_on_ray_records_what_the_same_run_records_in_one_process(cluster, local_run, tmp_path) -> None:
    with RayExecutor(actors=2) as executor:
        ScpRun(tmp_path / "ray", PARAMETERS, progress=False, executor=executor).run()
    assert results(tmp_path / "ray") == results(local_run)
    assert trials_by_number(tmp_path / "ray") == trials_by_number(local_run)  # byte for byte, in any order


@pytest.mark.slow  # Ray, 35 s
def test_killing_an_actor_mid_run_loses_and_duplicates_no_trial(cluster, local_run, tmp_path) -> None:
    executor = RayExecutor(actors=2)
    killed: list[int] = []

    def kill_one_actor(trial: int) -> None:
        if not killed:
            pid = next(iter(executor.workers.values()))["pid"]
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    ScpRun(tmp_path / "ray", PARAMETERS, progress=False, executor=executor, on_trial=kill_one_actor).run()
    assert killed and executor.lost_actors == 1 and executor.reruns >= 1
    assert sorted(trial_log(tmp_path / "ray")) == list(range(TRIALS))  # each trial once
    assert results(tmp_path / "ray") == results(local_run)


@pytest.mark.slow  # Ray, 50 s
def test_a_run_that_loses_every_actor_stops_with_its_finished_trials_kept(cluster, local_run, tmp_path) -> None:
    executor = RayExecutor(actors=1, max_replacements=0)

    def kill_the_actor(trial: int) -> None:
        for worker in list(executor.workers.values()):
            os.kill(worker["pid"], signal.SIGKILL)

    with pytest.raises(ClusterError, match="no actor to run them"):
        ScpRun(tmp_path / "ray", PARAMETERS, progress=False, executor=executor, on_trial=kill_the_actor).run()
    kept = trial_log(tmp_path / "ray")
    assert 1 <= len(kept) < TRIALS and len(set(kept)) == len(kept)
    ScpRun(tmp_path / "ray", resume=True, progress=False).run()  # the rest, in this process
    assert results(tmp_path / "ray") == results(local_run)


@pytest.mark.slow  # Ray, 55 s
def test_a_driver_killed_mid_run_resumes_on_ray_to_the_same_result(cluster, local_run, tmp_path) -> None:
    out = tmp_path / "run"
    command = [sys.executable, "-m", "scpcore.cli", "run", "--trials", str(TRIALS), "--features", "pixel",
               "--threads", "1", "--out", str(out), "--ray", cluster["address"], "--ray-actors", "1"]
    driver = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline and driver.poll() is None:
            log = out / "experiments.jsonl"
            if log.exists() and len(log.read_text().splitlines()) >= 2:
                break
            time.sleep(0.2)
        assert driver.poll() is None, "the driver finished before it could be killed"
        driver.send_signal(signal.SIGKILL)
    finally:
        driver.wait()
    done = len(trial_log(out))
    assert 2 <= done < TRIALS
    resumed = subprocess.run(command[:-6] + ["--out", str(out), "--resume", "--ray", cluster["address"]],
                             capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    assert sorted(trial_log(out)) == list(range(TRIALS))
    assert results(out) == results(local_run)


@pytest.mark.slow  # needs the Ray cluster
def test_actors_of_another_scpcore_version_are_refused(cluster, tmp_path, monkeypatch) -> None:
    import scpcore.cluster.executor as executor_module

    monkeypatch.setattr(executor_module, "__version__", "0.0.1")  # this driver only; actors import their own
    with RayExecutor(actors=1) as executor:
        with pytest.raises(VersionSkewError, match=r"scpcore_version is '[0-9.]+', the driver's '0.0.1'"):
            ScpRun(tmp_path / "ray", PARAMETERS, progress=False, executor=executor).run()


@pytest.mark.slow  # over a minute here (82 s)
def test_actors_that_load_another_model_are_refused(cluster, tmp_path) -> None:
    scene = tmp_path / "room.json"
    shutil.copy(scpcore.assets.scene_path("apartment"), scene)
    with RayExecutor(actors=1) as executor:
        run = ScpRun(tmp_path / "ray", PARAMETERS.changed(scene=str(scene)), progress=False, executor=executor)
        # the scene file changes after the driver loaded it (the floor repainted): the actors load another model
        data = json.loads(scene.read_text())
        data["elements"][0]["colour"] = [0.2, 0.6, 0.2]
        scene.write_text(json.dumps(data))
        with pytest.raises(VersionSkewError, match="model_fingerprint"):
            run.run()


def test_an_unreachable_address_is_named_within_the_timeout() -> None:
    started = time.monotonic()
    with pytest.raises(ClusterError, match=r"nothing answers at 127\.0\.0\.1:9 within"):
        RayExecutor("127.0.0.1:9")
    assert time.monotonic() - started < 15


@pytest.mark.slow  # Ray, 75 s
def test_object_discovery_on_ray_records_what_it_records_in_one_process(cluster, tmp_path) -> None:
    from scpcore.objects import DiscoveryParameters, DiscoveryRun

    parameters = DiscoveryParameters.of(trials=8, threads=1)
    DiscoveryRun(tmp_path / "local", parameters, progress=False).run()
    with RayExecutor(actors=2) as executor:
        DiscoveryRun(tmp_path / "ray", parameters, progress=False, executor=executor).run()
    assert trials_by_number(tmp_path / "ray", "trials.jsonl") == trials_by_number(tmp_path / "local", "trials.jsonl")
    local, on_ray = (json.loads((tmp_path / d / "objects.json").read_text()) for d in ("local", "ray"))
    for summary in (local, on_ray):
        summary.pop("software"), summary.pop("runtime")
    assert on_ray == local


@pytest.mark.slow
def test_rl_runs_on_ray_record_what_they_record_in_one_process(cluster, quick_rl_experiment, tmp_path) -> None:
    from scpcore.rl.experiment import RlExperiment

    local, parameters, _ = quick_rl_experiment  # the same experiment, run in this process once for the session
    with RayExecutor(actors=2) as executor:
        RlExperiment(tmp_path / "ray", parameters, executor=executor).run()

    def runs(directory: Path) -> dict[int, dict]:
        records = {json.loads(line)["trial"]: json.loads(line)
                   for line in (directory / "runs.jsonl").read_text().splitlines()}
        for record in records.values():
            record.pop("seconds")
        return records

    assert len(runs(tmp_path / "ray")) == 10
    assert runs(tmp_path / "ray") == runs(local)


def test_an_address_that_times_out_is_named_within_the_timeout(monkeypatch) -> None:
    import scpcore.cluster.connection as connection

    def silent(endpoint, timeout):
        time.sleep(timeout)
        raise socket.timeout("timed out")

    monkeypatch.setattr(connection.socket, "create_connection", silent)
    started = time.monotonic()
    with pytest.raises(ClusterError, match=r"nothing answers at 10\.1\.2\.3:6379 within 0\.5 s"):
        connect("10.1.2.3:6379", timeout_s=0.5)
    assert time.monotonic() - started < 5


@contextlib.contextmanager
def listener_answering(answer: bytes | None) -> Iterator[int]:
    """A TCP listener on loopback (its port) whose first connection gets answer once it sends something, or
    nothing at all (None)."""
    server = socket.create_server(("127.0.0.1", 0))
    accepted = []

    def serve() -> None:
        connection, _ = server.accept()
        accepted.append(connection)
        if answer is not None:
            connection.recv(64)
            connection.sendall(answer)

    threading.Thread(target=serve, daemon=True).start()
    try:
        yield server.getsockname()[1]
    finally:
        server.close()
        for connection in accepted:
            connection.close()


@pytest.mark.parametrize("answer", [None, b"HTTP/1.1 400 Bad Request\r\n\r\n"], ids=["silent", "http"])
def test_an_address_that_accepts_but_is_not_ray_is_named_within_the_timeout(answer) -> None:
    """Ray's own connect retries such an address for minutes (over 5 here): the check before it answers."""
    with listener_answering(answer) as port:
        started = time.monotonic()
        expected = "sent no gRPC answer within 1 s" if answer is None else r"answers, but not in gRPC \(HTTP/2\)"
        with pytest.raises(ClusterError, match=rf"127\.0\.0\.1:{port}: .*{expected}"):
            connect(f"127.0.0.1:{port}", timeout_s=1.0)
        assert time.monotonic() - started < 5


@pytest.mark.slow  # needs the Ray cluster
def test_another_address_while_connected_and_too_many_actors_are_refused(cluster) -> None:
    with listener_answering(bytes([0, 0, 0, 4, 0, 0, 0, 0, 0])) as port:  # an HTTP/2 server's first frame: SETTINGS
        with pytest.raises(ClusterError, match="already connected to the cluster at"):
            RayExecutor(f"127.0.0.1:{port}")
    with pytest.raises(scpcore.InvalidArgumentError, match=r"--ray-actors 3 x --ray-threads 1 needs 3 CPUs; .* has 2"):
        RayExecutor(actors=3)


@pytest.mark.slow  # needs the Ray cluster
def test_a_unit_that_fails_raises_its_own_error_on_the_driver(cluster) -> None:
    from dataclasses import asdict

    from scpcore.sc.run import ScpTrials

    setup = ScpTrials(asdict(PARAMETERS), 1).setup
    with RayExecutor(actors=1) as executor:
        with pytest.raises(ValueError):
            list(executor.map_unordered(ScpTrials, asdict(PARAMETERS), setup, [-1]))  # no trial -1


def test_bad_actor_counts_are_named() -> None:
    for name, options in (("actors", {"actors": 0}), ("threads_per_actor", {"threads_per_actor": 0})):
        with pytest.raises(scpcore.InvalidArgumentError, match=rf"{name}: expected an integer >= 1, got 0"):
            RayExecutor("127.0.0.1:9", **options)
