"""Files written whole or not at all.

Every file actowl writes (a store it makes, an export, the experiments' results, reports and
figures) is written to a new file beside its target, flushed and synced, and only then
renamed over the target (``os.replace``, atomic on POSIX), after which the directory is
synced too. A write that fails part way (the disk is full, a file-size limit, an
interruption) removes the new file and leaves the target as it was: the old file, or no file.

This module uses the standard library only, so every layer may use it.
"""

from __future__ import annotations

import errno
import os
import secrets
import stat
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

#: The errors that mean "no room": the disk or the quota is full, or a file-size limit
#: (``ulimit -f``) is reached.
NO_ROOM = frozenset({errno.ENOSPC, errno.EFBIG, getattr(errno, "EDQUOT", errno.ENOSPC)})
#: The files SQLite may keep beside a database while it is open.
SQLITE_SIDE_FILES = ("-journal", "-wal", "-shm")


class WriteError(OSError, ValueError):
    """A file that could not be written whole; its target is left as it was.

    An :class:`OSError` (``errno`` is the cause's) and a :class:`ValueError`, so that the
    command line reports it as one line like any other mistake it cannot go on from.
    """

    def __str__(self) -> str:  # the sentence, not OSError's "[Errno 28] ..." form
        return str(self.args[0]) if self.args else super().__str__()


def no_room(exc: BaseException) -> bool:
    """Whether ``exc`` says the disk is full or a file-size limit is reached."""
    return isinstance(exc, OSError) and exc.errno in NO_ROOM


def why(exc: OSError) -> str:
    """The cause in words: "the disk is full or a file-size limit is reached (File too
    large)" for :data:`NO_ROOM`, else the system's message."""
    text = exc.strerror or str(exc) or type(exc).__name__
    if no_room(exc):
        return f"the disk is full or a file-size limit is reached ({text})"
    return text


def write_error(target: str | Path, exc: OSError) -> WriteError:
    """The :class:`WriteError` for a failed write of ``target``, naming the cause."""
    err = WriteError(f"{target}: cannot write: {why(exc)}; {Path(target).name} is left as it was")
    err.errno, err.strerror, err.filename = exc.errno, exc.strerror, str(target)
    return err


def sync_directory(directory: str | Path) -> None:
    """fsync a directory, so that a rename in it survives a crash (where the system can)."""
    try:
        fd = os.open(directory, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError as exc:
        if exc.errno not in (errno.EINVAL, errno.EBADF, errno.ENOTSUP):
            raise
    finally:
        os.close(fd)


def _sync_file(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _new_beside(target: Path) -> Path:
    """A new, empty file in ``target``'s folder (hidden, ``target``'s suffix kept, so that a
    writer choosing its format by suffix, as matplotlib does, still does), with the
    permissions a new file gets there (or those of the file it will replace)."""
    for _ in range(100):
        tmp = target.with_name(f".{target.stem}.{secrets.token_hex(4)}.tmp{target.suffix}")
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        os.close(fd)
        try:
            os.chmod(tmp, stat.S_IMODE(target.stat().st_mode))
        except OSError:
            pass  # no old file (or not ours to copy): the umask's mode stays
        return tmp
    raise FileExistsError(errno.EEXIST, "no free temporary name", str(target))


def _remove(tmp: Path) -> None:
    for suffix in ("", *SQLITE_SIDE_FILES):
        try:
            os.unlink(f"{tmp}{suffix}")
        except OSError:
            pass


@contextmanager
def replacing(target: str | Path) -> Iterator[Path]:
    """A new file beside ``target`` to write by path; it replaces ``target`` when the block
    ends without an error (synced, renamed, the directory synced), and is removed otherwise
    (with any SQLite journal beside it).

    Raises
    ------
    OSError
        Raised by the block, or by the sync or the rename (then ``target`` is as it was).

    Examples
    --------
    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> with replacing(folder / "a.txt") as tmp:
    ...     _ = tmp.write_text("whole")
    >>> (folder / "a.txt").read_text(), sorted(p.name for p in folder.iterdir())
    ('whole', ['a.txt'])
    """
    path = Path(target)
    tmp = _new_beside(path)
    try:
        yield tmp
        _sync_file(tmp)
        os.replace(tmp, path)
    except BaseException:
        _remove(tmp)
        raise
    sync_directory(path.parent)


@contextmanager
def open_replacing(
    target: str | Path, mode: str = "w", *, encoding: str | None = "utf-8", **options: Any
) -> Iterator[IO[Any]]:
    """:func:`replacing` as an open file (``mode`` ``"w"`` or ``"wb"``); flushed before it
    is synced and renamed. An :class:`OSError` becomes a :class:`WriteError`."""
    if mode not in ("w", "wb"):
        raise ValueError(f"mode must be 'w' or 'wb', not {mode!r}")
    try:
        with replacing(target) as tmp:
            if mode == "wb":
                with open(tmp, "wb") as fh:
                    yield fh
            else:
                with open(tmp, "w", encoding=encoding, **options) as fh:
                    yield fh
    except WriteError:
        raise
    except OSError as exc:
        raise write_error(target, exc) from None


def write_text(target: str | Path, text: str, *, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``target`` whole or not at all (:func:`replacing`).

    Raises
    ------
    WriteError
        When it cannot be written; ``target`` is as it was.
    """
    with open_replacing(target, "w", encoding=encoding) as fh:
        fh.write(text)
    return Path(target)


def write_bytes(target: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``target`` whole or not at all (:func:`replacing`)."""
    with open_replacing(target, "wb") as fh:
        fh.write(data)
    return Path(target)


def save_figure(fig: Any, target: str | Path, **options: Any) -> Path:
    """``fig.savefig`` to ``target`` whole or not at all (the format from its suffix)."""
    try:
        with replacing(target) as tmp:
            fig.savefig(tmp, **options)
    except OSError as exc:
        raise write_error(target, exc) from None
    return Path(target)
