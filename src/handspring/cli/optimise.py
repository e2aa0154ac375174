"""``handspring optimise vault``: the contact technique that maximises the whole vault's
rotation, height or distance within landing-load limits (Typer sub-command)."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.table import Table

from handspring.cli.options import command_errors, console, warm_kernels

optimise_app = typer.Typer(help="Search techniques: torque-driven joints, whole-vault objectives.",
                           no_args_is_help=True)


@optimise_app.callback()
def _optimise_compiled_first(ctx: typer.Context) -> None:
    warm_kernels("optimise", ctx.invoked_subcommand)


@optimise_app.command("vault")
def optimise_vault_cmd(
    objective: str = typer.Option("rotation", help="rotation (forward, in flight) | height (peak CoM) | distance "
                                  "(CoM travel in flight)"),
    max_load: list[str] = typer.Option([], help="landing-load limit NAME=VALUE (N or N·m; per limb, the plate forces "
                                       "for both feet), repeatable: vgrf, hgrf, ankle_jrf, knee_jrf, hip_jrf, "
                                       "shoulder_jrf, thigh_bending, shank_bending"),
    joints: str = typer.Option("hip", help="comma-separated torque-driven joints (shoulder, hip, knee)"),
    evaluations: int = typer.Option(..., help="whole-vault simulations to spend (whole generations)"),
    optimizer: str = typer.Option("cmaes", help="cmaes | ga (docs/technique.md: CMA-ES finds more rotation in "
                                  "the same budget)"),
    population: int = typer.Option(32, help="population per generation"),
    trial: str = typer.Option("demo:vault-L1", help="vault trial whose other joints and initial conditions are kept"),
    friction: str = typer.Option("two-state", help="two-state | pseudo-coulomb"),
    landing_model: int = typer.Option(3, help="landing model: 1 | 2 | 3"),
    subject: str = typer.Option("demo:subject", help="subject file for both models' segments and the strength"),
    balance_margin: float = typer.Option(0.05, help="a held landing: the extrapolated CoM at most this far (m) "
                                         "outside the feet 100 ms after touchdown"),
    flight: bool = typer.Option(False, help="also choose the flight's landing preparation (hip and knee targets, "
                                "timing)"),
    landing: bool = typer.Option(False, help="also choose the landing's 32 muscle activations (written to "
                                 "best_landing_activations.toml)"),
    workers: int = typer.Option(1, help="local worker processes"),
    scheduler: str | None = typer.Option(None, help="Dask scheduler address (instead of local workers)"),
    seed: int = typer.Option(0, help="random seed (recorded in run.json)"),
    out: Path = typer.Option(..., help="output directory (checkpoints, best.toml, history.csv, run.json, figure)"),
    resume: bool = typer.Option(False, help="continue the run checkpointed in --out"),
    progress: bool = typer.Option(True, help="show the progress bar"),
):
    """Optimise the activation profiles of torque-driven joints during table contact."""
    with command_errors():
        from handspring.technique.objective import parse_limits
        from handspring.technique.optimise import run_vault_optimisation
        from handspring.viz.technique_plots import write_technique_figure

        limits = parse_limits(max_load)
        run = run_vault_optimisation(trial, [j.strip() for j in joints.split(",") if j.strip()], objective, limits,
                                     evaluations, optimizer, population, workers, scheduler, seed, out, resume,
                                     friction, landing_model, subject, balance_margin, progress, flight, landing)
        if "error" in run.best:
            console.print(f"[bold red]every technique tried failed[/]: {run.best['error']}")
            raise typer.Exit(3)
        figure = write_technique_figure(run, out)
    _print_run(run, figure)


def _print_run(run, figure: Path) -> None:
    from handspring.technique.objective import LOADS, OBJECTIVES, TRUNK_TOLERANCE_DEG, TRUNK_TOUCHDOWN_DEG

    name, unit = OBJECTIVES[run.objective.objective]
    t = Table(title=f"{name} ({unit}): start technique against the best found")
    for col in ("quantity", "start", "best", "limit"):
        t.add_column(col, justify="left" if col == "quantity" else "right")
    start, best = run.start, run.best
    trunk_window = f"{TRUNK_TOUCHDOWN_DEG - TRUNK_TOLERANCE_DEG:.0f}..{TRUNK_TOUCHDOWN_DEG + TRUNK_TOLERANCE_DEG:.0f}"
    for key, label, limit in (("value", f"{name} ({unit})", ""), ("flight_time_s", "flight time (s)", ""),
                              ("balance_m", "extrapolated CoM outside the feet at 100 ms (m)",
                               f"{run.objective.balance_margin_m:.2f}"),
                              ("trunk_touchdown_deg", "trunk at touchdown (°, + leaning back)", trunk_window),
                              ("min_knee_deg", "smallest knee angle in the landing (°)", ""),
                              ("min_hip_deg", "smallest hip angle in the landing (°)", "")):
        t.add_row(label, _cell(start, key), _cell(best, key), limit)
    for load in LOADS:
        limit = run.objective.limits.get(load)
        t.add_row(f"{load} ({LOADS[load][1]})", f"{start['loads'][load]:.0f}" if "loads" in start else "-",
                  f"{best['loads'][load]:.0f}", f"{limit:.0f}" if limit else "")
    console.print(t)
    r = run.result
    verdict = "[bold green]feasible[/]" if best["feasible"] else (
        "[bold red]INFEASIBLE[/]: no technique found meets " + ", ".join(best["violations"]) + "; the least violating shown")
    written = ", ".join(f"{r.out}/{name}" for name in ("best.toml", "best_landing_activations.toml")
                        if (r.out / name).is_file())
    console.print(f"{verdict}. {r.n_evaluations} whole vaults ({r.n_replayed} from the checkpoint) in "
                  f"{r.wall_time_s:.1f} s; wrote {written} and {figure}; trial: {run.origin} data")


def _cell(components: dict, key: str) -> str:
    return "-" if key not in components else f"{components[key]:.3f}"
