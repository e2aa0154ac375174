"""Data in and out: ``handspring trials``, ``handspring export``, ``handspring plot``, ``handspring report``."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from rich.table import Table

from handspring.cli.options import command_errors, console, refuse_overwrite
from handspring.common.errors import InputError
from handspring.trials.origin import origin_label

trials_app = typer.Typer(help="Inspect and regenerate trials.", no_args_is_help=True)


def resolve_any_trial(spec: str):
    """("vault"|"landing", TOML path) of a trial path or demo:NAME."""
    from handspring.common.toml_input import read_toml
    from handspring.trials.landing_trial import resolve_landing_trial
    from handspring.trials.vault_trial import resolve_trial

    if spec.startswith("demo:landing-"):
        return "landing", resolve_landing_trial(spec)
    if spec.startswith("demo:"):
        return "vault", resolve_trial(spec)
    path = resolve_trial(spec)
    return ("landing" if read_toml(path).get("trial", {}).get("kind") == "landing" else "vault"), path


def load_any_trial(spec: str):
    """A vault or landing trial from a path or demo:NAME: ("vault"|"landing", trial)."""
    from handspring.trials.landing_trial import load_landing_trial
    from handspring.trials.vault_trial import load_vault_trial

    kind, path = resolve_any_trial(spec)
    return kind, (load_landing_trial(path) if kind == "landing" else load_vault_trial(path))


@trials_app.command("show")
def trials_show_cmd(trial: str = typer.Argument(..., help="trial TOML file or demo:NAME")):
    """Summarise a trial: origin, sampling, initial conditions and measured quantities."""
    with command_errors():
        kind, t = load_any_trial(trial)
    table = Table(title=f"{getattr(t, 'kind', kind)} trial {t.name}", show_header=False)
    table.add_column("field")
    table.add_column("value")
    origin = "GENERATED demonstration data (not recorded)" if t.origin == "generated" else t.origin
    table.add_row("origin", origin)
    table.add_row("description", t.description)
    if kind == "vault":
        import numpy as np

        time = np.asarray(t.time)
        table.add_row("kinematics", f"{time.size} samples, {time[0]:.3f} to {time[-1]:.3f} s "
                      f"({1 / np.median(np.diff(time)):.0f} Hz): {', '.join(t.joint_angles)}")
        ini = t.initial
        table.add_row("initial", f"t = {ini.time} s, CoM ({ini.com_position[0]:.3f}, {ini.com_position[1]:.3f}) m, "
                      f"v ({ini.com_velocity[0]:.2f}, {ini.com_velocity[1]:.2f}) m/s, trunk "
                      f"{np.degrees(ini.trunk_angle):.1f}°")
        table.add_row("measured histories", ", ".join(t.measured_histories) or "none")
        if t.measured is not None:
            from handspring.trials.vault_trial import measured_unit

            for k, v in t.measured.model_dump().items():
                if v is not None:
                    unit = measured_unit(k)
                    value = np.degrees(v) if unit.startswith("deg") else np.asarray(v, float)
                    table.add_row(f"measured {k}", f"{np.round(value, 5).tolist()} {unit}")
        if t.landing_file:
            table.add_row("measured landing", f"{t.landing_file} (landing trial)")
    else:
        import numpy as np

        table.add_row("vault", t.vault)
        table.add_row("forces", f"{t.force_time.size} samples to {t.force_time[-1]:.3f} s "
                      f"({1 / np.median(np.diff(t.force_time)):.0f} Hz); peak VGRF {t.vgrf.max():.0f} N, "
                      f"HGRF {t.hgrf.min():.0f} to {t.hgrf.max():.0f} N")
        table.add_row("kinematics", f"{t.kinematics_time.size} samples "
                      f"({1 / np.median(np.diff(t.kinematics_time)):.0f} Hz): {', '.join(t.angles)}")
        for a, v in t.angles.items():
            table.add_row(f"{a} angle", f"{v[0]:.1f}° to {v[-1]:.1f}° (range {np.ptp(v):.1f}°)")
    console.print(table)


@trials_app.command("make-demo")
def trials_make_demo_cmd(out: Path = typer.Option(..., help="directory for the regenerated demo trials"),
                         force: bool = typer.Option(False, help="overwrite existing files")):
    """Regenerate the demonstration trials (GENERATED) from their documented scripts."""
    from handspring.trials import demo_landing, demo_vault, demo_whole_vault

    with command_errors():
        for name in (*demo_vault.DEMOS, *demo_landing.DEMOS, demo_whole_vault.NAME):
            refuse_overwrite(force, out / f"{name}.toml")
        refuse_overwrite(force, out / demo_whole_vault.LANDING_DIR / "landing.toml")
    paths = demo_vault.generate(out) + demo_landing.generate(out) + demo_whole_vault.generate(out)
    for p in paths:
        console.print(f"wrote {p}")
    console.print("[bold yellow]these trials are GENERATED demonstration data, not recorded performances[/]")


def export_cmd(result: Path = typer.Argument(..., help="a result saved with --save (.npz or .csv)"),
               out: Path = typer.Option(..., help="output: .csv, .npz, .parquet, .mot (OpenSim motion) or .osim "
                                        "(OpenSim model of the gymnast, on which the .mot plays)"),
               with_apparatus: bool = typer.Option(False, help=".osim: the table or mat bodies keep their mass "
                                                   "(without it the model's mass and mass centre are the gymnast's)"),
               force: bool = typer.Option(False, help="overwrite an existing file")):
    """Export a saved result to CSV, Parquet, an OpenSim motion file or an OpenSim model."""
    from handspring.common.files import check_suffix
    from handspring.export.opensim_mot import write_mot
    from handspring.export.results import load_result
    from handspring.export.tables import FORMATS, write_table

    with command_errors():
        check_suffix(out, FORMATS, "--out")
        refuse_overwrite(force, out)
        saved = load_result(result)
        if out.suffix.lower() == ".osim":
            from handspring.export.opensim_model import write_osim

            write_osim(saved.model_tree(), out, f"handspring_{saved.kind}", with_apparatus)
        elif out.suffix.lower() == ".mot":
            coords = saved.coordinates_for_motion()
            write_mot(out, saved.columns["time_s"], {k: v for k, (v, _) in coords.items()},
                      name=f"handspring {saved.kind} ({saved.data_origin})")
        else:
            write_table(out, saved.columns, saved.meta, overwrite=True)
    console.print(f"wrote {out} ({saved.kind}; data origin: {saved.data_origin})")


def plot_cmd(results: list[Path] = typer.Argument(..., help="one or more results saved with --save (.npz or .csv); "
                                                  "several vault results are drawn on one comparison figure"),
             out: Path = typer.Option(..., help="figure file (.png, .pdf, .svg)"),
             vs: str | None = typer.Option(None, help="trial to draw beside the result (TOML or demo:NAME)"),
             emg: Path | None = typer.Option(None, help="EMG envelope file (handspring subject emg): draw the "
                                             "landing result's activations over it (the paper's Figure 7)"),
             emg_map: str | None = typer.Option(None, "--map", help="with --emg: muscle=joint.side pairs "
                                                "(default: the paper's six muscles)"),
             emg_touchdown_s: float | None = typer.Option(None, help="with --emg: touchdown on the EMG clock (s; "
                                                          "default the file's touchdown_s, else 0)"),
             force: bool = typer.Option(False, help="overwrite an existing file")):
    """Draw the paper's figures for a saved vault or landing result (several vault results: Figures 6–7;
    --emg: a landing's activations over EMG envelopes, the landing paper's Figure 7)."""
    from handspring.common.files import FIGURE_SUFFIXES, check_suffix
    from handspring.export.results import load_result

    with command_errors():
        check_suffix(out, FIGURE_SUFFIXES, "--out")
        refuse_overwrite(force, out)
        saved = [load_result(r) for r in results]
        trial = load_any_trial(vs)[1] if vs else None
        kinds = {s.kind for s in saved}
        if emg is not None or emg_map is not None or emg_touchdown_s is not None:
            _plot_emg_overlay(saved, emg, emg_map, emg_touchdown_s, out)
        elif len(saved) > 1 and kinds != {"vault"}:
            raise InputError(results[0], "kind", f"several results are compared only for the vault; got {sorted(kinds)}")
        elif len(saved) > 1:
            _plot_vault_comparison(saved, results, trial, out)
        else:
            from handspring.viz.saved_figures import plot_saved

            plot_saved(saved[0], out, trial if saved[0].kind != "whole-vault" else None)
    console.print(f"wrote {out}")


def _plot_emg_overlay(saved, emg, emg_map, touchdown_s, out):
    """``plot RESULT --emg ENVELOPES``: one landing result's activations over the EMG envelopes."""
    from handspring.subject.emg import mapped_muscles, parse_generator_map, read_envelopes
    from handspring.viz.emg_figures import plot_emg_overlay

    if emg is None:
        raise InputError("<command line>", "--map/--emg-touchdown-s", "need --emg (an envelope file)")
    if len(saved) != 1 or saved[0].kind != "landing":
        raise InputError(saved[0].path, "kind", "--emg draws one landing result (handspring simulate landing "
                         f"--save); got {len(saved)} result(s) of kind {sorted({s.kind for s in saved})}")
    envelopes = read_envelopes(emg)
    mapping = mapped_muscles(list(envelopes.envelope), parse_generator_map(emg_map), emg_map is not None, emg)
    touchdown = touchdown_s if touchdown_s is not None else (envelopes.touchdown_s or 0.0)
    plot_emg_overlay(saved[0].columns, saved[0].meta, envelopes, mapping, touchdown, out, str(saved[0].path))


def _plot_vault_comparison(saved, paths, trial, out):
    from handspring.viz.plots import plot_vault_comparison

    labels = [f"{s.meta.get('friction', '?')} ({p.name})" for s, p in zip(saved, paths)]
    measured = dict(trial.measured_histories, time=trial.time) if trial is not None else None
    origins = {s.data_origin for s in saved} | ({trial.origin} if trial is not None else set())
    note = ", ".join(origin_label(o) for o in sorted(origins))
    trials = sorted({str(s.meta.get("trial", "?")) for s in saved})
    plot_vault_comparison(list(zip(labels, (s.columns for s in saved))), out, measured,
                          f"Table contact, trial {', '.join(trials)}: {' vs '.join(labels)}\n({note})")


def report_cmd(directory: Path = typer.Argument(..., help="a result file saved with --save (.npz or .csv), or a "
                                              "match, optimise, identify or reproduce directory"),
               out: Path | None = typer.Option(None, help="HTML file (default: DIR/report.html, or RESULT.html)"),
               force: bool = typer.Option(False, help="overwrite an existing report")):
    """Write one self-contained HTML page: figures, parameter and score tables, run times, versions, origin."""
    from handspring.report.html import build_report

    with command_errors():
        path = build_report(directory, out, overwrite=force)
    console.print(f"wrote {path}")


def animate_cmd(result: Path = typer.Argument(..., help="a result saved with --save (.npz or .csv)"),
                out: Path = typer.Option(..., help="animation file: .gif or .mp4"),
                vs: str | None = typer.Option(None, help="trial whose recorded figure is drawn too (TOML or demo:NAME)"),
                sequence_out: Path | None = typer.Option(None, "--sequence", help="also write a graphics sequence "
                                                         "(PNG; with --vs recorded above, simulated below)"),
                force: bool = typer.Option(False, help="overwrite existing files")):
    """Animate the stick figure, the surface and the contact force of a saved result (and a recorded figure)."""
    from rich.progress import Progress

    from handspring.export.results import load_result
    from handspring.viz.animation import animate, check_outputs, sequence

    with command_errors():
        refuse_overwrite(force, out, sequence_out)
        saved = load_result(result)
        check_outputs(saved.meta, out, sequence_out)
        recorded = _recorded(saved, vs) if vs else None
        if sequence_out is not None:  # quick: its input errors show before the long render
            sequence(saved.columns, saved.meta, sequence_out, recorded=recorded)
        with Progress(transient=True, console=console) as bar:
            task = bar.add_task("rendering frames", total=None)
            animate(saved.columns, saved.meta, out, progress=lambda i, n: bar.update(task, completed=i + 1, total=n),
                    recorded=recorded)
    console.print(f"wrote {out}" + (f" and {sequence_out}" if sequence_out else "")
                  + (f" (recorded figure: {recorded.label})" if recorded else ""))


def _recorded(saved, vs: str):
    """The recorded figure of trial ``vs`` for the saved result (viz.animation.Recorded)."""
    from handspring.trials.recorded_pose import recorded_for
    from handspring.viz.animation import Recorded

    kind, path = resolve_any_trial(vs)
    trial = load_any_trial(str(path))[1]
    return Recorded(*recorded_for(saved, kind, trial, path), label=trial.origin_label)


@trials_app.command("import")
def trials_import_cmd(
    source: Path = typer.Argument(..., help="joint angles: .csv (time_s, <joint>_deg), .mot/.sto, or .c3d markers"),
    template: str = typer.Option(..., help="vault trial giving the initial state and measurements (TOML or demo:NAME)"),
    out: Path = typer.Option(..., help="the new trial (TOML; its CSV is written beside it)"),
    smooth: str = typer.Option("gcv", help="gcv (quintic, Woltring's GCV) | none (keep the samples)"),
    mapping: str | None = typer.Option(None, "--map", help="column or marker renames, e.g. 'r_knee=knee,RSHO=shoulder'"),
    origin: str = typer.Option("recorded", help="recorded | generated: where the imported data came from"),
    forward: str = typer.Option("X", help="C3D axis pointing forward"),
    up: str = typer.Option("Z", help="C3D axis pointing up"),
    force: bool = typer.Option(False, help="overwrite existing files"),
):
    """Build a vault trial from lab joint angles (CSV, OpenSim .mot/.sto, C3D markers) and a template trial."""
    from rich.progress import Progress

    from handspring.trials.import_trial import import_vault_trial

    with command_errors():
        refuse_overwrite(force, out)
        names = dict(pair.split("=", 1) for pair in mapping.split(",")) if mapping else None
        with Progress(transient=True, console=console) as bar:
            task = bar.add_task("smoothing joint angles (GCV)", total=4)
            trial, report = import_vault_trial(source, template, smooth, names, origin, forward, up,
                                               lambda: bar.advance(task))
        from handspring.trials.vault_trial import save_vault_trial

        save_vault_trial(trial, out, overwrite=force)
    t = Table(title=f"imported {source.name} → {out.name} ({origin} data)")
    for col in ("joint", "samples", "GCV noise SD (°)", "degrees of freedom"):
        t.add_column(col, justify="left" if col == "joint" else "right")
    for joint, r in report.items():
        t.add_row(joint, str(r["samples"]), f"{r['noise_sd_deg']:.3f}" if r["noise_sd_deg"] is not None else "-",
                  f"{r['dof']:.1f}" if r["dof"] is not None else "-")
    console.print(t)
    console.print(f"wrote {out}")


@trials_app.command("inspect")
def trials_inspect_cmd(source: Path = typer.Argument(..., help="a C3D file"),
                       json_out: bool = typer.Option(False, "--json", help="print one JSON object")):
    """List what a C3D file holds (markers, analog channels, force platforms, rates, units, frames)."""
    from handspring.trials.c3d_platforms import inspect_c3d

    with command_errors():
        info = inspect_c3d(source)
    if json_out:
        typer.echo(json.dumps(info))
        return
    frames = info["frames"]
    console.print(f"{source}: {frames['count']} frames ({frames['first']}-{frames['last']}) at "
                  f"{info['point_rate_hz']:g} Hz, points in {info['point_units']}; analogs at "
                  f"{info['analog_rate_hz']:g} Hz")
    console.print(f"markers ({len(info['markers'])}): " + (", ".join(info["markers"]) or "none"))
    console.print(f"analog channels ({len(info['analogs'])}): "
                  + (", ".join(f"{a['label']} [{a['unit']}]" for a in info["analogs"]) or "none"))
    t = Table(title="force platforms")
    for col in ("plate", "type", "channels", "corners", "origin"):
        t.add_column(col)
    for p in info["platforms"]:
        t.add_row(str(p["number"]), str(p["type"]), ", ".join(p["channels"]), str(p["corners"]), str(p["origin"]))
    console.print(t if info["platforms"] else "force platforms: none")


@trials_app.command("import-landing")
def trials_import_landing_cmd(
    source: Path = typer.Argument(..., help="C3D file with sagittal markers and force-plate channels"),
    vault: str = typer.Option(..., help="backward | forward (selects the model's touchdown and activations)"),
    out: Path = typer.Option(..., help="the new landing trial (TOML; two CSVs are written beside it)"),
    origin: str = typer.Option("recorded", help="recorded | generated"),
    fx: str = typer.Option("Fx", help="analog channel of the horizontal ground reaction (N)"),
    fz: str = typer.Option("Fz", help="analog channel of the vertical ground reaction (N)"),
    plate_sign: float = typer.Option(1.0, help="-1 if the channels hold the force on the plate"),
    plate: int | None = typer.Option(None, help="force platform N (1-based) of FORCE_PLATFORM, instead of --fx/--fz "
                                     "(`handspring trials inspect FILE` lists them)"),
    travel: float = typer.Option(1.0, help="+1 if the gymnast travels along +forward, -1 otherwise"),
    facing: float = typer.Option(1.0, help="+1 if the gymnast faces +forward, -1 otherwise"),
    mapping: str | None = typer.Option(None, "--map", help="marker renames, e.g. 'RTOE=toe,RANK=ankle'"),
    forward: str = typer.Option("X", help="C3D axis pointing forward"),
    up: str = typer.Option("Z", help="C3D axis pointing up"),
    force: bool = typer.Option(False, help="overwrite existing files"),
):
    """Build a landing trial from a C3D file (markers -> joint and trunk angles; plate -> GRFs)."""
    from handspring.trials.landing_import import import_landing_c3d
    from handspring.trials.landing_trial import save_landing_trial

    with command_errors():
        refuse_overwrite(force, out)
        if origin not in ("recorded", "generated"):
            raise InputError("<command line>", "--origin", f"must be recorded or generated, got {origin!r}")
        names = dict(pair.split("=", 1) for pair in mapping.split(",")) if mapping else None
        trial = import_landing_c3d(source, vault, name=out.stem, origin=origin, fx=fx, fz=fz, plate_sign=plate_sign,
                                   travel=travel, facing=facing, forward=forward, up=up, labels=names, plate=plate)
        save_landing_trial(trial, out, overwrite=force)
    console.print(f"wrote {out}: {trial.force_time.size} force samples, {trial.kinematics_time.size} frames "
                  f"({origin} data)")
