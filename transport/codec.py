"""Wire formats: the packet frame with episode id and step number, and exact CSV numbers.

A frame is ``b"ZB2" | episode u32 | step u32 | channel i32 | sender length u8 | sender
(UTF-8) | payload`` (little endian). The sender names the emitting node ("supervisor", a
robot's DEF name), so a receiver skips its own node's packets and an error names the peer.
CSV numbers use ``repr``, so every float round-trips bit for bit.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from transport.errors import MalformedMessageError

MAGIC = b"ZB2"
_HEADER = struct.Struct("<3sIIiB")
MAX_PAYLOAD = 1 << 20  # 1 MiB; larger payloads are rejected as malformed


@dataclass(frozen=True)
class Packet:
    episode: int
    step: int
    channel: int
    payload: bytes
    sender: str = ""


def encode_packet(p: Packet) -> bytes:
    if len(p.payload) > MAX_PAYLOAD:
        raise MalformedMessageError(f"payload of {len(p.payload)} bytes exceeds {MAX_PAYLOAD}")
    sender = p.sender.encode("utf-8")
    if len(sender) > 255:
        raise MalformedMessageError(f"sender name {p.sender[:40]!r}... exceeds 255 bytes")
    return _HEADER.pack(MAGIC, p.episode, p.step, p.channel, len(sender)) + sender + p.payload


def decode_packet(data: bytes, where: str = "") -> Packet:
    """Parse a frame; ``where`` (key and peer) goes into the error message."""
    ctx = f" on {where}" if where else ""
    if len(data) < _HEADER.size:
        raise MalformedMessageError(f"frame of {len(data)} bytes{ctx} is shorter than the "
                               f"{_HEADER.size}-byte header")
    magic, episode, step, channel, n = _HEADER.unpack_from(data)
    if magic != MAGIC:
        raise MalformedMessageError(f"frame{ctx} from an unknown sender does not start with "
                                    f"{MAGIC!r} (got {magic!r})")
    start = _HEADER.size + n
    if len(data) < start:
        raise MalformedMessageError(f"frame{ctx} is shorter than its {n}-byte sender name")
    try:
        sender = bytes(data[_HEADER.size:start]).decode("utf-8")
    except UnicodeDecodeError:
        raise MalformedMessageError(f"frame{ctx}: the sender name is not UTF-8") from None
    payload = data[start:]
    if len(payload) > MAX_PAYLOAD:
        raise MalformedMessageError(f"payload of {len(payload)} bytes{ctx} from {sender!r} "
                                    f"exceeds {MAX_PAYLOAD}")
    return Packet(episode, step, channel, bytes(payload), sender)


def format_csv(values: Iterable | str) -> str:
    """Values (list, tuple, numpy array) to CSV: numbers as exact floats, words as
    themselves (as deepbots' messages were strings); a str passes through."""
    if isinstance(values, str):
        return values
    out = []
    for i, v in enumerate(getattr(values, "tolist", lambda: values)()):
        if isinstance(v, bool):
            out.append("1" if v else "0")
        elif isinstance(v, int):
            out.append(str(v))
        elif isinstance(v, str):
            if "," in v or "\n" in v:
                raise MalformedMessageError(f"cannot send value {i} ({v[:40]!r}): a word in a "
                                            "CSV message cannot hold a comma or a newline")
            out.append(v)
        else:
            try:
                f = float(v)
            except (TypeError, ValueError):
                raise MalformedMessageError(f"cannot send value {i} ({v!r:.40}): expected a "
                                            "number or a str") from None
            if not math.isfinite(f):
                raise MalformedMessageError(f"cannot send value {i}: {f!r} is non-finite")
            out.append(repr(f))
    return ",".join(out)


def as_values(values: Iterable | str) -> list[float]:
    """What ``parse_csv(format_csv(values))`` returns, without the text round trip (an
    in-process message: the single-process scheme hands it over directly)."""
    if isinstance(values, (str, bytes)):
        return parse_csv(values)
    try:
        tolist = getattr(values, "tolist", None)  # an array: its floats in one call
        out = [float(v) for v in (values if tolist is None else tolist())]
    except (TypeError, ValueError):
        return parse_csv(format_csv(values))  # words, or a bad value: the codec names it
    if not math.isfinite(sum(out)):  # a NaN or an inf anywhere makes the sum one
        raise MalformedMessageError(f"cannot send non-finite values {out!r:.80}")
    return out


def parse_csv(text: str | bytes, expected: int | None = None, where: str = "",
              words: bool = False) -> list[float | str]:
    """CSV to floats; with ``words`` a field that is not a number stays a str. Raises
    :class:`MalformedMessageError` naming the problem (a non-number without ``words``, a
    NaN or an infinity)."""
    ctx = f" on {where}" if where else ""
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as e:
            raise MalformedMessageError(f"message{ctx} is not UTF-8: {e}") from None
    fields: Sequence[str] = text.split(",") if text else []
    if expected is not None and len(fields) != expected:
        raise MalformedMessageError(f"message{ctx} has {len(fields)} fields, expected {expected}: "
                               f"{text[:80]!r}")
    out = []
    for i, f in enumerate(fields):
        try:
            v = float(f)
        except ValueError:
            if words:
                out.append(f)
                continue
            raise MalformedMessageError(f"field {i} of message{ctx} is not a number: {f[:40]!r}") \
                from None
        if not math.isfinite(v):
            raise MalformedMessageError(f"field {i} of message{ctx} is not finite: {f!r}")
        out.append(v)
    return out
