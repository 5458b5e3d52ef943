"""One writer per output folder: an exclusive lock on a file in the folder, the holder's pid in it.

``sptoc sweep``, ``sptoc verify --map`` and ``sptoc reproduce`` write a folder; two of them on
one folder would both run everything and both write it. Each holds :func:`held` on its folder
while it works::

    with folderlock.held(out, "--out", "sweep"):
        ...  # read what is there, run, write

The lock is ``fcntl.flock(LOCK_EX | LOCK_NB)`` on ``DIR/.sptoc.lock``, which then holds the
holder's pid and command. A second writer fails at once with an :class:`~sptoc.errors.InputError`
naming that pid (the CLI: exit 2, before any work). A lock left by a killed process is stale by
construction: the kernel drops a process's flock when it dies (its descriptors close), so the
next writer takes the lock and overwrites the dead pid; no pid is ever checked for being alive.
The lock file is removed when the work ends (a killed holder's stays, naming it, until the next
writer); a writer that locked a file just removed sees that the folder's lock file is another
(or none) and locks again, so two writers never both hold it. A folder that :func:`held`
created and that is empty when the work ends (an interrupted or failed run) is removed again.
flock works on local file systems and on NFS (Linux emulates it with byte-range locks there).
"""

from __future__ import annotations

import contextlib
import fcntl
import os
from collections.abc import Iterator
from pathlib import Path

from sptoc.errors import InputError

#: The lock file's name inside the folder it guards.
LOCK_NAME = ".sptoc.lock"


def _locked(folder: Path) -> tuple[int, bool] | None:
    """The held lock file's descriptor and whether the folder was created here; None if another
    process holds the lock. A lock taken on a file that was unlinked meanwhile (the writer
    before ended) is dropped and taken again on the folder's lock file as it is now."""
    for _ in range(3):
        created = not folder.exists()
        folder.mkdir(exist_ok=True)
        try:
            fd = os.open(folder / LOCK_NAME, os.O_RDWR | os.O_CREAT, 0o644)
        except FileNotFoundError:
            continue
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            return None
        try:
            same = os.stat(folder / LOCK_NAME).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if same:
            return fd, created
        os.close(fd)
    raise InputError(f"{folder}: the folder keeps disappearing; is another program removing it?")


def holder(folder: Path) -> str:
    """What the lock file of ``folder`` says of its holder (``"pid 123, sptoc sweep"``), or
    ``"pid unknown"``; it is stale when no process holds the lock."""
    try:
        text = (folder / LOCK_NAME).read_text(encoding="utf-8").split(maxsplit=1)
    except (OSError, UnicodeDecodeError):
        text = []
    if not text or not text[0].isdigit():
        return "pid unknown"
    return f"pid {text[0]}" + (f", {text[1].strip()}" if len(text) > 1 else "")


@contextlib.contextmanager
def held(folder: Path, option: str, command: str) -> Iterator[Path]:
    """Hold the exclusive lock of ``folder`` for the with-block.

    Parameters
    ----------
    folder : Path
        The output folder; created if missing (its parent is checked by
        :func:`sptoc.cli.outputs.output_dir` when the options are parsed).
    option : str
        The option that named the folder (``"--out"``), for the message.
    command : str
        The command writing it (``"sweep"``), written beside the pid.

    Returns
    -------
    Iterator[Path]
        The lock file, held until the block ends (however it ends).

    Raises
    ------
    InputError
        Another process holds the lock: the message names its pid and command.
    """
    got = _locked(folder)
    if got is None:
        raise InputError(
            f"{option} {folder}: another sptoc is writing this folder ({holder(folder)}); "
            "wait for it to end, or choose another folder"
        )
    fd, created = got
    lock = folder / LOCK_NAME
    try:
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()} sptoc {command}\n".encode(), 0)
        yield lock
    finally:
        with contextlib.suppress(FileNotFoundError):  # still held: a writer that opened it
            lock.unlink()  # meanwhile sees it gone and locks again (_locked)
        if created:
            with contextlib.suppress(OSError):  # not empty: results, or the next writer's lock
                folder.rmdir()
        os.close(fd)


__all__ = ["LOCK_NAME", "held", "holder"]
