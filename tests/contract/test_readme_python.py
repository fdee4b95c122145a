"""The README's "From Python" section runs as written (in a scratch folder: it writes runs/)."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_readme_python_section_runs_as_written(tmp_path, monkeypatch, capsys):
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("## From Python", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert len(blocks) == 1
    monkeypatch.chdir(tmp_path)
    exec(compile(blocks[0], "README.md:From Python", "exec"), {})  # noqa: S102
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("OK ") and "runs/vortex_ring-" in out[0]
    assert out[-1].startswith("<mapping>: run.stpes: unknown key (did you mean 'steps'?)") or \
        "run.stpes: unknown key (did you mean 'steps'?)" in "\n".join(out)
    assert len(list((tmp_path / "runs").iterdir())) == 2
