"""Hostile scenarios (issue 18, items 1 and 2): refused at check, one line per problem, no
traceback, nothing imported or written.

The corpus is ``tests/data/bad_scenarios/*.yaml`` (108 files): each starts with one
``# expect: ...`` comment per problem it must produce (the problem line, or its beginning where
the rest names this machine's folders), in order. Every file goes through ``vortexhub check`` and
``vortexhub run`` (typer's CliRunner): exit 2, the header line, exactly the expected problem
lines, each ``file: key.path: message``, no traceback and no run folder. A few more cases are
built here (a UTF-16 file, a file over the size limit, folders and files on disk), and a few
corpus files also go through the installed command in a subprocess.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path
from textwrap import dedent

import pytest
from typer.testing import CliRunner

from vortexhub.cli import app
from vortexhub.core.bus import Bus, Plugin, PluginSpec, Signal, Status
from vortexhub.core.config import ConfigError, load_scenario
from vortexhub.core.config.paths import inside_run_folder, resolve_in_run
from vortexhub.core.config.plugins import use_problem
from vortexhub.core.config.yamlio import MAX_BYTES
from vortexhub.core.kinematics.timefunc import ExpressionError, compile_expression
from vortexhub.plugins.mcap.logger import McapLogger
from vortexhub.rundir import make_run_dir
from vortexhub.runner import run_scenario

CORPUS = Path(__file__).resolve().parents[1] / "data" / "bad_scenarios"
FILES = sorted(CORPUS.glob("*.yaml"))
runner = CliRunner()


def expected(path: Path) -> list[str]:
    """The ``# expect:`` lines at the top of a corpus file (read as bytes: some are not
    UTF-8 further down)."""
    found = []
    for line in path.read_bytes().split(b"\n"):
        if not line.startswith(b"# expect: "):
            break
        found.append(line[len(b"# expect: "):].decode("ascii"))
    return found


def problem_lines(stderr: str) -> list[str]:
    head, *rest = stderr.splitlines()
    n = len(rest)
    assert head == f"{n} problem{'s' if n != 1 else ''} found; nothing was run:", stderr
    assert all(line.startswith("  ") for line in rest), stderr
    return [line[2:] for line in rest]


def assert_refused(result, path: Path) -> None:
    output = result.output
    assert result.exit_code == 2, output
    assert "Traceback" not in output, output
    assert isinstance(result.exception, SystemExit | None), repr(result.exception)
    lines = problem_lines(result.stderr)
    want = expected(path)
    assert len(lines) == len(want), "\n".join(lines)
    for line, text in zip(lines, want, strict=True):
        assert line.startswith(text), f"{line!r}\ndoes not start with\n{text!r}"
        file, _, rest = line.partition(": ")
        assert file.endswith(".yaml") and rest, line  # names the file, then key: message


def test_the_corpus_is_large_and_every_file_says_what_it_expects():
    assert len(FILES) >= 100
    for path in FILES:
        assert expected(path), f"{path.name} has no '# expect:' line"


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_check_and_run_refuse_with_one_line_per_problem(path, tmp_path):
    started = time.perf_counter()
    assert_refused(runner.invoke(app, ["check", str(path)]), path)
    out = tmp_path / "out"
    assert_refused(runner.invoke(app, ["run", str(path), "-q", "--out", str(out)]), path)
    assert not out.exists()
    assert time.perf_counter() - started < 20


def test_alias_bomb_is_refused_in_milliseconds():
    started = time.perf_counter()
    with pytest.raises(ConfigError, match="anchors .* and aliases .* are not allowed"):
        load_scenario(CORPUS / "alias_bomb.yaml")
    assert time.perf_counter() - started < 0.5


@pytest.mark.parametrize("name, module", [("use_this", "this"),
                                          ("use_antigravity", "antigravity"),
                                          ("use_site_packages", "pip._internal.cli.main")])
def test_use_refuses_modules_without_importing_them(name, module):
    if module in sys.modules:
        pytest.skip(f"{module} was imported by something else in this process")
    with pytest.raises(ConfigError, match=f"plugins.x.use: cannot import '{module}'"):
        load_scenario(CORPUS / f"{name}.yaml")
    assert module not in sys.modules


def test_installed_command_refuses_without_traceback_or_import(tmp_path):
    exe = Path(sys.executable).with_name("vortexhub")
    cmd = [str(exe)] if exe.exists() else [shutil.which("vortexhub") or "vortexhub"]
    for name in ("alias_bomb", "not_utf8", "use_this", "expr_100k_terms", "several_at_once"):
        for args in (["check"], ["run", "-q", "--out", str(tmp_path / name)]):
            proc = subprocess.run([*cmd, *args, str(CORPUS / f"{name}.yaml")],
                                  capture_output=True, text=True, timeout=120,
                                  env={**os.environ, "COLUMNS": "200"})
            assert proc.returncode == 2, proc.stdout + proc.stderr
            assert "Traceback" not in proc.stderr and "Zen of Python" not in proc.stdout
            assert len(problem_lines(proc.stderr)) == len(expected(CORPUS / f"{name}.yaml"))
        assert not (tmp_path / name).exists()


# ------------------------------------------------------------- files built here, not in corpus

def test_utf16_and_oversized_files(tmp_path):
    utf16 = tmp_path / "utf16.yaml"
    utf16.write_text("run: {name: x, dt: 0.01, steps: 5}\n", encoding="utf-16")
    with pytest.raises(ConfigError) as info:
        load_scenario(utf16)
    assert str(info.value) == ("utf16.yaml: not UTF-8 text: byte 0xff at line 1, column 1 "
                               "(save the file as UTF-8)")
    big = tmp_path / "big.yaml"
    big.write_text("run: {name: x, dt: 0.01, steps: 5}\n" + "# padding\n" * (MAX_BYTES // 10))
    started = time.perf_counter()
    with pytest.raises(ConfigError, match=r"big.yaml: file of [\d,]+ bytes; a scenario file "
                                          r"may hold at most 1,048,576 bytes"):
        load_scenario(big)
    assert time.perf_counter() - started < 1.0


def test_overrides_are_checked_like_the_file(tmp_path):
    path = tmp_path / "ok.yaml"
    path.write_text("run: {name: ok, dt: 0.01, steps: 5}\nplugins: {log: {enabled: false}}\n")
    with pytest.raises(ConfigError) as info:
        load_scenario(path, ["run.name=../../x", "run.dt=1e300", "connect=[{from: a/b, to: c/d,"
                                                                  " start: .inf}]"])
    assert [p.path for p in info.value.problems] == ["run.name", "run.dt", "connect[0].start"]
    assert all(p.file.startswith("--set ") for p in info.value.problems)


def test_expression_limits_are_errors_not_recursion():
    with pytest.raises(ExpressionError, match="expression of 199,999 characters"):
        compile_expression("+".join(["t"] * 100_000))
    with pytest.raises(ExpressionError, match="nested more than 200 levels"):
        compile_expression("-" * 500 + "t")
    f = compile_expression("+".join(["sin(t)"] * 150))  # a long but legitimate series
    assert f(0.5)[0] == pytest.approx(150 * 0.479425538604203)


def test_fixed_length_vectors_say_how_many_numbers():
    with pytest.raises(ConfigError) as info:
        load_scenario(CORPUS / "v_N_two.yaml", ["engine.state.euler_deg=[1]"])
    assert sorted(str(p) for p in info.value.problems) == [
        "--set engine.state.euler_deg=[1]: engine.state.euler_deg: expected 3 numbers "
        "(got 1: [1])",
        "v_N_two.yaml: engine.state.v_N: expected 3 numbers (got 2: [49.7, 0])"]


def test_packaged_names_are_plain_folder_stems(tmp_path):
    """The default stems (case, file name) pass; the file name is not held to the character
    rule (it is already a file name here), only to the length."""
    path = tmp_path / "my scenario.yaml"
    path.write_text("run: {dt: 0.01, steps: 5}\nplugins: {log: {enabled: false}}\n")
    assert load_scenario(path).name == "my scenario"
    long = tmp_path / ("s" * 120 + ".yaml")
    long.write_text("run: {dt: 0.01, steps: 5}\nplugins: {log: {enabled: false}}\n")
    with pytest.raises(ConfigError, match="the file name is the run folder stem"):
        load_scenario(long)
    assert load_scenario(long, ["run.name=short"]).name == "short"


# ----------------------------------------------------------------------------- use: policy

LOCAL_PLUGIN = '''
from vortexhub.core.bus import Plugin, PluginSpec, Signal


class Counter(Plugin):
    def spec(self):
        return PluginSpec(outputs=[Signal("test/count", "1")], feedthrough=False)

    def get_outputs(self):
        return {"test/count": 0.0}
'''


def test_use_allows_local_modules_and_installed_plugin_modules(tmp_path):
    (tmp_path / "vh_hostile_local.py").write_text(LOCAL_PLUGIN)
    assert use_problem("vh_hostile_local:Counter", tmp_path) is None
    assert use_problem("vortexhub.plugins.mcap.logger:McapLogger", tmp_path) is None
    assert use_problem("mcap", tmp_path) is None  # an installed name: the registry decides
    path = tmp_path / "local.yaml"
    path.write_text(dedent("""\
        run: {name: local, dt: 0.01, steps: 2}
        plugins:
          count: {use: "vh_hostile_local:Counter"}
          log: {enabled: false}
        """))
    assert load_scenario(path).plugins["count"].cls.__name__ == "Counter"


def test_a_local_module_hidden_by_a_standard_one_is_refused(tmp_path):
    (tmp_path / "antigravity.py").write_text(LOCAL_PLUGIN)
    why = use_problem("antigravity:Counter", tmp_path)
    assert why is not None and "module 'antigravity' in the scenario's folder is hidden by" in why
    assert "antigravity" not in sys.modules


# ---------------------------------------------------------------------------- containment

def test_run_paths_stay_inside_the_run_folder(tmp_path):
    for good in ("run.mcap", "logs/run.mcap", "vtk", "a..b.mcap"):
        assert inside_run_folder(good) == good
    for bad in ("/etc/passwd", "../x", "a/../../x", "~/x", "C:\\x", "\\\\server\\x", "",
                "a\nb"):
        with pytest.raises(ValueError):
            inside_run_folder(bad)
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    (run_dir / "out").symlink_to(tmp_path)  # a link inside that leads out
    with pytest.raises(ValueError, match="leads outside the run folder"):
        resolve_in_run(run_dir, "out/run.mcap")
    assert resolve_in_run(run_dir, "vtk") == run_dir / "vtk"


class _Src(Plugin):
    def spec(self):
        return PluginSpec(outputs=[Signal("src/x", "m")], feedthrough=False)

    def get_outputs(self):
        return {"src/x": 1.0}


@pytest.mark.parametrize("kind", ["file", "link out", "dangling link"])
def test_the_logger_never_overwrites_an_existing_file(tmp_path, kind):
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    victim = tmp_path / "victim.txt" if kind == "link out" else run_dir / "victim.txt"
    if kind == "file":
        (run_dir / "run.mcap").write_text("an old run's log\n")
    else:
        (run_dir / "run.mcap").symlink_to(victim)  # would create (or truncate) the target
    report = Bus([_Src("src"), McapLogger("log")], 1_000_000, 3, run_dir=run_dir).run()
    assert report.plugins["log"].status >= Status.WARNING
    why = ("leads outside the run folder" if kind == "link out"
           else "exists already; the logger never overwrites a file")
    assert why in report.plugins["log"].message
    if kind == "file":
        assert (run_dir / "run.mcap").read_text() == "an old run's log\n"
    else:
        assert not victim.exists()


def test_out_must_be_new_or_empty(tmp_path):
    old = tmp_path / "old"
    old.mkdir()
    (old / "summary.json").write_text("{}\n")
    with pytest.raises(ConfigError, match=r"^--out: .*old: is not empty .*--force"):
        make_run_dir("x", out=old)
    assert make_run_dir("x", out=old, force=True) == old
    afile = tmp_path / "afile"
    afile.write_text("x")
    with pytest.raises(ConfigError, match="is a file, not a folder"):
        make_run_dir("x", out=afile, force=True)
    empty = tmp_path / "empty"
    empty.mkdir()
    assert make_run_dir("x", out=empty) == empty


def _old_run_folder(tmp_path, log: bool = False) -> tuple[Path, Path]:
    """A tiny scenario and an out folder that already holds a file ``notes.txt``."""
    scenario = tmp_path / "ok.yaml"
    scenario.write_text("run: {name: ok, dt: 0.01, steps: 3}\n"
                        + ("" if log else "plugins: {log: {enabled: false}}\n"))
    old = tmp_path / "old"
    old.mkdir()
    (old / "notes.txt").write_text("mine\n")
    return scenario, old


def test_cli_refuses_a_non_empty_out_before_running(tmp_path):
    scenario, old = _old_run_folder(tmp_path)
    result = runner.invoke(app, ["run", str(scenario), "-q", "--out", str(old)])
    assert result.exit_code == 2, result.output
    assert problem_lines(result.stderr) == [
        f"--out: {old}: is not empty (an old run's files would mix with this run's); give a "
        "new folder, or --force to write into it anyway"]
    assert sorted(p.name for p in old.iterdir()) == ["notes.txt"]
    with pytest.raises(ConfigError, match="is not empty"):  # the Python front door as well
        run_scenario(load_scenario(scenario), out=old)


def test_force_writes_into_a_non_empty_out(tmp_path):
    scenario, old = _old_run_folder(tmp_path, log=True)
    result = runner.invoke(app, ["run", str(scenario), "-q", "--out", str(old), "--force"])
    assert result.exit_code == 0, result.output
    assert (old / "summary.json").is_file() and (old / "run.mcap").is_file()
    assert (old / "notes.txt").read_text() == "mine\n"
    # a second --force run into the same folder would run without its log: refused up front
    again = runner.invoke(app, ["run", str(scenario), "-q", "--out", str(old), "--force"])
    assert again.exit_code == 2, again.output
    assert problem_lines(again.stderr) == [
        f"--out: {old}: holds an old run's log run.mcap, which no run overwrites (not even "
        "with --force); remove it or give a new folder"]


def test_an_include_bomb_stops_at_the_include_limit(tmp_path):
    """Each level includes the next twice: 2**12 loads without the limit, one problem with."""
    for level in range(12):
        (tmp_path / f"l{level}.yaml").write_text(
            f"a: {{include: l{level + 1}.yaml}}\nb: {{include: l{level + 1}.yaml}}\n")
    (tmp_path / "l12.yaml").write_text("x: 1\n")
    path = tmp_path / "bomb.yaml"
    path.write_text("run: {name: bomb, dt: 0.01, steps: 5}\nextra: {include: l0.yaml}\n")
    started = time.perf_counter()
    with pytest.raises(ConfigError) as info:
        load_scenario(path)
    assert time.perf_counter() - started < 5
    limit = [p for p in info.value.problems if "more than 256 includes" in p.message]
    assert len(limit) == 1 and limit[0].path.endswith("include")
