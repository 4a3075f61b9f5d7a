"""The one way the tools write a file: never over an input, never half-written.

Every command checks its outputs before it starts working (`check_output`): an output
that is one of its inputs (the same file, however it is spelt: a link, ``./``, ``..``),
that is not a regular file (a folder, ``/dev/full``, a pipe), whose folder is missing or
cannot be written, or whose name is too long, is refused in one line that names the
file and the fix. Writing (`atomic_write`) goes to a temporary file in the target's own
folder that is renamed over the target only when everything was written: a full disk
or any other failure leaves the old file, if any, as it was.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import IO, Any


class OutputError(ValueError):
    """An output that cannot or must not be written: the message names it and the fix."""


def _same_file(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:  # one does not exist (yet): compare where they would be
        return a.resolve() == b.resolve()


def _inputs(inputs: Iterable[str | Path | None]) -> list[Path]:
    files: list[Path] = []
    for item in inputs:
        if item is None:
            continue
        path = Path(item)
        if path.is_dir():  # a folder given as input: every file in it is an input
            files.extend(p for p in path.rglob("*") if p.is_file())
        else:
            files.append(path)
    return files


def check_output(path: str | Path, inputs: Iterable[str | Path | None] = ()) -> Path:
    """Refuses, before any work, an output that would destroy an input or cannot be written.

    Args:
        path: the file to be written.
        inputs: the files (or folders of files) the command reads.

    Returns:
        `path` as a Path.

    Raises:
        OutputError: the output is an input, not a regular file, in a missing or
            read-only folder, or has a name too long for its file system.
    """
    path = Path(path)
    folder = path.parent
    longest = 255
    if folder.is_dir():
        with contextlib.suppress(OSError, ValueError):
            longest = os.pathconf(folder, "PC_NAME_MAX")
    if len(os.fsencode(path.name)) > longest:
        raise OutputError(
            f"{path.name[:40]}...: a file name of {len(os.fsencode(path.name))} bytes; this file system takes "
            f"at most {longest}: choose a shorter name"
        )
    for source in _inputs(inputs):
        if _same_file(path, source):
            raise OutputError(
                f"{path}: this output is the input {source}; writing it would destroy the input: "
                "choose another output name (-o)"
            )
    if path.exists() and not path.is_file():
        raise OutputError(f"{path}: not a regular file (a folder, a device or a pipe); give a file name with -o")
    if not folder.is_dir():
        raise OutputError(
            f"{path}: the folder {folder} does not exist; create it (mkdir -p {folder}) or choose another"
        )
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f"{path}: the folder {folder} cannot be written (permission denied); choose another")
    if path.exists() and not os.access(path, os.W_OK):
        raise OutputError(f"{path}: the file is read-only (permission denied); choose another name or make it writable")
    return path


def check_outputs(paths: Iterable[str | Path | None], inputs: Iterable[str | Path | None] = ()) -> None:
    """`check_output` for each output given (None: not asked for); outputs must differ too."""
    sources = list(inputs)
    seen: list[Path] = []
    for path in paths:
        if path is None:
            continue
        check_output(path, [*sources, *seen])
        seen.append(Path(path))


@contextlib.contextmanager
def atomic_write(path: str | Path, binary: bool = False) -> Iterator[IO[Any]]:
    """A handle on a temporary file in `path`'s folder, renamed to `path` when the block
    ends without an error; on any error the temporary file is removed and `path` is
    left as it was.

    Raises:
        OutputError: `path` cannot be written (see `check_output`), or writing failed
            (disk full, ...); nothing was changed.
    """
    path = check_output(path)
    try:
        descriptor, temporary = tempfile.mkstemp(dir=path.parent, prefix=".laban-", suffix=".tmp")
    except OSError as error:
        raise OutputError(f"{path}: cannot be written ({error.strerror}); choose another place") from error
    try:
        mode = "wb" if binary else "w"
        encoding = None if binary else "utf-8"
        newline = None if binary else "\n"
        with os.fdopen(descriptor, mode, encoding=encoding, newline=newline) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)
        os.replace(temporary, path)
    except OSError as error:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise OutputError(
            f"{path}: writing failed ({error.strerror}); nothing was changed: free some space or choose another place"
        ) from error
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise


def write_text(path: str | Path, text: str) -> Path:
    """Writes `text` (UTF-8, \\n line ends) to `path` atomically (see `atomic_write`)."""
    with atomic_write(path) as handle:
        handle.write(text)
    return Path(path)
