"""The run lock of an output folder: one run writes a folder at a time.

``DIR/cranedyn.lock`` holds the writer's pid, host and start time (JSON) and is held
with an exclusive ``flock`` for as long as the run lasts. The flock, not the pid, says
whether the writer is alive: the kernel drops it when the process ends however it ends
(SIGKILL included), and a recycled pid cannot fake it. So:

* a lock file whose flock is held: another run is writing the folder -> ``FolderLocked``
  (its pid, host and start time in the message);
* a lock file whose flock is free: the run that wrote it is gone (killed, crashed) -> a
  stale lock, taken over with a warning (``RunLock.stale`` describes it);
* released (file removed, flock dropped) however the run ends (``release``, or the
  context manager).

On file systems without flock support (some network mounts) the lock falls back to
the pid check alone (a pid on this host that is alive holds the folder).
"""

from __future__ import annotations

import datetime
import errno
import fcntl
import json
import os
import pathlib
import socket

LOCK_NAME = "cranedyn.lock"


class FolderLocked(RuntimeError):
    """Another run is writing the folder; ``owner`` is its lock record (pid, host, started)."""

    def __init__(self, folder: str | os.PathLike[str], owner: dict):
        self.folder, self.owner = pathlib.Path(folder), owner
        self.reason = (
            f"another cranedyn run is writing this folder (pid {owner.get('pid', '?')} "
            f"on {owner.get('host', '?')}, started {owner.get('started', '?')}); allowed: "
            f"wait for it, stop it, or choose another --out folder"
        )
        super().__init__(f"{folder}: {self.reason}")


def _read(path: pathlib.Path) -> dict:
    try:
        data = json.loads(path.read_text() or "{}")
        return data if isinstance(data, dict) else {}
    except (OSError, ValueError):
        return {}


def pid_alive(pid: int | str | None) -> bool:
    """Whether a process with this pid exists on this host."""
    if pid is None:
        return False
    try:
        pid = int(pid)
    except (TypeError, ValueError):
        return False
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, owned by someone else
        return True
    return True


class RunLock:
    """The lock of ``folder`` (which must exist); ``acquire`` or use as a context manager."""

    def __init__(self, folder: str | os.PathLike[str]):
        self.folder = pathlib.Path(folder)
        self.path = self.folder / LOCK_NAME
        self.fd: int | None = None
        self.record: dict | None = None
        self.stale: dict | None = None  # the record of a stale lock taken over, if any

    # ---------------------------------------------------------------- acquire
    def acquire(self) -> RunLock:
        """Take the lock; FolderLocked if another live run holds it. A stale lock is
        taken over (``self.stale`` set: the caller warns)."""
        for _ in range(20):  # retries only if the file is replaced under us (a race)
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                locked_ok = self._flock(fd)
            except BaseException:
                os.close(fd)
                raise
            if locked_ok is False:
                owner = _read(self.path)
                os.close(fd)
                raise FolderLocked(self.folder, owner)
            # the path may have been removed/replaced between open and flock
            try:
                same = os.fstat(fd).st_ino == os.stat(self.path).st_ino
            except FileNotFoundError:
                same = False
            if not same:
                os.close(fd)
                continue
            previous = _read(self.path)
            if (
                locked_ok is None
                and previous
                and previous.get("pid") != os.getpid()
                and previous.get("host") == socket.gethostname()
                and pid_alive(previous.get("pid"))
            ):
                os.close(fd)  # no flock on this file system: trust a live pid
                raise FolderLocked(self.folder, previous)
            if previous.get("pid") is not None:
                self.stale = previous
            record = {
                "pid": os.getpid(),
                "host": socket.gethostname(),
                "started": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
            }
            os.ftruncate(fd, 0)
            os.pwrite(fd, (json.dumps(record) + "\n").encode(), 0)
            os.fsync(fd)
            self.fd, self.record = fd, record
            return self
        raise FolderLocked(self.folder, _read(self.path))

    @staticmethod
    def _flock(fd) -> bool | None:
        """True: locked; False: held by another process; None: flock unsupported."""
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return True
        except BlockingIOError:
            return False
        except OSError as err:
            if err.errno in (errno.ENOLCK, errno.EOPNOTSUPP, errno.EINVAL):
                return None
            raise

    def stale_message(self) -> str:
        s: dict = self.stale or {}
        return (
            f"{self.path}: a stale lock of pid {s.get('pid', '?')} on {s.get('host', '?')} "
            f"(started {s.get('started', '?')}), a run that ended without releasing it "
            f"(killed?): taken over"
        )

    # ---------------------------------------------------------------- release
    def release(self) -> None:
        """Remove the lock file and drop the flock (idempotent)."""
        if self.fd is None:
            return
        try:
            if _read(self.path).get("pid") == os.getpid():
                self.path.unlink()
        except OSError:
            pass
        finally:
            os.close(self.fd)
            self.fd = None

    def __enter__(self):
        return self.acquire()

    def __exit__(self, *exc):
        self.release()
        return False
