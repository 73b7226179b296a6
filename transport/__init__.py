"""The wire side of zenbots: zenoh sessions and configuration, emitter/receiver channels,
codecs. It knows nothing of PyBullet."""

from transport.channels import Emitter, Receiver
from transport.codec import Packet, decode_packet, encode_packet, format_csv, parse_csv
from transport.config import TransportConfig, new_run_id
from transport.errors import (
    FloodError,
    IntruderError,
    MalformedMessageError,
    PeerDiedError,
    PeerTimeoutError,
    TransportError,
)
from transport.session import LocalBus, ZenohBus

__all__ = [
    "Emitter",
    "FloodError",
    "IntruderError",
    "LocalBus",
    "MalformedMessageError",
    "Packet",
    "PeerDiedError",
    "PeerTimeoutError",
    "Receiver",
    "TransportConfig",
    "TransportError",
    "ZenohBus",
    "decode_packet",
    "encode_packet",
    "format_csv",
    "new_run_id",
    "parse_csv",
]
