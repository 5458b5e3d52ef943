"""Reliability under faults: what a command does when it is killed, interrupted, doubled, fed a
damaged file, loses a worker or meets a full disk.

- a sweep killed with SIGKILL leaves no worker behind (each worker's pid checked 5 s after) and
  the same command resumes it to the rows of an uninterrupted sweep (computed here, in this
  process, by ``run_sweep`` of the same spec); so do a killed map, reproduction and Monte-Carlo
  study; the watchdog of platforms without PR_SET_PDEATHSIG ends an orphan;
- one writer per output folder (:mod:`sptoc.folderlock`): a second writer exits 2 naming the
  holder's pid, a lock left by a killed process is taken over;
- a truncated or foreign runs.json is refused (exit 2, the fix named) before any run;
- a Dask worker killed mid-sweep has its tasks recomputed (rows identical); a task that kills
  its worker every time is exit 4's RunAborted; a lost local worker is exit 4;
- SIGINT during each long command: exit 130, one line, the old files intact, no worker alive;
- a full disk (a write that fails with ENOSPC half-way): no half-written file, the old one
  intact, one line, exit 4.

The process checks read /proc (Linux). Sizes are reduced: a sweep of 300 runs of 12 s, a map of
one cell, the first simulations of a reproduction.
"""

import errno
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from sptoc import errors, folderlock
from sptoc.cli import main
from sptoc.executor import WATCHDOG_S, open_executor
from sptoc.scenarios import get_scenario
from sptoc.sweep import SweepSpec, Uniform, run_sweep, run_task

pytestmark = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")

SPTOC = str(Path(sys.executable).parent / "sptoc")
#: the sweep CLI's short runs (12 s, step at 1 s, Ts = 5 ms); BASE is the same scenario
SHORT = ["--scenario", "sptoc-3v", "--t-step", "1", "--duration", "12", "--ts", "0.005"]
SHORT += ["--no-disturbance"]
BASE = get_scenario("sptoc-3v").with_(
    sweep=(), t_step=1.0, duration=12.0, ts=0.005, disturbance=False
)
#: 6 steps x 50 draws of b_scale = 300 runs (about 5 s on 2 busy cores)
STEPS = (10.0, 20.0, 30.0, 40.0, 50.0, 60.0)
BIG = ["--grid", "step_deg=" + ",".join(f"{s:g}" for s in STEPS)]
BIG += ["--random", "b_scale=uniform:0.8:1.2", "--n", "50"]
BIG_SPEC = SweepSpec(BASE, (("step_deg", STEPS),), (Uniform("b_scale", 0.8, 1.2),), 50, 0)
#: 2 runs: the in-process CLI tests
SMALL = [*SHORT, "--grid", "step_deg=10,30"]


def _state(pid: int) -> tuple[str, int, str] | None:
    """(state, parent pid, command line) of process ``pid`` from /proc; None if it is gone."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
        cmd = Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return None
    fields = stat.rsplit(")", 1)[1].split()
    return fields[0], int(fields[1]), cmd


def _alive(pid: int) -> bool:
    """Running (a zombie, dead but not reaped by an init that reaps none, is not alive)."""
    st = _state(pid)
    return st is not None and st[0] != "Z"


def _exe(pid: int) -> str | None:
    try:
        return os.readlink(f"/proc/{pid}/exe")
    except OSError:
        return None


def _workers(pid: int) -> set[int]:
    """The live sptoc worker processes whose parent is ``pid``: its children running its own
    program (Python), not a C compiler it runs to build a program (gcc's command line names the
    sptoc cache too, and a fresh cache compiles during the run)."""
    out, program = set(), _exe(pid)
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            st = _state(int(d.name))
            if st is not None and st[1] == pid and st[0] != "Z" and "sptoc" in st[2]:
                if _exe(int(d.name)) == program:
                    out.add(int(d.name))
    return out


def _all_gone(pids: set[int], within_s: float = 5.0) -> set[int]:
    """The pids still alive ``within_s`` seconds from now (empty as soon as none is)."""
    deadline = time.monotonic() + within_s
    while time.monotonic() < deadline and any(_alive(p) for p in pids):
        time.sleep(0.1)
    return {p for p in pids if _alive(p)}


class Running:
    """A command in a subprocess, its stderr lines collected by a thread."""

    def __init__(self, argv: list[str]):
        self.proc = subprocess.Popen([SPTOC, *argv], stderr=subprocess.PIPE, text=True)
        self.lines: list[str] = []
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        for line in self.proc.stderr:
            self.lines.append(line)

    def wait_for(self, ready, timeout: float = 120.0) -> set[int]:
        """Poll until ``ready(self)`` holds; returns the workers seen meanwhile."""
        seen: set[int] = set()
        deadline = time.monotonic() + timeout
        while not ready(self):
            assert self.proc.poll() is None, f"ended early: {''.join(self.lines)}"
            assert time.monotonic() < deadline, f"not ready: {''.join(self.lines)}"
            seen |= _workers(self.proc.pid)
            time.sleep(0.05)
        return seen | _workers(self.proc.pid)

    def finish(self, timeout: float = 60.0) -> tuple[int, str]:
        code = self.proc.wait(timeout=timeout)
        self._reader.join(timeout)
        return code, "".join(self.lines)


def _rows(folder: Path) -> list:
    try:
        return json.loads((folder / "runs.json").read_text())["runs"]
    except (OSError, ValueError):
        return []


@pytest.mark.slow
def test_a_killed_sweep_leaves_no_worker_and_resumes_to_the_same_rows(tmp_path):
    out = tmp_path / "sw"
    argv = ["sweep", *SHORT, *BIG, "--jobs", "2", "--out", str(out)]
    run = Running(argv)
    workers = run.wait_for(lambda r: len(_workers(r.proc.pid)) == 2 and _rows(out))
    os.kill(run.proc.pid, signal.SIGKILL)
    run.finish()
    on_disk = len(_rows(out))
    assert 0 < on_disk < 300  # killed mid-run
    assert len(workers) == 2 and _all_gone(workers) == set()  # none outlived its parent
    code, err = Running(argv).finish(timeout=300)
    assert code == 0, err
    assert f"resuming, {on_disk} of 300 runs done" in err
    doc = json.loads((out / "runs.json").read_text())
    assert doc["spec"] == BIG_SPEC.to_dict()
    assert doc["runs"] == run_sweep(BIG_SPEC)  # the uninterrupted sweep, in this process


def test_the_watchdog_of_other_platforms_ends_an_orphan():
    """Where there is no PR_SET_PDEATHSIG, a worker's watchdog thread ends it once its parent
    is gone (sptoc.executor.WATCHDOG_S); here a process running only the watchdog."""
    code = (
        "import multiprocessing as mp, os, time; from sptoc.executor import _watch_parent\n"
        "p = mp.Process(target=_watch_parent, args=(os.getpid(),)); p.start()\n"
        "print(p.pid, flush=True); time.sleep(300)\n"
    )
    parent = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    child = int(parent.stdout.readline())
    time.sleep(2 * WATCHDOG_S)
    assert _alive(child)  # watching a live parent
    parent.kill()
    parent.wait()
    assert _all_gone({child}) == set()


def _hold(folder: Path) -> subprocess.Popen:
    """A process holding the folder's lock until killed."""
    code = (
        "import sys, time; from pathlib import Path; from sptoc import folderlock\n"
        "with folderlock.held(Path(sys.argv[1]), '--out', 'sweep'):\n"
        "    print('held', flush=True); time.sleep(300)\n"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code, str(folder)], stdout=subprocess.PIPE, text=True
    )
    assert proc.stdout.readline() == "held\n"
    return proc


def test_a_second_writer_exits_2_naming_the_first_and_a_killed_ones_lock_is_taken(tmp_path, capsys):
    out = tmp_path / "sw"
    holder = _hold(out)
    try:
        assert main(["sweep", *SMALL, "--out", str(out)]) == errors.BAD_INPUT
        err = capsys.readouterr().err
        assert f"another sptoc is writing this folder (pid {holder.pid}, sptoc sweep)" in err
        assert len(err.strip().splitlines()) == 1 and not (out / "runs.json").exists()
    finally:
        holder.kill()
        holder.wait()
    # the holder died with the lock file naming it: the kernel dropped its flock
    assert (out / folderlock.LOCK_NAME).read_text() == f"{holder.pid} sptoc sweep\n"
    assert main(["sweep", *SMALL, "--out", str(out), "--quiet"]) == errors.OK
    assert len(_rows(out)) == 2
    assert not (out / folderlock.LOCK_NAME).exists()  # released: removed at the end


@pytest.mark.parametrize(
    "argv,reached",
    [
        (["verify", "--map", "--steps", "30", "--volts", "3"], "sptoc.verify.gapmap.gap_map"),
        (["reproduce", "--no-optimum"], "sptoc.reproduction.reproduce.reproduce"),
    ],
)
def test_map_and_reproduce_refuse_a_folder_in_use(tmp_path, capsys, monkeypatch, argv, reached):
    def never(*args, **kwargs):
        raise AssertionError("the work started on a folder in use")

    monkeypatch.setattr(reached, never)
    out = tmp_path / "o"
    with folderlock.held(out, "--out", "sweep"):
        assert main([*argv, "--out", str(out)]) == errors.BAD_INPUT
    err = capsys.readouterr().err
    assert f"(pid {os.getpid()}, sptoc sweep)" in err and "Traceback" not in err
    assert not out.exists()  # the refused run left nothing: the holder removed its empty folder


@pytest.mark.parametrize(
    "damage,says",
    [
        (lambda text: text[: len(text) // 2], "not a sweep's runs.json"),
        (lambda text: text.replace('"step_deg"', '"volt"', 1), "holds another sweep"),
    ],
    ids=["truncated", "foreign"],
)
def test_a_truncated_or_foreign_runs_json_is_refused_before_any_run(
    tmp_path, capsys, monkeypatch, damage, says
):
    out = tmp_path / "sw"
    assert main(["sweep", *SMALL, "--out", str(out), "--quiet"]) == 0
    bad = damage((out / "runs.json").read_text())
    (out / "runs.json").write_text(bad)
    monkeypatch.setattr("sptoc.sweep.run_task", None)  # any run would fail
    capsys.readouterr()
    assert main(["sweep", *SMALL, "--out", str(out)]) == errors.BAD_INPUT
    err = capsys.readouterr().err
    assert says in err and ("remove it" in err) and len(err.strip().splitlines()) == 1
    assert (out / "runs.json").read_text() == bad


@pytest.mark.slow
def test_a_dask_worker_killed_mid_sweep_is_recomputed_and_a_killer_task_is_exit_4():
    distributed = pytest.importorskip("distributed", reason="the optional extra sptoc[cluster]")
    spec = SweepSpec(BASE, (("step_deg", STEPS),), (Uniform("b_scale", 0.8, 1.2),), 8, 0)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        with open_executor(scheduler=cluster.scheduler_address) as ex:
            pids = sorted(ex._client.run(os.getpid).values())
            killed = []

            def kill_one(rows, n_done, n_total):
                if not killed:
                    os.kill(pids[0], signal.SIGKILL)
                    killed.append(n_done)

            rows = run_sweep(spec, ex, on_batch=kill_one)
            assert killed and killed[0] < len(rows)  # killed with batches still to run
            assert not _alive(pids[0])
            assert rows == run_sweep(spec)  # recomputed: the same rows as in this process
            cluster.scheduler.allowed_failures = 0  # a task that kills its worker: given up
            with pytest.raises(errors.RunAborted, match="lost the workers of a task"):
                ex.map(os._exit, [3])


#: this test process: the pool's parent
PARENT = os.getpid()


def _dies_in_a_worker(task):
    """A sweep task that kills the worker process running it (the pool's parent runs it)."""
    if os.getpid() != PARENT:
        os._exit(9)
    return run_task(task)


def test_a_lost_local_worker_is_exit_4(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr("sptoc.sweep.run_task", _dies_in_a_worker)
    out = tmp_path / "sw"
    argv = ["sweep", *SHORT, "--grid", "step_deg=10,20,30,40", "--jobs", "2", "--quiet"]
    assert main([*argv, "--out", str(out)]) == errors.ABORTED
    err = capsys.readouterr().err
    assert "sptoc sweep: could not finish: a worker process was lost" in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


def _interrupted(argv: list[str], ready) -> tuple[str, set[int]]:
    """Run, SIGINT once ``ready`` holds (workers up): exit 130 and one line; the workers seen
    are all gone 5 s after. Returns the stderr and the workers."""
    run = Running(argv)
    workers = run.wait_for(ready)
    run.proc.send_signal(signal.SIGINT)
    code, err = run.finish()
    assert code == errors.INTERRUPTED, err
    assert err.strip().splitlines()[-1] == f"sptoc {argv[0]}: interrupted"
    assert "Traceback" not in err
    assert workers and _all_gone(workers) == set()
    return err, workers


def _working(r: Running) -> bool:
    return bool(_workers(r.proc.pid))


def _in_the_optima(r: Running) -> bool:
    """The Monte-Carlo study has started its optima, on its workers."""
    return _working(r) and any("optima" in line for line in r.lines)


#: the long commands beyond the sweep, reduced: a map of two cells, the first runs of a
#: reproduction, a Monte-Carlo study of 2 draws (its optima)
MAP = ["verify", "--map", "--controllers", "sptoc", "--steps", "30,60", "--volts", "3"]
MAP += ["--jobs", "2"]
REPRODUCE = ["reproduce", "--no-optimum", "--no-sensitivity", "--no-beyond", "--jobs", "2"]
MONTE_CARLO = ["sweep", "--spec", "montecarlo", "--n", "2", "--report", "--jobs", "2"]


@pytest.mark.slow
@pytest.mark.parametrize(
    "argv,ready",
    [(MAP, _working), (REPRODUCE, _working), (MONTE_CARLO, _in_the_optima)],
    ids=["verify-map", "reproduce", "monte-carlo"],
)
def test_a_killed_long_command_leaves_no_worker(tmp_path, argv, ready):
    run = Running([*argv, "--out", str(tmp_path / "o")])
    workers = run.wait_for(ready)
    os.kill(run.proc.pid, signal.SIGKILL)
    run.finish()
    assert workers and _all_gone(workers) == set()


def _old_folder(tmp_path: Path, files: list[str]) -> tuple[Path, dict]:
    out = tmp_path / "o"
    out.mkdir()
    for name in files:
        (out / name).write_text(f"old {name}")
    return out, {name: f"old {name}" for name in files}


def _unchanged(out: Path, old: dict) -> None:
    assert {p.name: p.read_text() for p in out.iterdir() if p.name in old} == old
    left = [p.name for p in out.parent.iterdir() if p.name.startswith(".")]
    assert left == []  # no staging folder beside it
    assert sorted(p.name for p in out.iterdir()) == sorted(old)


@pytest.mark.slow
def test_ctrl_c_in_a_sweep_leaves_whole_rows(tmp_path):
    out = tmp_path / "sw"
    _interrupted(["sweep", *SHORT, *BIG, "--jobs", "2", "--out", str(out)], _working)
    if out.exists():  # interrupted after a batch: its rows are whole (written atomically)
        want = {r["run"]: r for r in run_sweep(BIG_SPEC)}
        assert all(r == want[r["run"]] for r in _rows(out))
        assert not [p for p in out.iterdir() if p.name.startswith(".runs")]
    # else interrupted before the first batch: the folder it made is removed, being empty


@pytest.mark.slow
def test_ctrl_c_in_a_map_keeps_the_old_files(tmp_path):
    out, old = _old_folder(tmp_path, ["map.json", "gapmap-sptoc.png"])
    _interrupted([*MAP, "--out", str(out)], _working)
    _unchanged(out, old)


@pytest.mark.slow
def test_ctrl_c_in_reproduce_keeps_the_old_files(tmp_path):
    out, old = _old_folder(tmp_path, ["report.md", "results.json"])
    _interrupted([*REPRODUCE, "--out", str(out)], _working)
    _unchanged(out, old)


@pytest.mark.slow
def test_ctrl_c_in_the_monte_carlo_optima_keeps_the_sweeps_rows(tmp_path):
    out = tmp_path / "mc"
    seen = {}

    def in_the_optima(r: Running) -> bool:  # the sweep's rows are written: keep them
        if _in_the_optima(r):
            seen["runs.json"] = (out / "runs.json").read_text()
            return True
        return False

    _interrupted([*MONTE_CARLO, "--out", str(out)], in_the_optima)
    assert (out / "runs.json").read_text() == seen["runs.json"]
    assert not (out / "montecarlo.json").exists()
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporary, no lock


def test_a_full_disk_leaves_the_old_file_and_is_exit_4(tmp_path, capsys, monkeypatch):
    out = tmp_path / "sw"
    assert main(["sweep", *SMALL, "--out", str(out), "--quiet"]) == 0
    old = (out / "runs.json").read_bytes()
    real = Path.write_text

    def half_then_enospc(self, text, *args, **kwargs):
        if not self.name.startswith(".runs-"):
            return real(self, text, *args, **kwargs)
        real(self, text[: len(text) // 2], *args, **kwargs)  # half of it reached the disk
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(self))

    monkeypatch.setattr(Path, "write_text", half_then_enospc)
    capsys.readouterr()
    assert main(["sweep", *SMALL, "--out", str(out), "--quiet"]) == errors.ABORTED
    err = capsys.readouterr().err
    assert err.startswith("sptoc sweep: could not finish: ") and "No space left on device" in err
    assert "the old outputs are kept" in err and len(err.strip().splitlines()) == 1
    assert (out / "runs.json").read_bytes() == old  # the old file, whole
    assert sorted(p.name for p in out.iterdir()) == ["runs.csv", "runs.json"]


def test_the_exit_codes_are_one_table_listed_in_help(capsys):
    assert main(["--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    for code, meaning in errors.EXIT_CODES.items():
        assert f"{code} {' '.join(meaning.split())}" in text
    assert len(set(errors.EXIT_CODES)) == 6 and errors.BAD_INPUT == 2
    assert errors.INTERRUPTED == 130  # 128 + SIGINT, the shells' convention
