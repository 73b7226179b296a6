"""Named transport failures. Each message says which key and which peer."""


class TransportError(RuntimeError):
    """Base of every transport failure."""


class PeerDiedError(TransportError):
    """The peer's liveliness token vanished: its process exited or was killed."""


class PeerTimeoutError(TransportError):
    """The peer did not answer within the configured timeout (hung, or stopped)."""


class MalformedMessageError(TransportError, ValueError):
    """A message failed validation; it was dropped and the process goes on."""
