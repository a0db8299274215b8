"""Writing output files atomically: a complete new file, the old file, or none.

Every command that writes a file (pictures, HTML views, MuJoCo models) writes to a temporary
file in the target's directory and renames it into place only once the writer has finished, so
an interrupted or failed write never leaves a truncated file under the name the user asked for,
nor a stray temporary file.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from os import PathLike
from pathlib import Path

__all__ = ["atomic_path", "atomic_write_bytes", "atomic_write_text"]


def _mode_for(target: Path) -> int:
    """Permissions of the new file: those of the file it replaces, else the umask's default."""
    try:
        return target.stat().st_mode & 0o7777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


@contextlib.contextmanager
def atomic_path(path: str | PathLike[str]) -> Iterator[Path]:
    """A temporary path to write, renamed to ``path`` when the block ends without an error.

    The temporary file is in the same directory as ``path`` (so the rename is atomic) and has
    the same suffix (so writers that pick the format from the extension pick the same one). If
    the block raises, including ``KeyboardInterrupt``, the temporary file is removed and
    ``path`` is left as it was.

    Parameters
    ----------
    path : str or path-like
        The file to create or replace.

    Yields
    ------
    Path
        The temporary file (it exists, empty) to write instead of ``path``.

    Raises
    ------
    OSError
        If the temporary file cannot be created or renamed (e.g. no such directory).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> folder = Path(tempfile.mkdtemp())
    >>> with atomic_path(folder / "out.txt") as tmp:
    ...     _ = tmp.write_text("complete")
    >>> (folder / "out.txt").read_text()
    'complete'
    >>> try:
    ...     with atomic_path(folder / "out.txt") as tmp:
    ...         _ = tmp.write_text("half")
    ...         raise RuntimeError("the writer failed")
    ... except RuntimeError:
    ...     pass
    >>> (folder / "out.txt").read_text(), sorted(p.name for p in folder.iterdir())
    ('complete', ['out.txt'])
    """
    target = Path(path)
    mode = _mode_for(target)
    handle, name = tempfile.mkstemp(
        dir=target.parent, prefix=f".{target.name}.", suffix=f".tmp{target.suffix}"
    )
    os.close(handle)
    temporary = Path(name)
    try:
        yield temporary
        os.chmod(temporary, mode)
        os.replace(temporary, target)
    except BaseException:
        with contextlib.suppress(OSError):
            temporary.unlink()
        raise


def atomic_write_bytes(path: str | PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (see :func:`atomic_path`).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> target = Path(tempfile.mkdtemp()) / "model.bin"
    >>> atomic_write_bytes(target, b"\\x00\\x01")
    >>> target.read_bytes()
    b'\\x00\\x01'
    """
    with atomic_path(path) as temporary, open(temporary, "wb") as stream:
        stream.write(data)
        stream.flush()
        os.fsync(stream.fileno())


def atomic_write_text(path: str | PathLike[str], text: str, encoding: str = "utf-8") -> None:
    """Write ``text`` to ``path`` atomically (see :func:`atomic_path`).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> target = Path(tempfile.mkdtemp()) / "model.xml"
    >>> atomic_write_text(target, "<mujoco/>")
    >>> target.read_text()
    '<mujoco/>'
    """
    atomic_write_bytes(path, text.encode(encoding))
