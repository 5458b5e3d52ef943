"""Sweeps: many runs of one base scenario over a grid and/or random draws of its fields.

A :class:`SweepSpec` is a base :class:`~sptoc.scenarios.Scenario` (a named scenario's first
run, with any overrides), a grid (``field -> values``; the runs are their product) and random
draws (``field -> uniform(lo, hi)``, or uniform on the integers lo..hi, ``n`` of them from
``numpy.random.default_rng(seed)``).
With both, every grid point runs the same ``n`` draws (common random numbers: two controllers
of a grid meet the same steps and model errors). :func:`tasks` expands a spec into
:class:`Task` values (in a fixed order: grid points in the order given, the last field fastest,
then the draws), :func:`run_task` runs one into a :class:`Row` (its varied inputs and its
metrics, no trajectory unless ``keep_trajectories``), and :func:`run_sweep` runs them all on an
executor of :mod:`sptoc.executor` (a local process pool, or Dask). The same spec gives the same
rows, whatever the executor.

Fields: every field of :class:`~sptoc.scenarios.Scenario` but its bookkeeping (name, label,
description, sweep), parsed by the field's own type (so a field added to Scenario can be swept
at once), and ``readings.NAME`` for each reading of :mod:`sptoc.readings`. Random draws are for
float fields. A spec file (TOML) says the same as the command line::

    scenario = "sptoc-3v"             # the base (its first run)
    n = 1000                          # draws
    seed = 1
    [base]                            # overrides of the base's fields
    duration = 130.0
    [grid]
    controller = ["sptoc", "mc-adrc"]
    [random]
    step_deg = "uniform:5:90"         # or "integers:5:90": whole degrees 5, 6, ..., 90

Specs shipped with the package (``sptoc/specs/``, :func:`bundled_specs`) are given by name.
"""

from __future__ import annotations

import csv
import io
import math
import tomllib
from dataclasses import dataclass, field, fields
from importlib import resources
from pathlib import Path

import numpy as np

from sptoc.errors import InputError
from sptoc.readings import CHOICES, Readings
from sptoc.results import METRIC_KEYS
from sptoc.scenarios import Scenario, get_scenario

#: Scenario fields that are bookkeeping, not inputs of a run.
_NOT_SWEPT = ("name", "label", "description", "sweep", "readings")
#: Prefix of a reading's field name.
READING = "readings."
#: Above this many runs a sweep needs ``yes=True`` (``--yes``).
MAX_RUNS_UNASKED = 1_000_000
#: The metrics of a row (those of :meth:`sptoc.results.Result.metrics`, degrees and seconds).
METRICS = METRIC_KEYS


def _kinds() -> dict[str, str]:
    """Sweepable field -> its type as annotated (``float``, ``float | None``, ``bool``, ...)."""
    out = {f.name: str(f.type) for f in fields(Scenario) if f.name not in _NOT_SWEPT}
    out.update({READING + f.name: "reading" for f in fields(Readings)})
    return out


FIELDS = _kinds()


def _kind(name: str) -> str:
    if name not in FIELDS:
        raise InputError(
            f"unknown sweep field {name!r}; choose one of: {', '.join(sorted(FIELDS))}"
        )
    return FIELDS[name]


def parse_value(name: str, value):
    """``value`` (text from the command line, or a TOML value) as field ``name`` takes it.

    Parameters
    ----------
    name : str
        A field of :data:`FIELDS` or ``readings.NAME``.
    value : str, bool, int or float
        The value as given.

    Returns
    -------
    object
        The value in the field's type (a reading's choice, None for ``none`` where the field
        allows it, a bool, an int, a finite float or a string).

    Raises
    ------
    InputError
        An unknown field, or a value the field cannot take (the message names both).
    """
    kind = _kind(name)
    text = value.strip() if isinstance(value, str) else None
    try:
        if kind == "reading":
            key = name.removeprefix(READING)
            if value not in CHOICES[key]:
                raise ValueError(f"choose one of {', '.join(CHOICES[key])}")
            return value
        if kind.endswith("| None") and text is not None and text.lower() == "none":
            return None
        if kind.startswith("bool"):
            if isinstance(value, bool):
                return value
            if text is not None and text.lower() in ("true", "false", "yes", "no", "1", "0"):
                return text.lower() in ("true", "yes", "1")
            raise ValueError("expected true or false")
        if kind.startswith("int"):
            if isinstance(value, bool) or not float(value).is_integer():
                raise ValueError("expected an integer")
            return int(float(value))
        if kind.startswith("float"):
            if isinstance(value, bool):
                raise ValueError("expected a number")
            x = float(value)
            if not math.isfinite(x):
                raise ValueError("expected a finite number")
            return x
        return str(value)
    except (TypeError, ValueError) as exc:
        raise InputError(f"sweep field {name} = {value!r}: {exc}") from None


@dataclass(frozen=True)
class Uniform:
    """A field drawn uniformly in [lo, hi) (``uniform:LO:HI``), or, with ``integers``, uniformly
    among the integers lo, lo + 1, ..., hi (``integers:LO:HI``: a lattice, e.g. whole degrees of
    step, each of which can have its own optimum)."""

    field: str
    lo: float
    hi: float
    integers: bool = False

    @classmethod
    def parse(cls, name: str, text: str) -> Uniform:
        """``uniform:LO:HI`` or ``integers:LO:HI`` for float field ``name``.

        Parameters
        ----------
        name : str
            A number field of :data:`FIELDS`.
        text : str
            ``uniform:LO:HI`` or ``integers:LO:HI`` (whole LO and HI), LO < HI.

        Returns
        -------
        Uniform
            The draw.

        Raises
        ------
        InputError
            A field that is not a number, another form, an empty range.
        """
        if not _kind(name).startswith("float"):
            raise InputError(f"--random {name}: only number fields are drawn, {name} is not one")
        kind, *bounds = str(text).split(":")
        if kind not in ("uniform", "integers") or len(bounds) != 2:
            raise InputError(f"--random {name}={text!r}: expected uniform:LO:HI or integers:LO:HI")
        lo, hi = (parse_value(name, b) for b in bounds)
        if not lo < hi:
            raise InputError(f"--random {name}={text!r}: empty range (need LO < HI)")
        if kind == "integers" and not (float(lo).is_integer() and float(hi).is_integer()):
            raise InputError(f"--random {name}={text!r}: integers:LO:HI needs whole LO and HI")
        return cls(name, lo, hi, kind == "integers")

    def draw(self, u: np.ndarray) -> np.ndarray:
        """The values for uniform numbers ``u`` in [0, 1).

        Parameters
        ----------
        u : numpy.ndarray
            Uniform draws in [0, 1).

        Returns
        -------
        numpy.ndarray
            LO + (HI - LO) u, or with ``integers`` the whole numbers LO..HI, each with
            probability 1 / (HI - LO + 1).
        """
        if self.integers:
            return self.lo + np.floor((self.hi - self.lo + 1.0) * u)
        return self.lo + (self.hi - self.lo) * u

    def __str__(self) -> str:
        return f"{'integers' if self.integers else 'uniform'}:{self.lo!r}:{self.hi!r}"


@dataclass(frozen=True)
class SweepSpec:
    base: Scenario
    grid: tuple[tuple[str, tuple], ...] = ()  # (field, values), the product is run
    random: tuple[Uniform, ...] = ()
    n: int = 1  # draws (with ``random``)
    seed: int = 0
    path: str = "fast"  # simulation path of every run (sptoc.simulation.PATHS)
    keep_trajectories: bool = False

    @property
    def count(self) -> int:
        return math.prod(len(v) for _, v in self.grid) * (self.n if self.random else 1)

    def check(self, yes: bool = False) -> SweepSpec:
        """Raise InputError on an unknown field, an empty grid, a bad count or seed.

        Parameters
        ----------
        yes : bool
            Allow more than :data:`MAX_RUNS_UNASKED` runs (``--yes``).

        Returns
        -------
        SweepSpec
            ``self``, unchanged.

        Raises
        ------
        InputError
            An unknown field, an empty grid axis, a negative or non-integer seed, ``n`` < 1,
            or too many runs without ``yes``.
        """
        for name, values in self.grid:
            _kind(name)
            if not values:
                raise InputError(f"--grid {name}: empty list of values")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise InputError(f"seed must be a non-negative integer, got {self.seed!r}")
        if isinstance(self.n, bool) or not isinstance(self.n, int) or self.n < 1:
            raise InputError(f"n must be a positive integer, got {self.n!r}")
        if self.count > MAX_RUNS_UNASKED and not yes:
            raise InputError(
                f"the sweep has {self.count:,} runs, more than {MAX_RUNS_UNASKED:,}: "
                "give --yes to run it anyway"
            )
        return self

    def to_dict(self) -> dict:
        """JSON-ready: what identifies the sweep (a resumed sweep must match it)."""
        return {
            "base": self.base.to_dict(),
            "grid": {k: list(v) for k, v in self.grid},
            "random": {u.field: str(u) for u in self.random},
            "n": self.n,
            "seed": self.seed,
            "path": self.path,
            "keep_trajectories": self.keep_trajectories,
        }


@dataclass(frozen=True)
class Task:
    """One run of a sweep: its index, its varied inputs, the scenario they make."""

    index: int
    inputs: tuple[tuple[str, object], ...]
    scenario: Scenario
    path: str = "fast"
    keep_trajectory: bool = False


@dataclass(frozen=True)
class Row:
    """One run's result: its varied inputs, its metrics, why a metric is undefined."""

    index: int
    inputs: dict
    metrics: dict
    undefined: dict = field(default_factory=dict)
    trajectory: dict | None = None  # report columns (degrees), only when asked for

    def to_dict(self) -> dict:
        out = {"run": self.index, **self.inputs, **self.metrics, "undefined": self.undefined}
        if self.trajectory is not None:
            out["trajectory"] = self.trajectory
        return out


def with_fields(base: Scenario, values: dict) -> Scenario:
    """``base`` with the fields of ``values`` (``readings.NAME`` too) replaced.

    Parameters
    ----------
    base : Scenario
        The base run.
    values : dict
        Field -> value (parsed, :func:`parse_value`).

    Returns
    -------
    Scenario
        A new scenario (not checked: :meth:`Scenario.check`).
    """
    plain = {k: v for k, v in values.items() if not k.startswith(READING)}
    reads = {k.removeprefix(READING): v for k, v in values.items() if k.startswith(READING)}
    if reads:
        plain["readings"] = base.readings.with_(**reads)
    return base.with_(**plain)


def points(spec: SweepSpec) -> list[tuple]:
    """The grid's points (values in the grid's field order), the last field fastest.

    Parameters
    ----------
    spec : SweepSpec
        The sweep.

    Returns
    -------
    list of tuple
        One tuple of values per point; ``[()]`` without a grid.
    """
    out = [()]
    for _, values in spec.grid:
        out = [p + (v,) for p in out for v in values]
    return out


def tasks(spec: SweepSpec) -> list[Task]:
    """The runs of a spec, in order, each scenario checked.

    Every grid point runs the same ``n`` draws of ``numpy.random.default_rng(spec.seed)``.

    Parameters
    ----------
    spec : SweepSpec
        The sweep.

    Returns
    -------
    list of Task
        Indexed 0.. in order: grid points (:func:`points`) outside, draws inside.

    Raises
    ------
    InputError
        A run whose scenario does not check (the message names the run and its inputs).
    """
    names = [k for k, _ in spec.grid]
    draws: np.ndarray = np.empty((1, 0))
    if spec.random:
        u = np.random.default_rng(spec.seed).random((spec.n, len(spec.random)))
        draws = np.stack([r.draw(u[:, i]) for i, r in enumerate(spec.random)], axis=1)
    out = []
    for point in points(spec):
        for draw in draws:
            inputs = {**dict(zip(names, point, strict=True))}
            inputs.update({u.field: float(x) for u, x in zip(spec.random, draw, strict=True)})
            i = len(out)
            try:
                sc = with_fields(spec.base, inputs).with_(label=f"run {i}").check()
            except InputError as exc:
                raise InputError(f"sweep run {i} ({_text(inputs)}): {exc}") from None
            out.append(Task(i, tuple(inputs.items()), sc, spec.path, spec.keep_trajectories))
    return out


def _text(inputs: dict) -> str:
    return ", ".join(f"{k}={v}" for k, v in inputs.items()) or "the base"


def run_task(task: Task) -> Row:
    """Simulate one task: its Row (metrics of :meth:`sptoc.results.Result.metrics`).

    A pure function of ``task`` (the executors run it on their workers).

    Parameters
    ----------
    task : Task
        One run of :func:`tasks`.

    Returns
    -------
    Row
        Its index, inputs, the :data:`METRICS`, ``undefined`` and, when the task keeps it, its
        trajectory (the result's columns as lists).
    """
    from sptoc.simulation import simulate

    res = simulate(task.scenario, task.path)
    m = res.metrics()
    undefined = m.pop("undefined")
    traj = None
    if task.keep_trajectory:
        traj = {k: np.asarray(v).tolist() for k, v in res.columns().items()}
    return Row(task.index, dict(task.inputs), {k: m[k] for k in METRICS}, undefined, traj)


def run_sweep(spec: SweepSpec, executor=None, done: dict | None = None, on_batch=None) -> list:
    """The rows (dicts, in run order) of every run of ``spec``.

    ``executor``: one of :mod:`sptoc.executor` (default: this process). ``done``: rows already
    computed, by run index (a resumed sweep: they are not run again). ``on_batch(rows, n_done,
    n_total)``: called after each batch (:func:`batch_size` runs) with every row so far (the CLI
    writes them, atomically). The next batch is handed out (the executor's ``imap``) before a
    batch's rows are read, so the workers go on while the rows are written and none waits for
    the slowest at a batch's end; at most two batches are in flight.

    Parameters
    ----------
    spec : SweepSpec
        The sweep (checked here, any count allowed).
    executor : optional
        An executor of :mod:`sptoc.executor`; a one-process local pool when None.
    done : dict, optional
        Rows already computed, by run index.
    on_batch : callable, optional
        ``on_batch(rows, n_done, n_total)`` after each batch.

    Returns
    -------
    list of dict
        Every run's row (:meth:`Row.to_dict`), in run order.
    """
    from sptoc.executor import LocalExecutor

    spec.check(yes=True)
    todo = tasks(spec)
    rows = dict(done or {})
    pending = [t for t in todo if t.index not in rows]
    ex = executor if executor is not None else LocalExecutor(1)
    if getattr(ex, "inherits", False) and pending:
        firsts = first_of_each_point(pending, len(todo) // len(points(spec)))
        for task in firsts[: max(1, len(pending) // (WARM_SHARE * ex.workers))]:
            rows[task.index] = run_task(task).to_dict()
            pending.remove(task)
    size = batch_size(len(pending), ex.workers)
    batches = [pending[start : start + size] for start in range(0, len(pending), size)]
    running = ex.imap(run_task, batches[0]) if batches else iter(())
    for k in range(len(batches)):
        current = running
        if k + 1 < len(batches):  # the next batch handed out before this one is read
            running = ex.imap(run_task, batches[k + 1])
        for row in current:
            rows[row.index] = row.to_dict()
        if on_batch is not None:
            on_batch([rows[i] for i in sorted(rows)], len(rows), len(todo))
    return [rows[t.index] for t in todo]


#: A sweep on a local pool runs at most one run in WARM_SHARE x workers in this process first.
WARM_SHARE = 8


def first_of_each_point(pending: list[Task], per_point: int) -> list[Task]:
    """The first pending run of each grid point (``per_point`` runs each, in order). A sweep on
    a local pool runs them in this process first (at most one in :data:`WARM_SHARE` x workers,
    so that a grid of single runs stays parallel): it builds the compiled loop of every program
    structure a grid point can change (controller, plant, readings...) once, and the workers,
    forked after it, inherit what it built instead of each building it again.

    Parameters
    ----------
    pending : list of Task
        The runs still to do, in order.
    per_point : int
        Runs per grid point (the draws).

    Returns
    -------
    list of Task
        The first pending task of each point that has one, in order.
    """
    seen, out = set(), []
    for task in pending:
        if task.index // per_point not in seen:
            seen.add(task.index // per_point)
            out.append(task)
    return out


def batch_size(pending: int, workers: int) -> int:
    """Runs per batch (results are written after each): at least 8 per worker, and at most 50
    batches in a sweep (each batch rewrites the whole result file).

    Parameters
    ----------
    pending : int
        Runs to do.
    workers : int
        The executor's workers.

    Returns
    -------
    int
        max(8 workers, ceil(pending / 50), 1).
    """
    return max(8 * workers, -(-pending // 50), 1)


def to_csv(rows: list[dict]) -> str:
    """The rows as CSV: one column per input and metric (empty: undefined), ``undefined``
    naming the undefined metrics (``;``-separated); trajectories are left out.

    Parameters
    ----------
    rows : list of dict
        Rows of :func:`run_sweep`.

    Returns
    -------
    str
        The CSV text, a header line first (columns in order of first appearance).
    """
    cols: list[str] = []
    for r in rows:
        cols += [k for k in r if k not in cols and k != "trajectory"]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for r in rows:
        w.writerow(_cell(r.get(k)) for k in cols)
    return buf.getvalue()


def _cell(v) -> str:
    if v is None:
        return ""
    if isinstance(v, dict):
        return ";".join(v)
    if isinstance(v, float):
        return repr(v)
    return str(v)


def bundled_specs() -> list[str]:
    """The names of the spec files shipped in ``sptoc/specs/`` (``--spec NAME``).

    Returns
    -------
    list of str
        Sorted, without ``.toml``.
    """
    files = (resources.files("sptoc") / "specs").iterdir()
    return sorted(p.name[:-5] for p in files if p.name.endswith(".toml"))


def spec_text(name_or_file) -> tuple[str, str]:
    """(TOML text, where it is from) of a spec: a bundled spec by name, else a file.

    Parameters
    ----------
    name_or_file : str or Path
        A name of :func:`bundled_specs` or a file's path.

    Returns
    -------
    tuple of (str, str)
        The text and ``name_or_file`` as text.

    Raises
    ------
    InputError
        A file that cannot be read (the message lists the bundled specs).
    """
    name = str(name_or_file)
    if name in bundled_specs():
        return (resources.files("sptoc") / "specs" / f"{name}.toml").read_text("utf-8"), name
    try:
        return Path(name).read_text(encoding="utf-8"), name
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(
            f"--spec {name}: cannot read it as TOML ({exc}); give a file or one of the "
            f"bundled specs: {', '.join(bundled_specs())}"
        ) from None


def spec_from_toml(spec_file, **overrides) -> SweepSpec:
    """A spec (see the module doc): a bundled spec's name (:func:`bundled_specs`) or a TOML
    file; ``overrides`` (path, keep_trajectories, n, seed) win over the file's.

    Parameters
    ----------
    spec_file : str or Path
        As :func:`spec_text`.
    **overrides
        Fields of :class:`SweepSpec` (``path``, ``keep_trajectories``, ``n``, ``seed``).

    Returns
    -------
    SweepSpec
        The spec (not checked: :meth:`SweepSpec.check`).

    Raises
    ------
    InputError
        Unreadable TOML, an unknown key, a grid entry that is not a list, a bad value.
    """
    text, where = spec_text(spec_file)
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"--spec {where}: cannot read it as TOML ({exc})") from None
    unknown = sorted(set(doc) - {"scenario", "base", "grid", "random", "n", "seed"})
    if unknown:
        raise InputError(f"--spec {where}: unknown key {unknown[0]!r}")
    base = get_scenario(doc.get("scenario", "sptoc-3v")).with_(sweep=())
    base = with_fields(base, {k: parse_value(k, v) for k, v in doc.get("base", {}).items()})
    grid = []
    for k, v in doc.get("grid", {}).items():
        if not isinstance(v, list):
            raise InputError(f"--spec {where}: grid.{k} must be a list of values")
        grid.append((k, tuple(parse_value(k, x) for x in v)))
    rand = tuple(Uniform.parse(k, v) for k, v in doc.get("random", {}).items())
    fixed = {"n": doc.get("n", 1), "seed": doc.get("seed", 0), **overrides}
    return SweepSpec(base, tuple(grid), rand, **fixed)


def load_rows(path: Path, spec: SweepSpec) -> dict:
    """The finished rows of an earlier run of the same ``spec`` in ``path`` (runs.json), by
    run index; {} if there is none.

    Parameters
    ----------
    path : Path
        The sweep's ``runs.json``.
    spec : SweepSpec
        The sweep about to run; the file's ``spec`` must equal :meth:`SweepSpec.to_dict`.

    Returns
    -------
    dict
        Run index -> row.

    Raises
    ------
    InputError
        A file that is not a sweep's ``runs.json``, or holds another sweep.
    """
    import json

    if not path.exists():
        return {}
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise InputError(f"{path}: not a sweep's runs.json ({exc}); remove it") from None
    if doc.get("spec") != spec.to_dict():
        raise InputError(
            f"{path} holds another sweep (its spec differs); choose another --out or remove it"
        )
    return {r["run"]: r for r in doc.get("runs", [])}


__all__ = [
    "FIELDS",
    "METRICS",
    "Row",
    "SweepSpec",
    "Task",
    "Uniform",
    "bundled_specs",
    "load_rows",
    "parse_value",
    "run_sweep",
    "run_task",
    "spec_from_toml",
    "tasks",
    "to_csv",
    "with_fields",
]
