"""``vortexhub resume RUN_DIR``: continue a run from the ``checkpoint.pkl`` in its folder.

A run started with ``--checkpoint-every N`` keeps the whole run's state of its latest multiple
of N ticks in ``RUN_DIR/checkpoint.pkl``, with the resolved scenario (its source file and
``--set`` overrides). ``resume`` reads those, and runs the same scenario with
``--restart RUN_DIR/checkpoint.pkl`` into ``--out`` (default ``<RUN_DIR>-from-<tick>/``, a
new folder next to the first: its ``run.mcap`` holds the ticks from the checkpoint on, and
its ``summary.json`` the figures of the whole run, equal to an uninterrupted run's —
``tests/integration/test_reliability_resume.py``). Everything else is ``vortexhub run``'s:
the same checks before anything runs, the same exit codes.

A checkpoint is a pickle: resume only run folders you trust (like a scenario's local
modules, it can run code).
"""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import Annotated

import typer

__all__ = ["resume_command"]


def resume_command(
        run_dir: Annotated[Path, typer.Argument(help="A run folder with a checkpoint.pkl "
                                                     "(written by --checkpoint-every N).")],
        out: Annotated[Path | None, typer.Option(
            "--out", "-o", help="Folder of the continued run (default <RUN_DIR>-from-<tick>/)."
        )] = None,
        quiet: Annotated[bool, typer.Option(
            "--quiet", "-q", help="No progress bar and no figures table.")] = False,
        checkpoint_every: Annotated[int | None, typer.Option(
            "--checkpoint-every", min=1, help="Go on writing checkpoint.pkl every N ticks "
                                              "(in the new folder).")] = None,
) -> None:
    """Continue a run from the checkpoint.pkl in its folder (same figures as unbroken)."""
    from vortexhub.cli import EXIT_CONFIG, run

    ckpt = Path(run_dir) / "checkpoint.pkl"
    try:
        with ckpt.open("rb") as fh:
            data = pickle.load(fh)
        config = data["config"]
        source, overrides = config["source"], list(config.get("overrides") or [])
        tick = int(data["state"]["tick"])
    except FileNotFoundError:
        typer.echo(f"resume: {ckpt}: no checkpoint here (run with --checkpoint-every N to "
                   "write one)", err=True)
        raise typer.Exit(EXIT_CONFIG) from None
    except Exception as exc:  # noqa: BLE001 - any unreadable file is one line, exit 2
        typer.echo(f"resume: {ckpt}: not a readable vortexhub checkpoint "
                   f"({type(exc).__name__}: {exc})", err=True)
        raise typer.Exit(EXIT_CONFIG) from None
    from vortexhub.rundir import remove_scratch

    remove_scratch(run_dir)  # what the stopped run left in its scratch folder
    out = out if out is not None else Path(f"{Path(run_dir)}-from-{tick}")
    run(source, out=out, set_=overrides, quiet=quiet, checkpoint_every=checkpoint_every,
        restart=ckpt, force=False)
