"""Zenoh configuration: loopback-only by default, multi-host by an endpoint or a json5 file.

The default exposes nothing beyond this host: the listening side binds
``tcp/127.0.0.1:<free port>`` only, the other side listens nowhere and connects to it,
and multicast scouting is off. Every run has its own key namespace ``zenbots/<run_id>``.

Across hosts, a listener takes an ``endpoint`` (``tls/0.0.0.0:7447``) and a zenoh json5
file (``config_file``, else the ``ZENOH_CONFIG`` variable), as zenohd takes ``--listen``
and ``-c``: the file's endpoints, TLS settings and logins are used as written, and an
endpoint given replaces the file's listen endpoints. zenbots adds only its key namespace,
the lease, and its per-run logins and access rules where the file sets none.

Every run is authenticated by default (:mod:`transport.auth`): a listener made by
:meth:`TransportConfig.listener` holds a fresh secret, accepts only its world's robots,
each with its own password, and limits each to its own keys; :meth:`connector` gives a
robot its credentials. ``auth=False`` turns this off (for measuring its cost), and so does
a file with logins of its own (``transport/auth/usrpwd``).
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
    return free_port("127.0.0.1")


def free_port(host: str) -> int:
    """A TCP port free on ``host`` now (an IPv4 or IPv6 address)."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as s:
        s.bind((host, 0))
        return s.getsockname()[1]


_WILDCARDS = ("0.0.0.0", "[::]", "::")


def split_endpoint(endpoint: str) -> tuple[str, str, str]:
    """``proto/host:port`` -> ``(proto, host, port)``; a malformed endpoint is named."""
    proto, sep, address = endpoint.partition("/")
    host, colon, port = address.rpartition(":")
    if not (sep and colon and proto and host and port.isdigit()):
        raise ValueError(f"endpoint {endpoint!r}: expected PROTOCOL/HOST:PORT, as "
                         "tcp/0.0.0.0:7447 or tls/sim.lab:7447")
    return proto, host, port


def fill_port(endpoint: str) -> str:
    """``endpoint`` with port 0 replaced by a free port, so that it can be printed."""
    proto, host, port = split_endpoint(endpoint.split("#")[0])
    if port != "0":
        return endpoint
    bind = {"0.0.0.0": "0.0.0.0", "[::]": "::", "::": "::"}.get(host, host.strip("[]"))
    try:
        free = free_port(bind)
    except OSError as e:
        raise ValueError(f"endpoint {endpoint!r}: cannot listen on {host} ({e})") from None
    return endpoint.replace(f"{host}:0", f"{host}:{free}", 1)


def reachable(endpoint: str, remote: bool = False) -> str:
    """The endpoint a peer connects to: a wildcard address (``0.0.0.0``) becomes this
    host's name for a peer on another host (``remote``), the loopback address for one
    on this host."""
    proto, host, port = split_endpoint(endpoint.split("#")[0])
    if host in _WILDCARDS:
        here = _host_name() if remote else ("127.0.0.1" if "." in host else "[::1]")
        return endpoint.replace(f"{host}:{port}", f"{here}:{port}", 1)
    return endpoint


def _host_name() -> str:
    """This host's name as others may know it (its FQDN, else its hostname)."""
    fqdn = socket.getfqdn()
    return socket.gethostname() if fqdn.startswith("localhost") else fqdn


def file_config(path: str) -> zenoh.Config:
    """The zenoh json5 file ``path``; a missing or malformed file is named."""
    if not os.path.isfile(path):
        raise ValueError(f"zenoh config {path}: no such file")
    try:
        return zenoh.Config.from_file(path)
    except Exception as e:  # zenoh raises its own ZError
        raise ValueError(f"zenoh config {path}: {e}") from None


def _set(cfg: zenoh.Config, key: str) -> bool:
    """Whether a zenoh config sets ``key`` (an object with a non-null value)."""
    value = json.loads(cfg.get_json(key))
    if isinstance(value, dict):
        return any(v not in (None, False) for k, v in value.items() if k != "enabled") \
            and value.get("enabled", True) is not False
    return value is not None


@dataclass(frozen=True)
class TransportConfig:
    """Where a process listens and connects, and its run namespace.

    ``config_file`` (or the ``ZENOH_CONFIG`` environment variable) replaces the
    loopback default: routers, TLS and user/password live there. ``listen`` replaces the
    file's listen endpoints; a config that connects somewhere listens only on ``listen``.
    """

    run_id: str = field(default_factory=new_run_id)
    listen: tuple[str, ...] = ()
    connect: tuple[str, ...] = ()
    config_file: str | None = None
    timeout_s: float = 10.0  # how long a wait may last before PeerTimeoutError
    max_step_ms: int = 10_000  # the longest step a controller may ask for
    express: bool = False  # zenoh's express puts: sent at once, never batched
    # a wait polls this many microseconds before it blocks (0: it blocks at once): a
    # reply that comes within it is taken without a wake-up, at the cost of a busy core
    spin_us: int = 0
    # what one key's messages may hold while they wait to be read (more: the oldest are
    # dropped and counted), and how long a send may block on a peer that does not read
    # before zenoh closes the link to it
    queue_messages: int = 4096
    queue_bytes: int = 32 << 20
    send_deadline_s: float = 5.0
    # the most messages one key may bring in a second (0: no limit); beyond it the
    # key's excess is dropped and the run stops with FloodError, naming the sender
    rate_limit: int = 5000
    secret: str | None = field(default=None, repr=False)  # a listener's: it admits robots
    user: str | None = None  # a connector's login (its robot's)
    password: str | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        for name in ("queue_messages", "queue_bytes"):
            v = getattr(self, name)
            if not (type(v) is int and v >= 1):
                raise ValueError(f"TransportConfig.{name}={v!r}: expected an int >= 1")
        if not (type(self.spin_us) is int and 0 <= self.spin_us <= 1_000_000):
            raise ValueError(f"TransportConfig.spin_us={self.spin_us!r}: expected "
                             "microseconds, an int in [0, 1000000] (0: no polling)")
        if not (type(self.rate_limit) is int and self.rate_limit >= 0):
            raise ValueError(f"TransportConfig.rate_limit={self.rate_limit!r}: expected "
                             "messages a second, an int >= 0 (0: no limit)")
        for name in ("timeout_s", "send_deadline_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and 0 < v < float("inf")):
                raise ValueError(f"TransportConfig.{name}={v!r}: expected seconds > 0")

    @classmethod
    def listener(cls, run_id: str | None = None, auth: bool = True,
                 endpoint: str | None = None, config_file: str | None = None,
                 **kw) -> TransportConfig:
        """Listen on ``endpoint`` (port 0: a free one), else on the zenoh file's endpoints
        (``config_file`` or ``ZENOH_CONFIG``), else on a free loopback port. With ``auth``
        (the default) under a new secret, unless the file has logins of its own."""
        path = config_file or os.environ.get("ZENOH_CONFIG") or None
        file = file_config(path) if path else None
        if endpoint:
            listen = (fill_port(endpoint),)
        elif file is not None:
            listen = ()  # the file's, as written
        else:
            listen = (f"tcp/127.0.0.1:{free_loopback_port()}",)
        if file is not None and _set(file, "transport/auth/usrpwd"):
            auth = False  # the file's own logins admit the robots
        secret = _auth.new_secret() if auth else None
        return cls(run_id=run_id or new_run_id(), listen=listen, config_file=path,
                   secret=secret, **kw)

    def endpoints(self) -> tuple[str, ...]:
        """The endpoints this config listens on: its own, else its zenoh file's."""
        if self.listen:
            return self.listen
        path = self.config_file or os.environ.get("ZENOH_CONFIG")
        if not path:
            return ()
        file = file_config(path)
        value = json.loads(file.get_json("listen/endpoints"))
        if isinstance(value, dict):  # zenoh's per-mode defaults
            value = value.get(json.loads(file.get_json("mode")) or "peer", [])
        return tuple(value or ())

    def connector(self, robot: str | None = None, remote: bool = False) -> TransportConfig:
        """The config for a peer that joins this listener: robot ``robot``'s login when
        the listener authenticates. ``remote``: a peer on another host."""
        user = password = None
        if self.secret is not None:
            if robot is None:
                raise ValueError("an authenticated run admits robots only: name the robot")
            user = _auth.robot_user(robot)
            password = _auth.password(self.secret, user)
        connect = tuple(reachable(e, remote) for e in self.endpoints())
        return dataclasses.replace(self, listen=(), connect=connect, secret=None,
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
            if not _set(cfg, "access_control"):  # the file's own rules win
                cfg.insert_json5("access_control",
                                 json.dumps(_auth.access_rules(self.prefix, robots)))
        elif self.user is not None:
            cfg.insert_json5("transport/auth/usrpwd",
                             json.dumps({"user": self.user, "password": self.password}))
        return cfg, cleanup

    def _base_config(self) -> zenoh.Config:
        path = self.config_file or os.environ.get("ZENOH_CONFIG")
        if path:
            cfg = file_config(path)
        else:
            cfg = zenoh.Config()
            cfg.insert_json5("mode", '"peer"')
            cfg.insert_json5("scouting/multicast/enabled", "false")
            cfg.insert_json5("scouting/gossip/enabled", "false")
        # The lease outlives the timeout: a stopped (hung) peer is reported as a timeout
        # after timeout_s, a dead one (its connection closed) at once.
        lease_ms = int(max(10.0, 3 * self.timeout_s) * 1000)
        cfg.insert_json5("transport/link/tx/lease", str(lease_ms))
        # a send that blocks (BLOCK congestion control) on a peer that does not read waits
        # this long, then zenoh closes the link to that peer: no send blocks forever
        cfg.insert_json5("transport/link/tx/queue/congestion_control/block/wait_before_close",
                         str(int(self.send_deadline_s * 1e6)))
        if self.listen or self.connect or not path:  # a connector listens only if told
            cfg.insert_json5("listen/endpoints", json.dumps(list(self.listen)))
        if self.connect or not path:
            cfg.insert_json5("connect/endpoints", json.dumps(list(self.connect)))
        return cfg
