"""Named transport failures. Each message says which key and which peer."""


class TransportError(RuntimeError):
    """Base of every transport failure."""


class PeerDiedError(TransportError):
    """The peer's liveliness token vanished: its process exited or was killed."""


class PeerTimeoutError(TransportError):
    """The peer did not answer within the configured timeout (hung, or stopped)."""


class IntruderError(TransportError):
    """More sessions hold the run's robot logins than it has robots: one login was used
    twice. The run stops rather than take what the second session sends."""


class FloodError(TransportError):
    """One key brought more messages in a second than ``TransportConfig.rate_limit``:
    the peer that owns the key sent too much (a controller's loop that sends on every
    pass, or a hostile session). Its excess was dropped, and the run stops, named."""


class MalformedMessageError(TransportError, ValueError):
    """A message failed validation; it was dropped and the process goes on."""


def quiet_reactions() -> None:
    """Make this program end on a peer's failure with one line naming it, not a
    traceback: the failure's own traceback is the peer's, printed where it happened.
    Installed only over Python's default hook (an IDE's or the user's hook stays)."""
    import sys

    if sys.excepthook is not sys.__excepthook__:
        return

    def hook(kind, error, tb) -> None:
        if getattr(error, "announced", False):
            return  # printed where it was caught, before the peer's traceback
        if isinstance(error, (PeerDiedError, PeerTimeoutError)):
            print(f"zenbots: stopped, as a peer did: {error}", file=sys.stderr)
        else:
            sys.__excepthook__(kind, error, tb)
    sys.excepthook = hook
