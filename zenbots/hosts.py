"""The command line's options for robots on other hosts: ``--listen``, ``--config`` and
``--external`` of ``zenbots train``, ``eval`` and ``run`` (docs/another-host.md)."""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable


def add_host_flags(p: argparse.ArgumentParser, external: bool = True) -> None:
    """The flags that serve robots on other hosts (docs/another-host.md)."""
    p.add_argument("--listen", metavar="ENDPOINT", help="zenoh endpoint the supervisor "
                   "listens on, e.g. tls/0.0.0.0:7447 (port 0: a free one); default: the "
                   "--config file's, else a loopback port")
    p.add_argument("--config", metavar="FILE", help="the supervisor's zenoh json5 file "
                   "(TLS, logins, routers; default: $ZENOH_CONFIG); see docs/zenoh/")
    if external:
        p.add_argument("--external", action="store_true", help="every robot waits for "
                       "`zenbots robot` to join it (default: the world file's external)")


def serves_hosts(args: argparse.Namespace, world) -> bool:
    """Whether the run serves robots beyond its own children: flags, ZENOH_CONFIG or an
    external robot in the world."""
    return bool(args.listen or args.config or os.environ.get("ZENOH_CONFIG")
                or getattr(args, "external", False) or any(r.external for r in world.robots))


def host_options(args: argparse.Namespace, scheme: str) -> Callable[[], dict] | None:
    """A function giving the env options that serve robots on other hosts (a fresh
    listener each call), or None when the command has none of those flags."""
    from transport import TransportConfig
    from transport.config import file_config, split_endpoint

    if not (args.listen or args.config or getattr(args, "external", False)):
        return None
    if scheme != "two-process":
        raise ValueError("--listen, --config and --external serve the robots of the "
                         "two-process scheme; drop --scheme single-process")
    if args.listen:
        split_endpoint(args.listen)  # a malformed endpoint fails before anything starts
    if args.config:
        file_config(args.config)

    def options() -> dict:
        opts = {"transport": TransportConfig.listener(endpoint=args.listen,
                                                      config_file=args.config)}
        if getattr(args, "external", False):
            opts["external"] = True
        return opts
    return options
