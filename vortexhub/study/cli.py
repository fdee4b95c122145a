"""``vortexhub sweep STUDY.yaml``: the command (registered at the end of ``vortexhub/cli.py``).

Exit codes: 0 every case finished; 1 some case failed (recorded in the table, the others ran);
2 the study file or every case's scenario has problems (listed, nothing run); 130 interrupted
(what had finished is recorded; run the same command again to finish).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.markup import escape
from rich.progress import (
    BarColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

__all__ = ["sweep_command"]

EXIT_FAILED, EXIT_CONFIG, EXIT_INTERRUPTED = 1, 2, 130


class SweepProgress:
    """A rich progress bar of a sweep: cases done and failed of those to run, elapsed, ETA."""

    def __init__(self, console: Console):
        self.console = console
        self.progress = Progress(
            TextColumn("[bold]{task.description}"), BarColumn(),
            TextColumn("{task.completed:.0f}/{task.total:.0f} cases"),
            TextColumn("[green]{task.fields[ok]} done[/] [red]{task.fields[failed]} failed[/]"),
            TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn(),
            console=console, transient=False)
        self.task = None
        self.ok = self.failed = 0

    def start(self, todo: int, done: int, where: str) -> None:
        """Called by :func:`~vortexhub.study.sweep.sweep` before the first task."""
        if done:
            self.console.print(f"{done} case{'s' if done != 1 else ''} finished before: skipped")
        if not todo:
            self.console.print("nothing to run (--rerun runs every case again)")
            return
        if where:
            self.console.print(f"running {todo} case{'s' if todo != 1 else ''} on {where}",
                               highlight=False)
        self.progress.start()
        self.task = self.progress.add_task("sweep", total=max(todo, 1), ok=0, failed=0)

    def case(self, case, outcome: dict) -> None:
        """Called as each case ends."""
        if self.task is None:
            return
        if outcome["status"] == "ok":
            self.ok += 1
        else:
            self.failed += 1
            self.progress.console.print(f"[red]failed[/] {escape(case.id)}: "
                                        f"{escape(str(outcome.get('error', ''))[:400])}")
        self.progress.update(self.task, advance=1, ok=self.ok, failed=self.failed)

    def stop(self) -> None:
        """Close the bar."""
        self.progress.stop()


def _print_table(console: Console, report) -> None:
    from rich.table import Table

    rows = report.rows
    if not rows:
        return
    study = report.study
    skip = {"run_status", "error", "threads", "host", "run_dir", "case_key", "run_wall_s"}
    cols = [k for k in rows[0] if k not in skip and not k.endswith("_ref")]
    table = Table(title=f"{study.folder_name}: {len(rows)} cases", header_style="bold")
    for c in cols:
        table.add_column(c, justify="left" if c in ("case_id", "status") else "right")
    for r in rows:
        cells = []
        for c in cols:
            v = r.get(c)
            if isinstance(v, float):
                cells.append(f"{100 * v:+.1f} %" if c.endswith("_err") else
                             f"{v:.0f}" if c == "wall_s" else f"{v:.5g}")
            else:
                cells.append("" if v is None else str(v))
        table.add_row(*(escape(x) for x in cells))
    console.print(table)


def sweep_command(
        study: Annotated[str, typer.Argument(
            help="Study YAML file, or a packaged study (studies/weber_alpha.yaml, "
                 "weber_alpha).")],
        out: Annotated[Path | None, typer.Option(
            "--out", "-o", help="Study folder (default studies/<name>/).")] = None,
        scheduler: Annotated[str | None, typer.Option(
            "--scheduler", help="Address of a running dask scheduler, e.g. "
                                "tcp://127.0.0.1:8786 (default: a local cluster).")] = None,
        scheduler_file: Annotated[Path | None, typer.Option(
            "--scheduler-file", help="A dask scheduler file (dask scheduler "
                                     "--scheduler-file FILE).")] = None,
        workers: Annotated[int | None, typer.Option(
            "--workers", min=1, help="Local cluster: workers (default: one per case up to "
                                     "the cores).")] = None,
        threads: Annotated[int | None, typer.Option(
            "--threads-per-case", min=1, help="Numba threads of each case (default: cores "
                                              "// workers).")] = None,
        set_: Annotated[list[str] | None, typer.Option(
            "--set", "-s", metavar="KEY=VALUE",
            help="Add an override to every case (after the study's set), e.g. --set "
                 "run.steps=2 (repeatable).")] = None,
        rerun: Annotated[bool, typer.Option(
            "--rerun", help="Run every case again, also those that finished.")] = False,
        list_cases: Annotated[bool, typer.Option(
            "--list", help="Print the cases and their overrides; run nothing.")] = False,
        quiet: Annotated[bool, typer.Option(
            "--quiet", "-q", help="No progress bar and no table.")] = False,
) -> None:
    """Run a parameter study on dask.distributed: each case a run folder, one results table."""
    from vortexhub.core.config import ConfigError
    from vortexhub.study.cases import expand
    from vortexhub.study.schema import load_study
    from vortexhub.study.sweep import sweep

    console = Console()
    if scheduler and scheduler_file:
        typer.echo("give --scheduler or --scheduler-file, not both", err=True)
        raise typer.Exit(EXIT_CONFIG)
    try:
        loaded = load_study(study, set_ or [])
    except ConfigError as exc:
        _problems(exc)
        raise typer.Exit(EXIT_CONFIG) from None
    if list_cases:
        for case in expand(loaded):
            typer.echo(f"{case.id}: " + " ".join(f"--set {o}" for o in case.overrides))
        return
    bar = None if quiet else SweepProgress(console)
    try:
        report = sweep(loaded, out=out, scheduler=scheduler, scheduler_file=scheduler_file,
                       workers=workers, threads=threads, rerun=rerun,
                       on_start=bar.start if bar else None, on_case=bar.case if bar else None)
    except ConfigError as exc:
        _problems(exc)
        raise typer.Exit(EXIT_CONFIG) from None
    except KeyboardInterrupt:
        typer.echo("interrupted: the finished cases are recorded; the same command finishes "
                   "the study", err=True)
        raise typer.Exit(EXIT_INTERRUPTED) from None
    finally:
        if bar is not None and bar.task is not None:
            bar.stop()
    if not quiet:
        _print_table(console, report)
    n_ok = sum(r["status"] == "ok" for r in report.rows)
    typer.echo(f"{n_ok}/{len(report.rows)} cases finished, {len(report.failed)} failed this "
               f"time, {len(report.skipped)} skipped; wall {report.wall_s:.1f} s -> "
               f"{report.folder / 'results.csv'}")
    raise typer.Exit(0 if report.ok else EXIT_FAILED)


def _problems(exc) -> None:
    n = len(exc.problems)
    typer.echo(f"{n} problem{'s' if n != 1 else ''} found; nothing was run:", err=True)
    for problem in exc.problems:
        typer.echo(f"  {problem}", err=True)
