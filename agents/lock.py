"""One trainer per run directory: an exclusive ``flock`` on ``<run>/.lock``.

The kernel drops the lock when its holder dies, however it dies, so a killed run never
leaves a stale lock behind. The file holds the holder's pid, for the error message.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
from pathlib import Path


class RunDirectoryInUseError(RuntimeError):
    pass


class RunLock:
    def __init__(self, run_dir: Path):
        self.path = Path(run_dir) / ".lock"
        self.fd: int | None = None

    def __enter__(self) -> RunLock:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
            os.close(fd)
            raise RunDirectoryInUseError(f"{self.path.parent} is in use by another trainer (pid "
                                    f"{holder}); wait for it to finish or stop it") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self.fd = fd
        return self

    def __exit__(self, *exc) -> None:
        if self.fd is not None:
            os.ftruncate(self.fd, 0)
            folder = self.path.parent
            if [p.name for p in folder.iterdir()] == [".lock"]:  # a run that wrote nothing
                self.path.unlink(missing_ok=True)  # (it failed to start) leaves nothing
                with contextlib.suppress(OSError):  # someone else's file appeared
                    folder.rmdir()
            os.close(self.fd)  # closing releases the flock
            self.fd = None
