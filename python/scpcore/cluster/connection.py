"""Joining a Ray cluster, or starting one on this machine, with errors that say what was tried."""

from __future__ import annotations

import logging
import socket
from typing import Any

from ..errors import InvalidArgumentError, ScpError

CONNECT_TIMEOUT_S = 10.0  # an address that does not answer within this is reported, not waited on


class ClusterError(ScpError, RuntimeError):
    """No Ray cluster at the given address, Ray not installed, or every actor lost."""

    status_name = "SCP_ERR_CLUSTER"


class VersionSkewError(InvalidArgumentError):
    """An actor whose scpcore version, model or resolved setup differs from the driver's; names the field."""


def _host_and_port(address: str) -> tuple[str, int] | None:
    """host:port of an explicit address (GCS "host:port" or client "ray://host:port"); None for "auto"."""
    if address == "auto":
        return None
    text = address.split("://", 1)[-1]
    host, _, port = text.rpartition(":")
    if not host or not port.isdigit():
        raise InvalidArgumentError(f"--ray: expected 'auto', HOST:PORT or ray://HOST:PORT, got {address!r}")
    return host, int(port)


# HTTP/2's client connection preface and an empty SETTINGS frame (RFC 9113, 3.4 and 6.5). Ray's head (GCS) and
# client servers speak gRPC over HTTP/2, whose server must answer with a SETTINGS frame first.
_HTTP2_PREFACE = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + bytes([0, 0, 0, 4, 0, 0, 0, 0, 0])
_HTTP2_SETTINGS = 4


def _check_endpoint(address: str, endpoint: tuple[str, int], timeout_s: float) -> None:
    """Refuses, within timeout_s, an address where nothing answers or whatever answers does not speak gRPC: Ray's
    own connect would retry such an address for minutes."""
    where = f"{endpoint[0]}:{endpoint[1]}"
    try:
        connection = socket.create_connection(endpoint, timeout=timeout_s)
    except OSError as error:
        raise ClusterError(f"--ray {address}: nothing answers at {where} within {timeout_s:g} s "
                           f"({error.strerror or error}); is the head node started (ray start --head)?") from None
    header = b""
    try:
        with connection:
            connection.settimeout(timeout_s)
            connection.sendall(_HTTP2_PREFACE)
            while len(header) < 9:
                chunk = connection.recv(9 - len(header))
                if not chunk:
                    break
                header += chunk
    except socket.timeout:
        raise ClusterError(f"--ray {address}: {where} accepted a connection but sent no gRPC answer within "
                           f"{timeout_s:g} s; it is not a Ray head (GCS, default port 6379) or Ray Client "
                           "(port 10001) address") from None
    except OSError:
        pass  # dropped mid-answer: judged by what arrived
    if len(header) < 9 or header[3] != _HTTP2_SETTINGS:
        raise ClusterError(f"--ray {address}: {where} answers, but not in gRPC (HTTP/2), Ray's protocol; it is not "
                           "a Ray head (GCS, default port 6379) or Ray Client (port 10001) address")


def _ray() -> Any:
    try:
        import ray
    except ImportError:
        raise ClusterError("--ray needs Ray: pip install 'scpcore[ray]'") from None
    return ray


def connect(address: str | None = None, *, num_cpus: int | None = None,
            timeout_s: float = CONNECT_TIMEOUT_S) -> dict[str, Any]:
    """Joins the cluster at address ("auto": the one this machine belongs to; HOST:PORT; ray://HOST:PORT), or with
    None starts a local one with num_cpus CPUs (default: all) that shutdown() stops. Returns what the cluster
    offers (its address and CPU count). Reuses a connection this process already holds."""
    ray = _ray()
    endpoint = _host_and_port(address) if address is not None else None
    if endpoint is not None:
        _check_endpoint(address, endpoint, timeout_s)
    if ray.is_initialized():
        current = ray.get_runtime_context().gcs_address
        if endpoint is not None and f"{endpoint[0]}:{endpoint[1]}" != current:
            raise ClusterError(f"--ray {address}: this process is already connected to the cluster at {current}")
        return {"address": current, "cpus": int(ray.cluster_resources().get("CPU", 0))}
    # A local cluster's workers inherit this process's environment (the library and assets it found); a remote
    # cluster's use their nodes' own installs, which the actors' handshake checks against the driver's.
    options: dict[str, Any] = {"logging_level": logging.WARNING, "include_dashboard": False}
    try:
        if address is None:  # on loopback: a local cluster serves this machine only
            ray.init(num_cpus=num_cpus, _node_ip_address="127.0.0.1", **options)
        else:
            ray.init(address=address, **options)
    except (ConnectionError, RuntimeError) as error:
        raise ClusterError(f"--ray {address}: could not join the cluster ({error})") from None
    return {"address": ray.get_runtime_context().gcs_address, "cpus": int(ray.cluster_resources().get("CPU", 0))}


def shutdown() -> None:
    """Leaves the cluster (and stops it, if connect() started it here)."""
    ray = _ray()
    if ray.is_initialized():
        ray.shutdown()
