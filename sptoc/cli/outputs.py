"""Every file a command writes: its path checked before the work, its content written atomically.

The contract, for every output option of every command (``--json``, ``--csv``, ``--npz``,
``--plot``, ``--out``, ...):

- the path is checked when the options are parsed, before any work: its folder exists, is a
  folder and is writable (a file is created and removed there to be sure), the path is not a
  folder, and its extension is one the writer knows (:data:`FORMATS`). Folders are never created
  silently, except the last one of an output folder (:func:`output_dir`);
- ``-`` is stdout for a text format (JSON, CSV) and refused where it cannot be (NPZ, images);
- a file is written to a temporary file in the same folder and moved into place with
  ``os.replace``: an error or Ctrl-C never leaves half a file, nor clobbers the old one.

Use in a command module::

    from sptoc.cli import outputs

    def add_arguments(p):
        outputs.add_argument(p, "--json", "json", "write the result as JSON to FILE")

    def run(args):                        # args.json is an Output or None
        ...
        outputs.write_text(args.json, text)           # or:
        outputs.write_with(args.csv, result.to_csv)   # any writer(path) of a lower layer

An output folder (``reproduce --out DIR``): ``outputs.add_dir_argument`` and
``with outputs.staged_dir(args.out) as tmp: write_everything(tmp)``: the files appear in DIR
only when all of them are written.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import signal
import sys
import tempfile
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

from sptoc.errors import InputError


@dataclass(frozen=True)
class Format:
    """What a writer writes: its extensions (the first is the suggestion) and whether it is
    text (then ``-`` may mean stdout)."""

    extensions: tuple[str, ...]
    text: bool


#: writer kind -> the files it writes. Plots go through matplotlib, which infers the format
#: from the extension.
FORMATS: dict[str, Format] = {
    "json": Format((".json",), text=True),
    "csv": Format((".csv",), text=True),
    "markdown": Format((".md",), text=True),
    "npz": Format((".npz",), text=False),
    "plot": Format((".png", ".svg", ".pdf"), text=False),
}


@dataclass(frozen=True)
class Output:
    """A checked output: ``path`` None means stdout."""

    option: str
    kind: str
    path: Path | None

    @property
    def stdout(self) -> bool:
        return self.path is None

    def numbered(self, i: int, n: int) -> Output:
        """The i-th of n files (FILE-1.csv, FILE-2.csv, ...; n == 1: this one)."""
        if n == 1 or self.path is None:
            return self
        p = self.path
        return Output(self.option, self.kind, p.with_name(f"{p.stem}-{i}{p.suffix}"))

    def __str__(self) -> str:
        return "stdout" if self.path is None else str(self.path)


def _probe_folder(folder: Path, what: str) -> None:
    if not folder.exists():
        raise InputError(
            f"{what}: folder {str(folder)!r} does not exist; create it first "
            "(sptoc creates no folders for you)"
        )
    if not folder.is_dir():
        raise InputError(f"{what}: {str(folder)!r} is not a folder")
    try:
        fd, probe = tempfile.mkstemp(dir=folder, prefix=".sptoc-probe-")
    except OSError as exc:
        raise InputError(
            f"{what}: folder {str(folder)!r} is not writable ({exc.strerror})"
        ) from None
    os.close(fd)
    os.unlink(probe)


def _file(dest: str, kind: str) -> Path | None:
    """The path ``dest`` for a ``kind`` writer (None: stdout); InputError starting with dest."""
    fmt = FORMATS[kind]
    exts = ", ".join(fmt.extensions)
    if dest == "-":
        if not fmt.text:
            raise InputError(
                f"-: a {kind} file cannot go to stdout; give a file name ending in {exts}"
            )
        return None
    if not dest.strip():
        raise InputError(f"{dest!r}: empty file name; give a file name ending in {exts}")
    path = Path(dest)
    if path.is_dir():
        raise InputError(
            f"{dest}: is a folder; give a file name such as "
            f"{str(path / ('result' + fmt.extensions[0]))!r}"
        )
    if path.suffix.lower() not in fmt.extensions:
        raise InputError(
            f"{dest}: the {kind} writer writes {exts} files; "
            f"name the file e.g. {str(path.with_suffix(fmt.extensions[0]))!r}"
        )
    if path.exists() and not path.is_file():
        raise InputError(f"{dest}: exists and is not a regular file")
    _probe_folder(path.parent, dest)
    return path


def _folder(dest: str) -> Path:
    if not dest.strip():
        raise InputError(f"{dest!r}: empty folder name")
    path = Path(dest)
    if path.exists() and not path.is_dir():
        raise InputError(f"{dest}: is a file, not a folder; give a folder")
    _probe_folder(path if path.exists() else path.absolute().parent, dest)
    return path


def _named(option: str, fn: Callable, *args):
    try:
        return fn(*args)
    except InputError as exc:
        raise InputError(f"{option} {exc}") from None


def check(dest: str | None, option: str, kind: str) -> Output | None:
    """The checked output for ``dest`` (None: not asked for; '-': stdout); InputError naming
    ``option`` and ``dest``."""
    if dest is None:
        return None
    return Output(option, kind, _named(option, _file, dest, kind))


def output_dir(dest: str, option: str) -> Path:
    """A checked output folder: an existing writable folder, or a new one whose parent exists
    and is writable (it is created when the results are moved in, :func:`staged_dir`)."""
    return _named(option, _folder, dest)


def _argtype(fn: Callable) -> Callable[[str], object]:
    """An argparse type from ``fn(text)``; argparse names the option in its message."""

    def parse(text: str):
        try:
            return fn(text)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    return parse


def add_argument(p, option: str, kind: str, help: str, metavar: str = "FILE") -> None:
    """Add an output option whose value is parsed into a checked :class:`Output` (bad paths
    are refused when the options are parsed, before the work). The help gains the extensions
    and, for text formats, "'-' for stdout"."""
    fmt = FORMATS[kind]
    tail = ", or '-' for stdout" if fmt.text else ""
    p.add_argument(
        option,
        metavar=metavar,
        type=_argtype(lambda d: Output(option, kind, _file(d, kind))),
        help=f"{help} ({'/'.join(fmt.extensions)}{tail})",
    )


def add_dir_argument(p, option: str, default: str, help: str) -> None:
    """Add an output-folder option parsed by :func:`output_dir`."""
    p.add_argument(option, default=default, metavar="DIR", type=_argtype(_folder), help=help)


def one_stdout(*outs: Output | None) -> None:
    """Refuse two outputs on stdout (their texts would interleave)."""
    on = [o.option for o in outs if o is not None and o.stdout]
    if len(on) > 1:
        raise InputError(f"{' and '.join(on)} both ask for stdout ('-'); send one to a file")


def _mode(path: Path) -> int:
    if path.exists():
        return path.stat().st_mode & 0o777
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


@contextlib.contextmanager
def _sigint_held() -> Iterator[None]:
    """SIGINT held back (POSIX: delivered when the block ends) in the main thread, so that a
    Ctrl-C cannot fall between a file's creation and the code that owns its removal."""
    hold = getattr(signal, "pthread_sigmask", None)
    if hold is None or threading.current_thread() is not threading.main_thread():
        yield
        return
    hold(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        hold(signal.SIG_UNBLOCK, {signal.SIGINT})


@contextlib.contextmanager
def atomic(path: Path) -> Iterator[Path]:
    """A temporary path beside ``path`` (same extension) that replaces it on success; removed on
    any error or interrupt, leaving the old file untouched (a Ctrl-C while it is being made
    waits until it is owned: :func:`_sigint_held`)."""
    tmp = None
    try:
        with _sigint_held():  # a Ctrl-C held here is raised at the block's end, inside the try
            fd, name = tempfile.mkstemp(
                dir=path.parent, prefix=f".{path.stem}-", suffix=path.suffix
            )
            os.close(fd)
            tmp = Path(name)
        yield tmp
        os.chmod(tmp, _mode(path))
        os.replace(tmp, path)
    except BaseException:
        if tmp is not None:
            tmp.unlink(missing_ok=True)
        raise


def write_text(out: Output | None, text: str) -> None:
    """Write ``text`` to ``out`` (stdout or atomically to its file); None: nothing."""
    if out is None:
        return
    if out.stdout:
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    with atomic(out.path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def write_with(out: Output | None, writer: Callable[[Path], object]) -> None:
    """Let ``writer(path)`` write ``out`` (atomically; for stdout through a temporary file that
    is then copied out); None: nothing."""
    if out is None:
        return
    if out.stdout:
        with tempfile.TemporaryDirectory(prefix="sptoc-out-") as d:
            tmp = Path(d) / f"stdout{FORMATS[out.kind].extensions[0]}"
            writer(tmp)
            sys.stdout.write(tmp.read_text(encoding="utf-8"))
            sys.stdout.flush()
        return
    with atomic(out.path) as tmp:
        writer(tmp)


@contextlib.contextmanager
def staged_dir(path: Path) -> Iterator[Path]:
    """A temporary folder beside ``path``; on success its files are moved into ``path``
    (created if missing; each file by ``os.replace``), on any error or interrupt it is removed
    and ``path`` is left as it was."""
    parent = path.absolute().parent
    tmp = Path(tempfile.mkdtemp(dir=parent, prefix=f".{path.name}-"))
    try:
        yield tmp
        path.mkdir(exist_ok=True)
        for src in sorted(tmp.rglob("*")):
            dst = path / src.relative_to(tmp)
            if src.is_dir():
                dst.mkdir(exist_ok=True)
            else:
                os.replace(src, dst)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


__all__ = [
    "FORMATS",
    "Format",
    "Output",
    "add_argument",
    "add_dir_argument",
    "atomic",
    "check",
    "one_stdout",
    "output_dir",
    "staged_dir",
    "write_text",
    "write_with",
]
