"""Zenoh configuration: loopback-only by default, multi-host by a json5 file or ZENOH_CONFIG.

The default exposes nothing beyond this host: the listening side binds
``tcp/127.0.0.1:<free port>`` only, the other side listens nowhere and connects to it,
and multicast scouting is off. Every run has its own key namespace ``zenbots/<run_id>``.

Every run is authenticated by default (:mod:`transport.auth`): a listener made by
:meth:`TransportConfig.listener` holds a fresh secret, accepts only its world's robots,
each with its own password, and limits each to its own keys; :meth:`connector` gives a
robot its credentials. ``auth=False`` turns this off (for measuring its cost).
"""

from __future__ import annotations

import dataclasses
import json
import os
import socket
import uuid
from collections.abc import Sequence
from dataclasses import dataclass, field

import zenoh

from transport import auth as _auth

# The run id of a supervisor started by ``zenbots run`` without one.
EXTERNAL_RUN_ID = "default"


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
    max_step_ms: int = 10_000  # the longest step a controller may ask for
    express: bool = False  # zenoh's express puts: sent at once, never batched
    secret: str | None = field(default=None, repr=False)  # a listener's: it admits robots
    user: str | None = None  # a connector's login (its robot's)
    password: str | None = field(default=None, repr=False)

    @classmethod
    def listener(cls, run_id: str | None = None, auth: bool = True,
                 endpoint: str | None = None, **kw) -> TransportConfig:
        """Listen on ``endpoint`` (default: a free loopback port); with ``auth`` (the
        default) under a new secret."""
        endpoint = endpoint or f"tcp/127.0.0.1:{free_loopback_port()}"
        secret = _auth.new_secret() if auth else None
        return cls(run_id=run_id or new_run_id(), listen=(endpoint,), secret=secret, **kw)

    def connector(self, robot: str | None = None) -> TransportConfig:
        """The config for a peer that joins this listener: robot ``robot``'s login when
        the listener authenticates."""
        user = password = None
        if self.secret is not None:
            if robot is None:
                raise ValueError("an authenticated run admits robots only: name the robot")
            user = _auth.robot_user(robot)
            password = _auth.password(self.secret, user)
        return dataclasses.replace(self, listen=(), connect=self.listen, secret=None,
                                   user=user, password=password)

    @property
    def prefix(self) -> str:
        return f"zenbots/{self.run_id}"

    def zenoh_config(self, robots: Sequence[str] = ()) -> tuple[zenoh.Config, list]:
        """The zenoh config, and the files to delete once the session is open (a
        listener's login dictionary). ``robots``: who a listener with a secret admits."""
        cfg, cleanup = self._base_config(), []
        if self.secret is not None:
            users = [_auth.robot_user(r) for r in robots]
            dictionary = _auth.write_dictionary(self.secret, users)
            cleanup.append(dictionary)
            cfg.insert_json5("transport/auth/usrpwd", json.dumps({
                "user": _auth.SUPERVISOR_USER,
                "password": _auth.password(self.secret, _auth.SUPERVISOR_USER),
                "dictionary_file": str(dictionary)}))
            cfg.insert_json5("access_control",
                             json.dumps(_auth.access_rules(self.prefix, robots)))
        elif self.user is not None:
            cfg.insert_json5("transport/auth/usrpwd",
                             json.dumps({"user": self.user, "password": self.password}))
        return cfg, cleanup

    def _base_config(self) -> zenoh.Config:
        path = self.config_file or os.environ.get("ZENOH_CONFIG")
        if path:
            cfg = zenoh.Config.from_file(path)
        else:
            cfg = zenoh.Config()
            cfg.insert_json5("mode", '"peer"')
            cfg.insert_json5("scouting/multicast/enabled", "false")
            cfg.insert_json5("scouting/gossip/enabled", "false")
        # The lease outlives the timeout: a stopped (hung) peer is reported as a timeout
        # after timeout_s, a dead one (its connection closed) at once.
        lease_ms = int(max(10.0, 3 * self.timeout_s) * 1000)
        cfg.insert_json5("transport/link/tx/lease", str(lease_ms))
        if self.listen or not path:
            cfg.insert_json5("listen/endpoints", json.dumps(list(self.listen)))
        if self.connect or not path:
            cfg.insert_json5("connect/endpoints", json.dumps(list(self.connect)))
        return cfg
