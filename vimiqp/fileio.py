"""Every file vimiqp writes goes through ``atomic_path``: a reader (or a crash) never sees a
half-written file, and a failed write leaves nothing behind.

The temporary file is a sibling with the same suffix (writers such as matplotlib pick the
format by it), created exclusively so two writers cannot share it; the finished file gets
mode 0644 (plans and pictures are read by other tools and users).
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

__all__ = ["atomic_path", "write_json_atomic", "write_text_atomic"]

FILE_MODE = 0o644


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary sibling of ``path`` to write; on success it replaces ``path``.

    The parent folder is created. On any exception (KeyboardInterrupt included) the
    temporary file is removed and ``path`` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
    tmp.touch(mode=FILE_MODE, exist_ok=False)
    try:
        yield tmp
        os.chmod(tmp, FILE_MODE)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text_atomic(text: str, path: str | Path) -> Path:
    """Write ``text`` (UTF-8, newlines as given) atomically; return the path."""
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
    return Path(path)


def write_json_atomic(data: Any, path: str | Path) -> Path:
    """Write ``data`` as indented JSON (no NaN; numpy arrays as lists) atomically."""
    text = json.dumps(data, indent=1, allow_nan=False, default=_json_default) + "\n"
    return write_text_atomic(text, path)


def _json_default(value: Any) -> Any:
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")
