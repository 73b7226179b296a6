"""Zenoh configuration: loopback-only by default, multi-host by a json5 file or ZENOH_CONFIG.

The default exposes nothing beyond this host: the listening side binds
``tcp/127.0.0.1:<free port>`` only, the other side listens nowhere and connects to it,
and multicast scouting is off. Every run has its own key namespace ``zenbots/<run_id>``.
"""

from __future__ import annotations

import json
import os
import socket
import uuid
from dataclasses import dataclass, field

import zenoh

# Where a supervisor waiting for an external controller listens, unless configured.
EXTERNAL_RUN_ID = "default"
EXTERNAL_ENDPOINT = "tcp/127.0.0.1:7447"


def new_run_id() -> str:
    """A fresh run id: two runs never share a key."""
    return uuid.uuid4().hex[:12]


def free_loopback_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@dataclass(frozen=True)
class TransportConfig:
    """Where a process listens and connects, and its run namespace.

    ``config_file`` (or the ``ZENOH_CONFIG`` environment variable) replaces the
    loopback default entirely: routers, TLS and user/password live there.
    """

    run_id: str = field(default_factory=new_run_id)
    listen: tuple[str, ...] = ()
    connect: tuple[str, ...] = ()
    config_file: str | None = None
    timeout_s: float = 10.0  # how long a wait may last before PeerTimeoutError

    @classmethod
    def listener(cls, run_id: str | None = None, **kw) -> TransportConfig:
        port = free_loopback_port()
        return cls(run_id=run_id or new_run_id(), listen=(f"tcp/127.0.0.1:{port}",), **kw)

    def connector(self) -> TransportConfig:
        """The config for a peer that joins this listener."""
        return TransportConfig(self.run_id, (), self.listen, self.config_file, self.timeout_s)

    @property
    def prefix(self) -> str:
        return f"zenbots/{self.run_id}"

    def zenoh_config(self) -> zenoh.Config:
        path = self.config_file or os.environ.get("ZENOH_CONFIG")
        if path:
            cfg = zenoh.Config.from_file(path)
        else:
            cfg = zenoh.Config()
            cfg.insert_json5("mode", '"peer"')
            cfg.insert_json5("scouting/multicast/enabled", "false")
            cfg.insert_json5("scouting/gossip/enabled", "false")
        if self.listen or not path:
            cfg.insert_json5("listen/endpoints", json.dumps(list(self.listen)))
        if self.connect or not path:
            cfg.insert_json5("connect/endpoints", json.dumps(list(self.connect)))
        return cfg
