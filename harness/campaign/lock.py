"""One writer per campaign folder: an exclusive ``flock`` on ``DIR/.icerisk-lock``.

The lock is held while a campaign writes its folder and released by the kernel when the process
ends, however it ends (a SIGKILL leaves no stale lock). A second campaign on the same folder is
refused at once, naming the process that holds it.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path

#: Lock file of a campaign folder.
LOCK = ".icerisk-lock"


class FolderBusyError(RuntimeError):
    """Another process is writing the folder."""


class FolderLock:
    """Exclusive lock of ``folder`` (created if missing), as a context manager.

    Raises
    ------
    FolderBusyError
        If another process holds the lock.
    """

    def __init__(self, folder: Path):
        self.path = Path(folder) / LOCK
        self._fd: int | None = None

    def __enter__(self) -> FolderLock:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.read(fd, 64).decode(errors="replace").strip() or "unknown"
            os.close(fd)
            raise FolderBusyError(
                f"{self.path.parent}: another icerisk process (pid {holder}) is writing this "
                "folder; wait for it to finish or choose another --out folder") from None
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self._fd = fd
        return self

    def __exit__(self, *exc) -> None:
        if self._fd is not None:
            os.close(self._fd)  # closing releases the lock
            self._fd = None
