"""Crafted MCAP files (issue 18, replay hardening): exit 2, one line, no traceback, bounded.

The corpus is ``tests/data/bad_mcap/*.mcap`` (``make_corpus.py`` there says how each file was
made from ``good.mcap``, a real logger file). Every broken file goes through ``vortexhub
replay FILE --csv '*'`` (typer's CliRunner, so the CSV export decodes every message): exit
code 2, exactly one ``replay:`` line and it is the last line, no traceback, at most 10 s (the
bombs decompress 16-64 MiB; the limits stop them at the declared size). ``good.mcap`` and a
file cut short as a killed run leaves it replay with exit 0. With ``--no-verify`` the size
limits still hold and nothing prints a traceback.
"""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from vortexhub.adapters.mcap_verify import McapCorrupt, verify
from vortexhub.cli import app

CORPUS = Path(__file__).resolve().parents[1] / "data" / "bad_mcap"
GOOD = ("good", "truncated_ok")
BAD = sorted(p for p in CORPUS.glob("*.mcap") if p.stem not in GOOD)
runner = CliRunner()


def replay(path: Path, out: Path, *extra: str):
    started = time.perf_counter()
    result = runner.invoke(app, ["replay", str(path), "--csv", "*", "--out", str(out), *extra])
    return result, time.perf_counter() - started


def test_the_corpus_is_large_enough():
    assert len(BAD) >= 20


@pytest.mark.parametrize("path", BAD, ids=[p.stem for p in BAD])
def test_every_crafted_file_is_refused_with_one_line(path, tmp_path):
    result, wall = replay(path, tmp_path)
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert result.exit_code == 2, result.output
    assert isinstance(result.exception, SystemExit | None), repr(result.exception)
    assert "Traceback" not in result.output
    said = [ln for ln in lines if ln.startswith("replay:")]
    assert len(said) == 1 and lines[-1] == said[0], result.output
    assert wall < 10


@pytest.mark.parametrize("name", GOOD)
def test_good_and_killed_logs_still_replay(name, tmp_path):
    result, _ = replay(CORPUS / f"{name}.mcap", tmp_path)
    assert result.exit_code == 0, result.output
    assert (tmp_path / "csv" / "src_x.csv").is_file()


@pytest.mark.parametrize("name, says", [
    ("zstd_bomb_declared_small", "chunk decompresses to more than 4,096 bytes"),
    ("lz4_bomb_declared_small", "chunk decompresses to more than 4,096 bytes"),
    ("zstd_bomb_ratio", "declares 67,108,864 bytes decompressed (limits: 536,870,912 bytes, "
                        "ratio 5000)"),
    ("chunk_crc_wrong", "chunk CRC"),
    ("message_index_offset_wrong", "message index of channel 1 does not match the chunk"),
    ("chunk_index_points_nowhere", "where no chunk starts"),
    ("statistics_count_wrong", "the statistics count 165 messages, the chunks hold 164"),
    ("summary_crc_wrong", "summary CRC"),
    ("record_length_oversized", "claims 4,611,686,018,427,387,904 bytes"),
])
def test_the_checks_say_what_is_wrong(name, says):
    with pytest.raises(McapCorrupt, match=re.escape(says)):
        verify(CORPUS / f"{name}.mcap")


def test_no_verify_skips_crcs_and_indexes_but_not_the_size_limits(tmp_path):
    result, _ = replay(CORPUS / "statistics_count_wrong.mcap", tmp_path, "--no-verify")
    assert result.exit_code == 0, result.output  # the count is not checked without verify
    result, _ = replay(CORPUS / "zstd_bomb_ratio.mcap", tmp_path, "--no-verify")
    assert result.exit_code == 2 and "ratio 5000" in result.output
    assert verify(CORPUS / "good.mcap") == verify(CORPUS / "good.mcap", deep=True) > 100
    assert verify(CORPUS / "chunk_crc_wrong.mcap", deep=False) == 0


@pytest.mark.parametrize("name, says", [
    ("metadata_not_utf8", "cannot read this log: UnicodeDecodeError"),
    ("zstd_bomb_ratio", "malformed MCAP file"),
    ("message_index_time_wrong", "malformed MCAP file")])
def test_a_replay_plugin_on_a_crafted_file_is_a_config_problem(name, says, tmp_path):
    from vortexhub.core.config import ConfigError, load_scenario

    path = tmp_path / "s.yaml"
    path.write_text("run: {dt: 0.001, steps: 3}\nplugins:\n  rp: {use: replay, config: "
                    f"{{file: '{CORPUS / (name + '.mcap')}', signals: ['*']}}}}\n")
    with pytest.raises(ConfigError) as info:
        load_scenario(path)
    (problem,) = info.value.problems
    assert problem.path == "plugins.rp.config" and problem.message.startswith("file: ")
    assert says in problem.message
