"""What every ``handspring`` command module shares: the consoles, error exit, overwrite refusal."""

from __future__ import annotations

import sys
from pathlib import Path

import typer
from rich.console import Console
from rich.markup import escape

from handspring.errors import InputError

REDIRECTED_WIDTH = 200  # columns when output goes to a file or pipe (rich would assume 80 and cut numbers)


def _console(stream, stderr: bool = False) -> Console:
    return Console(stderr=stderr, width=None if stream.isatty() else REDIRECTED_WIDTH)


console = _console(sys.stdout)
err_console = _console(sys.stderr, stderr=True)


def fail(exc: Exception, code: int = 2):
    """Print ``exc`` as an error and exit with ``code`` (2 bad input, 3 failed simulation)."""
    err_console.print("[bold red]error:[/] " + escape(str(exc)))
    raise typer.Exit(code)


def refuse_overwrite(force: bool, *outputs: Path | None) -> None:
    """InputError for the first existing output unless ``--force`` was given."""
    for out in outputs:
        if out is not None and Path(out).exists() and not force:
            raise InputError(out, "(output)", "exists; pass --force to overwrite")
