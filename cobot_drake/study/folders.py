"""Output folders: one study at a time in each (its lock), and files written whole or not at all."""

from __future__ import annotations

import os
from contextlib import contextmanager
from pathlib import Path


class OutputError(OSError):
    """``--out`` cannot be used: not writable, full, or held by another experiment."""


_HELD: dict[Path, object] = {}  # the output folders this process holds the lock of, and their lock files


@contextmanager
def output_folder(out: Path):
    """Make ``out`` (and check that it takes a file), then hold its lock, ``out/.lock``, while the
    block runs: a second experiment on the same folder is refused (:class:`OutputError`) instead
    of interleaving its files. The lock is the kernel's (``flock``), so a killed experiment leaves
    none behind and a rerun resumes. Re-entrant within one process."""
    import errno
    import fcntl
    from ..executor import refuse_while_a_worker_imports
    refuse_while_a_worker_imports()  # in a worker importing its script, this folder is held by that script
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        what = "it is a file" if out.is_file() else exc.strerror
        raise OutputError(exc.errno, f"cannot create the output folder {out}: {what}") from None
    key = out.resolve()
    if key in _HELD:
        yield out
        return
    try:
        lock = open(out / ".lock", "a+")
    except OSError as exc:
        raise OutputError(exc.errno, f"cannot write to the output folder {out}: {exc.strerror}") from None
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        lock.seek(0)
        holder = lock.read().strip() or "another process"
        lock.close()
        raise OutputError(errno.EBUSY, f"another experiment ({holder}) is writing to {out}; wait for it to end "
                                       f"or choose another --out") from None
    try:
        lock.truncate(0)
        lock.write(f"pid {os.getpid()}\n")
        lock.flush()
        probe = out / f".probe-{os.getpid()}"
        probe.write_bytes(b"\0" * 4096)  # a full disk or a read-only folder fails here, before any run
        probe.unlink()
    except OSError as exc:
        lock.close()
        raise OutputError(exc.errno, f"cannot write to the output folder {out}: {exc.strerror}") from None
    _HELD[key] = lock
    try:
        yield out
    finally:
        del _HELD[key]
        lock.close()


@contextmanager
def replacing(path: Path):
    """Yield a temporary name beside ``path``; once the block has written it, rename it to
    ``path``. A kill leaves the old file or the new one, never half of one."""
    tmp = path.with_name(path.name + ".tmp")
    yield tmp
    tmp.replace(path)


def write_atomic(path: Path, text: str) -> None:
    with replacing(path) as tmp:
        tmp.write_text(text)


def save_figure(fig, path: Path, dpi: int) -> None:
    with replacing(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format=path.suffix.lstrip("."))
