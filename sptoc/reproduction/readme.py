"""The README's front-page block: Table 8 beside the paper's and the headline gap to the optimum,
between two markers, and the front-page figure (Fig. 14) in ``docs/`` beside the README.

:func:`check` runs before the reproduction (the file, its markers and the figure's folder), so a
bad target fails in the first second, not after the run; :func:`rewrite` (the new text; the
CLI writes it) refuses a report without the optimum: the block is about the gap to it.
"""

from __future__ import annotations

from pathlib import Path

from sptoc.errors import InputError
from sptoc.reproduction.markdown import table8_markdown, volts
from sptoc.reproduction.records import Report

BEGIN = "<!-- sptoc reproduce --readme: begin (generated, do not edit) -->"
END = "<!-- sptoc reproduce --readme: end -->"
#: The figure the README shows, copied from the run into ``docs/`` beside the README.
FIGURE = "fig14_sptoc_3v.png"


def block(rep: Report) -> str:
    """The generated block, markers included.

    Parameters
    ----------
    rep : Report
        The run; its Table 8 rows with a ratio to the optimum give the headline gap.

    Returns
    -------
    str
        :data:`BEGIN`, Table 8 beside the paper's and the optimum, the headline gap (when the
        run has the optimum), :data:`END`; no final newline.
    """
    t8 = rep.table8
    sp = [r for r in t8 if r.controller == "sptoc" and r.ratio_to_optimal is not None]
    lines = [BEGIN, "", table8_markdown(t8), ""]
    if sp:
        worst = max(sp, key=lambda r: r.ratio_to_optimal)
        best = min(sp, key=lambda r: r.ratio_to_optimal)
        lines.append(
            f"**Headline gap.** SPTOC's 2 % adjusting time is {best.ratio_to_optimal:.3f}x to "
            f"{worst.ratio_to_optimal:.3f}x the minimum achievable on the same WL-3 model "
            f"({best.volt:g} V and {worst.volt:g} V); MC-ADRC's is "
            + ", ".join(
                f"{r.ratio_to_optimal:.3f}x"
                for r in t8
                if r.controller == "mc-adrc" and r.ratio_to_optimal is not None
            )
            + f" at {', '.join(f'{v:g}' for v in volts(t8))} V."
        )
        lines.append("")
    lines.append(END)
    return "\n".join(lines)


def _span(path: Path, text: str) -> tuple[int, int]:
    """Where the block stands in ``text`` (InputError naming the file and the missing marker)."""
    i = text.find(BEGIN)
    j = text.find(END, max(i, 0))
    if i < 0 or j < 0:
        missing = BEGIN if i < 0 else END
        where = "" if i < 0 else " after the begin marker"
        raise InputError(
            f"--readme {path}: the marker {missing!r} is missing{where}; the README needs the "
            f"generated block (a line {BEGIN!r}, then a line {END!r})"
        )
    return i, j


def figure_path(path: Path) -> Path:
    """Where the front-page figure of the README ``path`` goes.

    Parameters
    ----------
    path : Path
        The README.

    Returns
    -------
    Path
        ``docs/`` beside it, :data:`FIGURE`.
    """
    return Path(path).parent / "docs" / FIGURE


def check(path: Path) -> None:
    """Before the run: ``path`` is a readable text file with both markers in order, and the
    folder of the front-page figure (``docs/`` beside it) exists.

    Parameters
    ----------
    path : Path
        The README given with ``--readme``.

    Raises
    ------
    InputError
        No such file, an unreadable one, a missing or misplaced marker, no ``docs/`` folder.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"--readme {path}: no such file (give the README to update)")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"--readme {path}: cannot be read ({exc})") from None
    _span(path, text)
    docs = figure_path(path).parent
    if not docs.is_dir():
        raise InputError(f"--readme {path}: no folder {docs} for the front-page figure {FIGURE}")


def rewrite(path: Path, text: str, rep: Report) -> str:
    """The README ``text`` (of file ``path``) with its block replaced by this run's numbers. A
    run without the optimum is refused.

    Parameters
    ----------
    path : Path
        The README (for the messages).
    text : str
        Its text.
    rep : Report
        The run.

    Returns
    -------
    str
        ``text`` with everything from :data:`BEGIN` to :data:`END` replaced by :func:`block`;
        the rest byte for byte (rewriting the result again changes nothing).

    Raises
    ------
    InputError
        A run without the optimum, or a text without both markers.
    """
    if rep.optimum is None:
        raise InputError(
            f"--readme {path}: this run has no optimum (--no-optimum); the README's block "
            "states the gap to it, so it is not rewritten"
        )
    i, j = _span(path, text)
    return text[:i] + block(rep) + text[j + len(END) :]
