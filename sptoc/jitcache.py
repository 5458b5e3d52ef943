"""The disk cache of the compiled closed loop's programs: one shared library per C source.

A compiled program (:func:`sptoc.jitsource.loop_source`, compiled by
:func:`sptoc.ccompiler.compile_shared`) is kept in :func:`cache_dir` under the sha256 of its C
source, the compiler's path and :data:`sptoc.ccompiler.CFLAGS`, so a new process (every ``sptoc
simulate``) loads the program an earlier one compiled instead of compiling it again; another
source, compiler or flag is another file. The library is written to a temporary name and
renamed into place, so processes sharing the cache never load a half-written file; a cache
that cannot be written is skipped (the library compiled in the caller's folder serves).
"""

from __future__ import annotations

import hashlib
import os
import shutil
from pathlib import Path

from sptoc import ccompiler


def cache_dir() -> Path | None:
    """The folder of the compiled programs.

    Returns
    -------
    Path or None
        ``$SPTOC_CACHE_DIR`` when set (None when it is set empty: no disk cache), else
        ``$XDG_CACHE_HOME/sptoc``, else ``~/.cache/sptoc``.
    """
    given = os.environ.get("SPTOC_CACHE_DIR")
    if given is not None:
        return Path(given) if given else None
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "sptoc"


def library(source: str, workdir: Path, disk: bool = True) -> Path:
    """A C source compiled into a shared library, from the disk cache when it is there.

    Parameters
    ----------
    source : str
        The C text.
    workdir : Path
        A folder for the source and the library as compiled (the caller removes it).
    disk : bool
        Read and fill the disk cache (:func:`cache_dir`); False compiles in ``workdir`` only.

    Returns
    -------
    Path
        The library: in the disk cache, or in ``workdir`` when the cache is off or cannot be
        written.

    Raises
    ------
    RuntimeError
        Without a C compiler, or when compiling fails (:func:`sptoc.ccompiler.compile_shared`).
    """
    cc = ccompiler.compiler()
    if cc is None:
        raise RuntimeError("no C compiler (cc or gcc) on PATH")
    key = hashlib.sha256("\0".join([source, cc, *ccompiler.CFLAGS]).encode()).hexdigest()
    cache = cache_dir() if disk else None
    kept = None if cache is None else cache / f"sptoc_roll_{key[:32]}.so"
    if kept is not None and kept.is_file():
        return kept
    src, lib = workdir / "sptoc_roll.c", workdir / "sptoc_roll.so"
    src.write_text(source)
    ccompiler.compile_shared([src], lib)
    if kept is not None:
        try:
            cache.mkdir(parents=True, exist_ok=True)
            part = cache / f".{kept.name}.{os.getpid()}"
            shutil.copyfile(lib, part)
            os.replace(part, kept)
            lib = kept
        except OSError:  # a cache that cannot be written: the temporary build serves this run
            pass
    return lib
