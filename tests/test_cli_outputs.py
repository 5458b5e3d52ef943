"""Output paths (sptoc.cli.outputs) and the range table (sptoc.limits), as units.

Expected behaviour: the contract of the modules' docstrings: a checked path is a file in an
existing writable folder with the writer's extension, '-' is stdout for text only, a failed write
leaves the old file as it was and no temporary file behind.
"""

import os

import pytest

from sptoc import limits
from sptoc.cli import outputs
from sptoc.errors import InputError


def test_a_good_path_and_stdout(tmp_path):
    out = outputs.check(str(tmp_path / "r.json"), "--json", "json")
    assert out.path == tmp_path / "r.json" and not out.stdout
    assert outputs.check("-", "--json", "json").stdout
    assert outputs.check("-", "--csv", "csv").stdout
    assert outputs.check(None, "--json", "json") is None
    assert list(tmp_path.iterdir()) == []  # the writability probe leaves nothing


@pytest.mark.parametrize(
    "dest,kind,needle",
    [
        ("{tmp}", "json", "is a folder"),
        ("{tmp}/r.txt", "json", "writes .json files"),
        ("{tmp}/r.json", "plot", "writes .png, .svg, .pdf"),
        ("{tmp}/missing/r.json", "json", "does not exist"),
        ("{tmp}/file.json/r.json", "json", "is not a folder"),
        ("-", "npz", "cannot go to stdout"),
        ("-", "plot", "cannot go to stdout"),
        ("", "json", "empty file name"),
        ("/proc/r.json", "json", "not writable"),
    ],
)
def test_bad_paths_name_the_option(tmp_path, dest, kind, needle):
    (tmp_path / "file.json").write_text("{}")
    with pytest.raises(InputError, match=needle) as exc:
        outputs.check(dest.format(tmp=tmp_path), "--opt", kind)
    assert str(exc.value).startswith("--opt ")
    assert not (tmp_path / "missing").exists()  # no folder created


def test_atomic_write_keeps_the_old_file_on_failure(tmp_path):
    dest = tmp_path / "r.csv"
    dest.write_text("old\n")
    out = outputs.check(str(dest), "--csv", "csv")

    def half(path):
        path.write_text("half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        outputs.write_with(out, half)
    assert dest.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.csv"]  # no temporary file left
    outputs.write_text(out, "new\n")
    assert dest.read_text() == "new\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.csv"]


def test_a_new_file_gets_the_umask_mode(tmp_path):
    dest = tmp_path / "r.json"
    outputs.write_text(outputs.check(str(dest), "--json", "json"), "{}\n")
    umask = os.umask(0)
    os.umask(umask)
    assert dest.stat().st_mode & 0o777 == 0o666 & ~umask


def test_stdout_through_a_writer(capsys):
    out = outputs.check("-", "--csv", "csv")
    outputs.write_with(out, lambda p: p.write_text("a,b\n1,2\n"))
    assert capsys.readouterr().out == "a,b\n1,2\n"


def test_numbered_outputs(tmp_path):
    out = outputs.check(str(tmp_path / "r.csv"), "--csv", "csv")
    assert out.numbered(1, 1) == out
    assert out.numbered(2, 3).path == tmp_path / "r-2.csv"


def test_two_outputs_on_stdout_are_refused():
    with pytest.raises(InputError, match="--json and --csv both ask for stdout"):
        outputs.one_stdout(outputs.check("-", "--json", "json"), outputs.check("-", "--csv", "csv"))


def test_output_dir_is_created_only_under_an_existing_parent(tmp_path):
    assert outputs.output_dir(str(tmp_path / "new"), "--out") == tmp_path / "new"
    assert not (tmp_path / "new").exists()  # created only when results arrive
    with pytest.raises(InputError, match="does not exist"):
        outputs.output_dir(str(tmp_path / "a" / "b"), "--out")
    (tmp_path / "f").write_text("")
    with pytest.raises(InputError, match="is a file, not a folder"):
        outputs.output_dir(str(tmp_path / "f"), "--out")


def test_staged_dir_moves_files_in_only_on_success(tmp_path):
    dest = tmp_path / "rep"
    dest.mkdir()
    (dest / "keep.md").write_text("old")
    with pytest.raises(KeyboardInterrupt), outputs.staged_dir(dest) as tmp:
        (tmp / "keep.md").write_text("half")
        raise KeyboardInterrupt
    assert (dest / "keep.md").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]  # staging folder removed
    with outputs.staged_dir(dest) as tmp:
        (tmp / "keep.md").write_text("new")
        (tmp / "sub").mkdir()
        (tmp / "sub" / "f.json").write_text("{}")
    assert (dest / "keep.md").read_text() == "new" and (dest / "sub" / "f.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]


def test_every_range_states_its_unit_and_reason():
    for key, rng in limits.LIMITS.items():
        assert rng.lo < rng.hi and rng.reason, key
    for field, key in limits.SCENARIO_FIELDS.items():
        assert key in limits.LIMITS, field


@pytest.mark.parametrize(
    "key,value,needle",
    [
        ("speed_m_s", 1e160, r"1e\+160 m/s is outside \[0.01, 50\] m/s"),
        ("speed_m_s", 0.0, "outside"),
        ("heading_deg", 1e300, "outside"),
        ("ts", 0.0, r"outside \(0, 10\] s"),
        ("ts", float("nan"), "finite"),
        ("substeps", 2.5, "integer"),
        ("volt", "3", "number"),
        ("volt", True, "number"),
    ],
)
def test_check_refuses_with_unit_and_range(key, value, needle):
    with pytest.raises(InputError, match=needle) as exc:
        limits.check(key, value, "X")
    assert str(exc.value).startswith("X ")


def test_the_sample_bound_states_the_count():
    assert limits.check_samples(200.0, 1e-3) == 200_001
    with pytest.raises(InputError, match=r"2e\+11 samples"):
        limits.check_samples(200.0, 1e-9)
    with pytest.raises(InputError, match="RK4 steps"):
        limits.check_samples(200.0, 1e-4, substeps=100)
    with pytest.raises(InputError, match="samples"):
        limits.check_samples(200.0, 5e-324)  # duration / ts overflows to inf
