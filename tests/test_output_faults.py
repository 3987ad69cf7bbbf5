"""Result files are never lost or mixed: full disk, concurrent writers, a stale folder,
Ctrl-C while plotting (issue 7, section 3).

A toy kind (from test_api) with a toy plotter is registered, so no physics runs except
in the two subprocess tests that use fast shipped cases.
"""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pandas as pd
import pytest
import test_api

from spaceflight import api
from spaceflight.cli.main import main
from spaceflight.io.errors import OutputError
from spaceflight.io.outdir import LOCK_FILE, OutputFolder
from spaceflight.io.results import read_summary, read_trajectory
from spaceflight.runners import registry

TESTS = Path(__file__).resolve().parent


def plot_toy(result, out_dir: Path) -> list[Path]:
    """Toy plotter: two small 'figures' (not PNG content, the writer does not care)."""
    plots = Path(out_dir) / "plots"
    plots.mkdir(parents=True, exist_ok=True)
    paths = [plots / "altitude.png", plots / "speed.png"]
    for path in paths:
        path.write_bytes(b"figure of " + result.case_name.encode())
    return paths


@pytest.fixture
def toy(monkeypatch: pytest.MonkeyPatch) -> None:
    entry = registry.CaseKind(
        "toy", "test-only kind", lambda: test_api.ToyCase, test_api._toy_runner,
        lambda: plot_toy,
    )
    monkeypatch.setitem(registry.KINDS, "toy", entry)


def _case(tmp_path: Path, name: str, altitude: str = "2 km") -> Path:
    path = tmp_path / f"{name}.toml"
    path.write_text(f'kind = "toy"\nname = "{name}"\naltitude = "{altitude}"\n', encoding="utf-8")
    return path


def _consistent(out: Path) -> dict:
    """The folder holds one complete set: the summary's files exist, nothing else of ours."""
    summary = read_summary(out)
    ours = sorted(
        p.relative_to(out).as_posix()
        for p in out.rglob("*")
        if p.is_file() and p.name != "notes.txt"
    )
    assert ours == sorted([*summary["files"], "summary.json"])
    trajectory = read_trajectory(out)
    assert trajectory["time_s"].is_monotonic_increasing
    assert trajectory["altitude_m"].max() == summary["max"]["altitude_m"]
    return summary


@pytest.mark.usefixtures("toy")
def test_full_disk_while_writing_the_trajectory_keeps_the_previous_set(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert main(["run", str(_case(tmp_path, "first")), "--out", str(out)]) == 0
    written = pd.DataFrame.to_csv

    def disk_full(frame, path, *args, **kwargs):
        Path(path).write_text("time_s,altitude_m\n0.0,20")  # a truncated start
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(pd.DataFrame, "to_csv", disk_full)
    status = main(["run", str(_case(tmp_path, "second", "5 km")), "--out", str(out)])
    monkeypatch.setattr(pd.DataFrame, "to_csv", written)
    err = capsys.readouterr().err
    assert status == 1
    assert "writing trajectory.csv failed: No space left on device" in err
    assert "Traceback" not in err
    assert _consistent(out)["case"] == "first"
    assert not list(out.glob(".spaceflight-*")) and not (out / LOCK_FILE).exists()


@pytest.mark.usefixtures("toy")
def test_full_disk_while_plotting_or_writing_the_summary(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "out"
    api.write_outputs(api.run(_case(tmp_path, "first")), out)

    def full(result, out_dir):
        plot_toy(result, out_dir)
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setitem(
        registry.KINDS, "toy",
        registry.CaseKind("toy", "", lambda: test_api.ToyCase, test_api._toy_runner, lambda: full),
    )
    second = api.run(_case(tmp_path, "second", "5 km"))
    with pytest.raises(OutputError, match="writing the figures failed: No space") as info:
        api.write_outputs(second, out)
    assert info.value.usage is False
    assert _consistent(out)["case"] == "first"

    def no_summary(self, text, encoding=None):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(Path, "write_text", no_summary)
    with pytest.raises(OutputError, match="writing summary.json failed"):
        api.write_outputs(second, out, plots=False)
    monkeypatch.undo()
    assert read_summary(out)["case"] == "first"


@pytest.mark.usefixtures("toy")
def test_a_busy_folder_is_refused_at_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    with OutputFolder(out):
        with pytest.raises(OutputError, match=f"another spaceflight run \\(process {os.getpid()}"):
            OutputFolder(out).__enter__()
        assert main(["run", str(_case(tmp_path, "late")), "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert "is writing into it; wait for it to finish or choose another folder" in err
    # released: the folder is usable again
    assert main(["run", str(_case(tmp_path, "later")), "--out", str(out)]) == 0
    assert _consistent(out)["case"] == "later"


def _spaceflight(*args: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "spaceflight.cli.main", *args],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )


def test_two_processes_writing_one_folder_never_mix(tmp_path: Path) -> None:
    out = tmp_path / "mix"
    first = _spaceflight("run", "isee3-stability-spinning", "--out", str(out))
    second = _spaceflight("run", "isee3-l1-linear", "--out", str(out))
    results = [(p.wait(timeout=240), p.stderr.read()) for p in (first, second)]
    for p in (first, second):
        p.stdout.close()
        p.stderr.close()
    assert {code for code, _ in results} <= {0, 2} and 0 in {code for code, _ in results}
    for code, err in results:
        assert "Traceback" not in err
        if code == 2:
            assert "another spaceflight run" in err
    summary = read_summary(out)
    files = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    assert files == sorted([*summary["files"], "summary.json"])
    expected = {"isee3-stability-spinning": ["plots/stability_chart.png"]}
    if summary["case"] in expected:
        assert [f for f in files if f.startswith("plots/")] == expected[summary["case"]]
    assert len(read_trajectory(out)) > 0


@pytest.mark.usefixtures("toy")
def test_a_stale_folder_is_cleared_of_the_earlier_run(tmp_path: Path) -> None:
    out = tmp_path / "stale"
    (out / "plots").mkdir(parents=True)
    old_figures = [f"plots/hermes_{i}.png" for i in range(10)]
    for name in old_figures:
        (out / name).write_bytes(b"old")
    (out / "runs.csv").write_text("x\n1\n")
    (out / "summary.json").write_text(json.dumps({"case": "old", "files": old_figures}))
    (out / ".spaceflight-staging-999-0").mkdir()  # a killed run's staging folder
    (out / ".spaceflight-staging-999-0" / "trajectory.csv").write_text("partial")
    (out / LOCK_FILE).write_text("999\n")  # its lock file (no process holds it)
    (out / "notes.txt").write_text("the user's own file")
    outputs = api.write_outputs(api.run(_case(tmp_path, "new")), out)
    assert [p.name for p in outputs.plots] == ["altitude.png", "speed.png"]
    summary = _consistent(out)
    assert summary["case"] == "new"
    assert summary["files"] == ["plots/altitude.png", "plots/speed.png", "trajectory.csv"]
    assert (out / "notes.txt").read_text() == "the user's own file"
    assert not (out / "runs.csv").exists()
    assert not list(out.glob(".spaceflight-*")) and not (out / LOCK_FILE).exists()
    # a later run without figures leaves none of these behind
    api.write_outputs(api.run(_case(tmp_path, "bare")), out, plots=False)
    assert _consistent(out)["files"] == ["trajectory.csv"]
    assert not (out / "plots").exists()


@pytest.mark.usefixtures("toy")
def test_ctrl_c_while_plotting_keeps_the_previous_set(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert main(["run", str(_case(tmp_path, "first")), "--out", str(out)]) == 0

    def interrupted(result, out_dir):
        plot_toy(result, out_dir)
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(5)  # the handler interrupts this
        raise AssertionError("SIGINT was not delivered")

    monkeypatch.setitem(
        registry.KINDS, "toy",
        registry.CaseKind(
            "toy", "", lambda: test_api.ToyCase, test_api._toy_runner, lambda: interrupted
        ),
    )
    status = main(["run", str(_case(tmp_path, "second", "5 km")), "--out", str(out)])
    err = capsys.readouterr().err
    assert status == 130 and "interrupted" in err and "Traceback" not in err
    assert _consistent(out)["case"] == "first"
    assert not list(out.glob(".spaceflight-*")) and not (out / LOCK_FILE).exists()
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


_SLOW_PLOT_SCRIPT = """
import sys, time
from pathlib import Path
sys.path.insert(0, {tests!r})
import test_api
from spaceflight.cli.main import main
from spaceflight.runners import registry

def slow(result, out_dir):
    plots = Path(out_dir) / "plots"
    plots.mkdir(parents=True, exist_ok=True)
    (plots / "a.png").write_bytes(b"x")
    Path({marker!r}).write_text("plotting")
    time.sleep(60)
    return []

registry.KINDS["toy"] = registry.CaseKind(
    "toy", "", lambda: test_api.ToyCase, test_api._toy_runner, lambda: slow)
sys.exit(main(["run", {case!r}, "--out", {out!r}]))
"""


@pytest.mark.usefixtures("toy")
def test_sigint_from_outside_during_plotting_exits_130(tmp_path: Path) -> None:
    out = tmp_path / "out"
    api.write_outputs(api.run(_case(tmp_path, "first")), out)
    marker = tmp_path / "marker"
    script = _SLOW_PLOT_SCRIPT.format(
        tests=str(TESTS), marker=str(marker), case=str(_case(tmp_path, "second")), out=str(out)
    )
    process = subprocess.Popen(
        [sys.executable, "-c", textwrap.dedent(script)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    deadline = time.monotonic() + 60
    while not marker.exists() and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=30)
    assert process.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    assert _consistent(out)["case"] == "first"
    assert not list(out.glob(".spaceflight-*"))


@pytest.mark.usefixtures("toy")
def test_files_no_run_wrote_are_never_removed(tmp_path: Path) -> None:
    """A folder without a spaceflight summary (the user's project folder): what is in the
    way is renamed, never deleted."""
    out = tmp_path / "project"
    (out / "plots").mkdir(parents=True)
    (out / "plots" / "my_figure.svg").write_text("mine")
    (out / "summary.json").write_text('{"my": "own"}')
    (out / "runs.csv").write_text("mine\n")
    api.write_outputs(api.run(_case(tmp_path, "here")), out)
    assert (out / "plots.before-spaceflight" / "my_figure.svg").read_text() == "mine"
    assert (out / "summary.json.before-spaceflight").read_text() == '{"my": "own"}'
    assert (out / "runs.csv").read_text() == "mine\n"  # not in the way: untouched
    assert read_summary(out)["case"] == "here"
    assert sorted(p.name for p in (out / "plots").iterdir()) == ["altitude.png", "speed.png"]


def test_a_full_disk_before_anything_is_written_is_a_failure_not_a_usage_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    real_mkdir = Path.mkdir

    def full(self, *args, **kwargs):
        if self.name.startswith(".spaceflight-staging-"):
            raise OSError(errno.ENOSPC, "No space left on device")
        return real_mkdir(self, *args, **kwargs)

    monkeypatch.setattr(Path, "mkdir", full)
    with pytest.raises(OutputError, match="No space left on device") as info:
        OutputFolder(tmp_path / "out").__enter__()
    assert info.value.usage is False
    assert not (tmp_path / "out" / LOCK_FILE).exists()
