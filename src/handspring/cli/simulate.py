"""``handspring simulate vault`` and ``handspring simulate landing``: one simulation, its tables or
JSON summary, and optionally its figure and its time histories."""

from __future__ import annotations

import json
import math
from pathlib import Path

import typer
from rich.table import Table

from handspring.cli.options import command_errors, console, refuse_overwrite, warm_kernels
from handspring.common.errors import InputError

simulate_app = typer.Typer(help="Run one simulation.", no_args_is_help=True)


@simulate_app.callback()
def _compiled_first(ctx: typer.Context) -> None:
    warm_kernels("simulate", ctx.invoked_subcommand)


def _command_line_options(make, **kw):
    """Integrator options from command-line values; errors name the option."""
    try:
        return make(**kw)
    except InputError as exc:
        raise InputError("<command line>", "--" + exc.field.replace("_", "-"), exc.problem) from None


def _check_outputs(force: bool, plot: Path | None, save: Path | None) -> None:
    """Before simulating: ``--plot`` a figure suffix, ``--save`` a histories suffix (.csv, .npz), and
    neither an existing file unless ``--force``."""
    from handspring.common.files import FIGURE_SUFFIXES, check_suffix
    from handspring.export.tables import HISTORY_SUFFIXES

    check_suffix(plot, FIGURE_SUFFIXES, "--plot")
    check_suffix(save, HISTORY_SUFFIXES, "--save")
    refuse_overwrite(force, plot, save)


def _report(result, printer, json_out: bool, plot: Path | None, save: Path | None) -> None:
    """Print the JSON summary, or the tables and the files written."""
    if json_out:
        typer.echo(json.dumps(result.summary()))
        return
    printer(result)
    for label, path in (("figure", plot), ("histories", save)):
        if path is not None:
            console.print(f"wrote {label}: {path}")


def _load_vault_inputs(trial: str, friction: str | None, params: Path | None, subject: Path | None = None):
    from handspring.models.vault_parameters import FRICTION_KINDS, default_parameters, load_parameters
    from handspring.trials.vault_trial import load_vault_trial, resolve_trial

    if friction is not None and friction not in FRICTION_KINDS:
        raise InputError("<command line>", "--friction", f"must be one of {', '.join(FRICTION_KINDS)}, got {friction!r}")
    p = load_parameters(params) if params else default_parameters(friction or "two-state")
    if params and friction and p.friction != friction:
        raise InputError(params, "friction", f"the file is for '{p.friction}' but --friction {friction} was given")
    if subject is not None:
        from handspring.subject.subject_file import apply_to_vault, load_subject

        p = apply_to_vault(p, load_subject(subject))
    return load_vault_trial(resolve_trial(trial)), p


def _print_vault(result) -> None:
    origin = result.trial_origin
    note = " [bold yellow](GENERATED demonstration data, not a recorded performance)[/]" if origin == "generated" else ""
    console.print(f"trial [bold]{result.trial_name}[/]{note}; friction: [bold]{result.friction}[/]")
    tk = result.takeoff
    t = Table(title="take-off", show_header=True)
    t.add_column("quantity")
    t.add_column("value", justify="right")
    t.add_row("time (s)", f"{tk['time']:.4f}")
    t.add_row("contact time (s)", f"{result.contact_time:.4f}")
    t.add_row("CoM position (m)", f"({tk['com_position'][0]:.3f}, {tk['com_position'][1]:.3f})")
    t.add_row("CoM velocity (m/s)", f"({tk['com_velocity'][0]:.3f}, {tk['com_velocity'][1]:.3f})")
    t.add_row("trunk angle (°)", f"{math.degrees(tk['trunk_angle']):.2f}")
    t.add_row("trunk angular velocity (°/s)", f"{math.degrees(tk['trunk_angular_velocity']):.1f}")
    t.add_row("table angle (°)", f"{math.degrees(tk['table_angle']):.3f}")
    t.add_row("angular momentum (kg·m²/s)", f"{tk['angular_momentum']:.2f}")
    console.print(t)
    p = Table(title="friction phases", show_header=True)
    for c in ("state", "start (ms)", "end (ms)"):
        p.add_column(c, justify="right" if c != "state" else "left")
    for ph in result.phases:
        p.add_row(ph["state"], f"{ph['t_start'] * 1e3:.2f}", f"{ph['t_end'] * 1e3:.2f}")
    console.print(p)
    for b in result.bounces:
        console.print(f"bounce: every hand point off the table {b['start'] * 1e3:.2f}-{b['end'] * 1e3:.2f} ms, "
                      "then back on it (not a take-off)")
    console.print(f"{len(result.switches)} switches, {result.n_steps} steps, {result.n_rhs} RHS evaluations, "
                  f"{result.wall_time_s * 1e3:.2f} ms")


@simulate_app.command("vault")
def simulate_vault_cmd(
    friction: str | None = typer.Option(None, help="two-state | pseudo-coulomb (default: two-state, or the --params file's)"),
    trial: str = typer.Option("demo:vault-L1", help="trial TOML file, or demo:NAME (vault-L1, vault-L2, vault-L3)"),
    params: Path | None = typer.Option(None, help="parameter TOML file (default: the paper's Table 1 or 2)"),
    subject: Path | None = typer.Option(None, help="subject file (`handspring subject inertia`): the gymnast's own "
                                        "segments (and strength) instead of the defaults"),
    json_out: bool = typer.Option(False, "--json", help="print one JSON object instead of tables"),
    plot: Path | None = typer.Option(None, help="write the contact-phase figure (PNG, PDF or SVG)"),
    save: Path | None = typer.Option(None, help="write the full time histories (.csv or .npz)"),
    force: bool = typer.Option(False, help="overwrite existing output files"),
    method: str = typer.Option("dp5", help="integrator: dp5 (explicit) | rosw (Rosenbrock-W, stiff)"),
    rtol: float = typer.Option(1e-6, help="relative tolerance of the integrator"),
    atol: float = typer.Option(1e-8, help="absolute tolerance of the coordinates (m, rad); the velocities' is "
                                           "atol / --tolerance-time-scale"),
    tolerance_time_scale: float = typer.Option(0.01, help="s: the velocities' absolute tolerance is atol / this "
                                                          "(1 gives every state the same atol)"),
    takeoff_clearance: float = typer.Option(0.01, help="m: take-off is the last loss of contact once every hand "
                                                       "point is this far off the table (0: the first loss)"),
):
    """Simulate one vault table contact, from just before touchdown to take-off."""
    with command_errors():
        from handspring.integrate.simulate import SimulationOptions
        from handspring.models.vault import simulate_vault

        def make(**kw):
            options = SimulationOptions(**kw)
            options.validate()
            return options

        options = _command_line_options(make, rtol=rtol, atol=atol, tolerance_time_scale=tolerance_time_scale,
                                        method=method, takeoff_clearance=takeoff_clearance)
        _check_outputs(force, plot, save)
        t, p = _load_vault_inputs(trial, friction, params, subject)
        result = simulate_vault(t, p, options)
    if save is not None:
        from handspring.export.histories import save_vault_histories

        save_vault_histories(result, save, overwrite=True, parameters=p.model_dump(mode="json"))
    if plot is not None:
        from handspring.viz.plots import plot_vault_contact

        measured = dict(t.measured_histories, time=t.time) if t.measured_histories else None
        plot_vault_contact(result, plot, measured)
    _report(result, _print_vault, json_out, plot, save)


def _print_injury(view) -> None:
    t = Table(title="peak loads against injury thresholds (per limb)", show_header=True)
    for col in ("load", "peak", "threshold", "% of threshold"):
        t.add_column(col, justify="left" if col == "load" else "right")
    for r in view["loads"]:
        pct = f"{r['percent']:.0f}"
        t.add_row(r["load"], f"{r['peak']:.0f} {r['unit']}", f"{r['threshold']:.0f} {r['unit']}",
                  f"[bold red]{pct}[/]" if r["percent"] >= 100 else pct)
    for bone, mm in view["deformation_mm"].items():
        t.add_row(f"{bone} bending deformation", f"{mm:.1f} mm", "", "")
    console.print(t)
    console.print(f"thresholds: {view['thresholds']} (sources in the file; docs/injury-risk.md)")


def _print_landing(result) -> None:
    s = result.summary()
    console.print(f"landing after the [bold]{s['vault']}[/]-rotating vault, Model [bold]{s['model']}[/] "
                  f"({s['duration_s'] * 1e3:.0f} ms from touchdown; {s['data_origin']})")
    t = Table(title="peaks", show_header=True)
    t.add_column("quantity")
    t.add_column("value", justify="right")
    t.add_row("vertical GRF, both feet (N)", f"{s['peak_vgrf']:.0f}")
    t.add_row("horizontal GRF, both feet (N)", f"{s['peak_hgrf']:.0f}")
    for joint, v in s["peak_jrf_per_limb"].items():
        kind = " bone-on-bone" if s["model"] == 3 and joint != "shoulder" else ""
        t.add_row(f"{joint} reaction{kind}, per limb (N)", f"{v:.0f}")
    for bone, v in s["peak_bending_moment_per_limb"].items():
        t.add_row(f"mid-{bone} bending moment, per bone (N·m)", f"{v:.1f}")
    console.print(t)
    if "injury_risk" in s:
        _print_injury(s["injury_risk"])
    if "comparison" in s:
        c = s["comparison"]
        note = " [bold yellow](GENERATED demonstration data)[/]" if c["trial_origin"] == "generated" else ""
        sc = Table(title=f"score against {c['trial']}", show_header=True)
        for col in ("VGRF %", "HGRF %", "trunk °", "joint angles %", "joint angles °", "overall %"):
            sc.add_column(col, justify="right")
        sc.add_row(*(f"{c[k]:.1f}" for k in ("vgrf", "hgrf", "trunk", "joint_angles", "joint_angles_deg", "score")))
        console.print(sc)
        console.print(f"trial {c['trial']}{note}")
    console.print(f"{len(result.switches)} switches, {result.n_steps} steps, {result.n_rhs} RHS evaluations, "
                  f"{result.wall_time_s * 1e3:.2f} ms")


@simulate_app.command("landing")
def simulate_landing_cmd(
    model: int = typer.Option(1, help="1 torque generators | 2 with series elastic components | 3 lumped muscles"),
    vault: str | None = typer.Option(None, help="backward | forward (Table A7 touchdown, Table A8 activations); "
                                     "default: the --trial's vault, else backward"),
    trial: str | None = typer.Option(None, help="landing trial to compare with (TOML file or demo:landing-BR, "
                                     "demo:landing-FR): adds the score to the output and the trial to the figure"),
    activations: Path | None = typer.Option(None, help="activation TOML file (default: Table A8)"),
    params: Path | None = typer.Option(None, help="landing parameter TOML file (default: Tables A1-A8)"),
    thresholds: Path | None = typer.Option(None, help="injury thresholds TOML (default: the bundled published "
                                           "values, docs/injury-risk.md)"),
    subject: Path | None = typer.Option(None, help="subject file (`handspring subject inertia`): the gymnast's own "
                                        "segments (and strength) instead of the defaults"),
    json_out: bool = typer.Option(False, "--json", help="print one JSON object instead of tables"),
    plot: Path | None = typer.Option(None, help="write the landing figure (PNG, PDF or SVG)"),
    save: Path | None = typer.Option(None, help="write the full time histories (.csv or .npz)"),
    force: bool = typer.Option(False, help="overwrite existing output files"),
    method: str = typer.Option("dp5", help="integrator: dp5 (explicit) | rosw (Rosenbrock-W, stiff)"),
    rtol: float = typer.Option(None, help="relative tolerance (default: the landing default)"),
    atol: float = typer.Option(None, help="absolute tolerance of the coordinates (m, rad; default: the landing "
                                           "default); the velocities' is atol / --tolerance-time-scale"),
    tolerance_time_scale: float = typer.Option(0.01, help="s: the velocities' absolute tolerance is atol / this "
                                                          "(1 gives every state the same atol)"),
):
    """Simulate the first 100 ms of a landing on the multi-layer mat."""
    with command_errors():
        from handspring.models.landing import landing_options, simulate_landing
        from handspring.models.landing_activations import load_activations
        from handspring.models.landing_parameters import default_landing_parameters, load_landing_parameters
        from handspring.scoring.injury import bone_lengths, injury_risk, load_thresholds
        from handspring.scoring.landing import landing_components
        from handspring.trials.landing_trial import load_landing_trial, resolve_landing_trial

        if model not in (1, 2, 3):
            raise InputError("<command line>", "--model", f"must be 1, 2 or 3, got {model}")
        measured = load_landing_trial(resolve_landing_trial(trial)) if trial else None
        if measured is not None and vault is not None and vault != measured.vault:
            raise InputError("<command line>", "--vault", f"{vault} contradicts the trial's vault ({measured.vault})")
        vault = vault or (measured.vault if measured else "backward")
        if vault not in ("backward", "forward"):
            raise InputError("<command line>", "--vault", f"must be backward or forward, got {vault!r}")
        options = _command_line_options(landing_options, rtol=rtol, atol=atol,
                                        tolerance_time_scale=tolerance_time_scale, method=method)
        _check_outputs(force, plot, save)
        p = load_landing_parameters(params) if params else default_landing_parameters()
        if subject is not None:
            from handspring.subject.subject_file import apply_to_landing, load_subject

            p = apply_to_landing(p, load_subject(subject))
        acts = load_activations(activations, p) if activations else None
        result = simulate_landing(p, vault, model, acts, options)
        if measured is not None:
            result.comparison = {"trial": measured.name, "trial_origin": measured.origin,
                                 **landing_components(result, measured)}
        result.injury_risk = injury_risk(result.summary(), bone_lengths(p), load_thresholds(thresholds))
    if save is not None:
        from handspring.export.histories import save_landing_histories
        from handspring.models.landing import default_activations

        used = acts if acts is not None else default_activations(p, vault)
        save_landing_histories(result, save, overwrite=True, parameters={
            "model": model, "vault": vault, "params_file": str(params) if params else "Tables A1-A8 (default)",
            "activations (joint, extensor/flexor, A_i T_i A_u T_u)": used.tolist()})
    if plot is not None:
        from handspring.viz.landing_plots import plot_landing

        plot_landing(result, plot, measured.plot_series() if measured else None,
                     measured.origin_label if measured else None, result.injury_risk)
    _report(result, _print_landing, json_out, plot, save)


@simulate_app.command("whole-vault")
def simulate_whole_vault_cmd(
    trial: str = typer.Option("demo:whole-vault", help="vault or whole-vault trial: TOML file or demo:NAME"),
    friction: str = typer.Option("two-state", help="two-state | pseudo-coulomb"),
    params: Path | None = typer.Option(None, help="vault parameter TOML file (default: the paper's Table 1 or 2)"),
    landing_model: int = typer.Option(3, help="landing model: 1 torque generators | 2 with SECs | 3 lumped muscles"),
    activations: Path | None = typer.Option(None, help="landing activation TOML file (default: Table A8, forward)"),
    flight: str = typer.Option("auto", help="the angle-driven joints in the air: recorded (the trial's own angles; "
                               "a whole-vault trial) | preparation (hips and knees step to a landing posture) | "
                               "locked | auto (recorded for a whole-vault trial, else preparation)"),
    torque_driven: list[str] = typer.Option([], help="contact joint moved by torque generators instead of the "
                                            "recorded angle (shoulder, hip, knee), repeatable; constant activations "
                                            "unless --technique gives them"),
    flight_torque: bool = typer.Option(False, help="keep the torque-driven joints driven by their generators in "
                                       "the air (with the landing model's hip and knee end stops) instead of "
                                       "holding their take-off angles"),
    technique: Path | None = typer.Option(None, help="technique file of the torque-driven joints (and the flight's "
                                          "landing preparation), e.g. DIR/best.toml of `handspring optimise vault`"),
    subject: str = typer.Option("demo:subject", help="subject file for both models' segments (default: the "
                                "GENERATED demonstration gymnast)"),
    json_out: bool = typer.Option(False, "--json", help="print one JSON object instead of tables"),
    plot: Path | None = typer.Option(None, help="write the whole-vault figure (PNG, PDF or SVG)"),
    save: Path | None = typer.Option(None, help="write the histories of all three phases (.csv or .npz)"),
    force: bool = typer.Option(False, help="overwrite existing output files"),
):
    """Table contact, post-flight and landing on the mat: one simulation of one gymnast."""
    with command_errors():
        from handspring.models.flight import FlightTorques
        from handspring.models.landing_activations import load_activations
        from handspring.models.landing_parameters import default_landing_parameters
        from handspring.models.whole_vault import simulate_whole_vault
        from handspring.subject.demo_subject import resolve_subject
        from handspring.subject.subject_file import apply_to_landing, apply_to_vault

        if landing_model not in (1, 2, 3):
            raise InputError("<command line>", "--landing-model", f"must be 1, 2 or 3, got {landing_model}")
        if flight not in FLIGHT_CHOICES:
            raise InputError("<command line>", "--flight", f"must be one of {', '.join(FLIGHT_CHOICES)}, got {flight!r}")
        _check_outputs(force, plot, save)
        t, p = _load_vault_inputs(trial, friction if params is None else None, params)
        person = resolve_subject(subject)
        landing = apply_to_landing(default_landing_parameters(), person)
        acts = load_activations(activations, landing) if activations else None
        vault = apply_to_vault(p, person)
        contact_setup, drives, preparation = _torque_driven_contact(t, vault, landing, torque_driven, technique)
        if flight_torque and not drives:
            raise InputError("<command line>", "--flight-torque", "needs a torque-driven joint (--torque-driven or "
                             "--technique)")
        result = simulate_whole_vault(t, vault, landing, landing_model, acts, contact_setup=contact_setup,
                                      preparation=_flight_drive(flight, t, preparation, technique),
                                      torques=FlightTorques(drives) if flight_torque else None)
        result.subject = f"{person.subject.name} ({person.subject.data_origin})"
        result.comparison = _whole_vault_comparison(result, t, trial)
    if save is not None or plot is not None:
        _whole_vault_files(result, save, plot, t)
    _report(result, _print_whole_vault, json_out, plot, save)


FLIGHT_CHOICES = ("auto", "recorded", "preparation", "locked")


def _torque_driven_contact(trial, vault, strength, joints, technique_file):
    """(the contact setup with torque-driven joints or None, their drives, the flight's landing
    preparation from the technique file or None)."""
    from handspring.models.vault import setup_vault
    from handspring.models.vault_technique import check_joints, constant_technique, load_technique, torque_drives

    technique, preparation = load_technique(technique_file) if technique_file else ({}, None)
    if joints:
        check_joints(joints, field="--torque-driven")
        if technique_file and set(technique) != set(joints):
            raise InputError(technique_file, "(tables)", f"the file drives {', '.join(technique)} but --torque-driven "
                             f"names {', '.join(joints)}; make them agree or leave --torque-driven out")
        technique = technique or constant_technique(joints, trial.initial.time)
    if not technique:
        return None, {}, preparation
    drives = torque_drives(technique, strength)
    return setup_vault(trial, vault, torque_driven=drives), drives, preparation


def _flight_drive(choice: str, trial, preparation, technique_file):
    """What moves the angle-driven joints in the air (:func:`simulate_whole_vault`'s ``preparation``)."""
    from handspring.models.flight import LandingPreparation, RecordedFlight

    if choice == "auto":
        choice = "recorded" if trial.kind == "whole-vault" and preparation is None else "preparation"
    if preparation is not None and choice != "preparation":
        raise InputError(technique_file, "flight", f"the file sets a landing preparation, but --flight {choice} "
                         "does not use one; leave --flight out or drop the [flight] table")
    if choice == "recorded":
        return RecordedFlight(trial)
    return None if choice == "locked" else preparation or LandingPreparation()


def _whole_vault_comparison(result, trial, spec: str) -> dict | None:
    """Simulated against measured flight and landing, for a trial that measured them (None if not)."""
    m = trial.measured
    pairs = {} if m is None else {
        "flight_time_s": (result.flight.duration_s, m.flight_time),
        "flight_rotation_deg": (result.flight.rotation_deg, None if m.flight_rotation is None
                                else math.degrees(m.flight_rotation)),
        "landing_com_velocity_m_s": (list(map(float, result.flight.histories.com[-1, 2:]))
                                     if result.flight.histories is not None else None,
                                     None if m.landing_com_velocity is None else list(map(float, m.landing_com_velocity)))}
    out = {k: {"simulated": s, "measured": r} for k, (s, r) in pairs.items() if r is not None}
    if trial.landing_file:
        from handspring.scoring.landing import landing_components
        from handspring.trials.landing_trial import load_landing_trial
        from handspring.trials.vault_trial import resolve_trial

        measured = load_landing_trial(resolve_trial(spec).parent / trial.landing_file)
        out["landing"] = {"trial": measured.name, **landing_components(result.landing, measured)}
    return {"trial": trial.name, "trial_origin": trial.origin, **out} if out else None


def _whole_vault_files(result, save: Path | None, plot: Path | None, trial) -> None:
    from handspring.models.flight import TABLE_ABOVE_MAT
    from handspring.models.whole_vault_output import history_columns
    from handspring.trials.origin import origin_label

    cols, segments = history_columns(result)
    origin = origin_label(result.contact.trial_origin)
    if save is not None:
        from handspring.common.versions import versions
        from handspring.export.tables import write_columns

        meta = {"kind": "whole-vault", "trial": result.contact.trial_name, "data_origin": result.contact.trial_origin,
                "phases": {"1": "table contact", "2": "flight", "3": "landing"}, "stick_segments": segments,
                "units": "SI; y = 0 the table top, the mat top at -1.15 m", "generated_by": "handspring simulate whole-vault",
                "summary": result.summary(), "versions": versions()}
        write_columns(save, cols, meta, overwrite=True)
    if plot is not None:
        from handspring.viz.whole_vault_plots import plot_whole_vault

        s = result.summary()
        title = (f"Whole vault, trial {result.contact.trial_name} ({origin}); landing Model {s['landing']['model']}\n"
                 f"flight {s['flight']['duration_s']:.2f} s, rotation {s['flight']['rotation_deg']:.0f}°")
        h = trial.measured_histories
        recorded = ({"time_s": trial.time, "com_x_m": h["com_x"], "com_y_m": h["com_y"],
                     "label": f"recorded CoM ({origin})"} if "com_x" in h and "com_y" in h else None)
        plot_whole_vault(cols, segments, plot, title, -TABLE_ABOVE_MAT, recorded)


def _print_whole_vault(result) -> None:
    s = result.summary()
    c, f, lnd = s["contact"], s["flight"], s["landing"]
    t = Table(title=f"whole vault: {result.contact.trial_name} ({s['data_origin']} trial)", show_header=True)
    t.add_column("phase")
    t.add_column("quantity")
    t.add_column("value", justify="right")
    tk = c["takeoff"]
    t.add_row("contact", "contact time (s)", f"{c['contact_time']:.4f}")
    t.add_row("contact", "take-off CoM velocity (m/s)", f"({tk['com_velocity'][0]:.2f}, {tk['com_velocity'][1]:.2f})")
    t.add_row("flight", "duration (s)", f"{f['duration_s']:.3f}")
    t.add_row("flight", "trunk rotation (°, + backwards)", f"{f['rotation_deg']:.1f}")
    t.add_row("flight", "peak CoM height above the mat (m)", f"{f['peak_com_height_m']:.3f}")
    t.add_row("flight", "angular momentum (kg·m²/s)", f"{f['angular_momentum_kg_m2_s']:.2f}")
    t.add_row("landing", "peak vertical GRF, both feet (N)", f"{lnd['peak_vgrf']:.0f}")
    for joint, v in lnd["peak_jrf_per_limb"].items():
        t.add_row("landing", f"peak {joint} reaction, per limb (N)", f"{v:.0f}")
    for bone, v in lnd["peak_bending_moment_per_limb"].items():
        t.add_row("landing", f"peak mid-{bone} bending moment (N·m)", f"{v:.1f}")
    t.add_row("switch", "kinetic energy change at mat touchdown (J)", f"{s['landing_energy_change_J']:.2f}")
    t.add_row("switch", "landing CoM above the flight's (m)", f"{s['landing_com_offset_m']:.3f}")
    console.print(t)
    if s.get("comparison"):
        _print_whole_vault_comparison(s["comparison"])
    console.print(f"{s['wall_time_s'] * 1e3:.1f} ms for the whole vault")


def _print_whole_vault_comparison(c: dict) -> None:
    from handspring.trials.origin import origin_label

    t = Table(title=f"against trial {c['trial']} ({origin_label(c['trial_origin'])})", show_header=True)
    for column in ("quantity", "simulated", "measured"):
        t.add_column(column, justify="left" if column == "quantity" else "right")

    def text(v):
        return f"({v[0]:.2f}, {v[1]:.2f})" if isinstance(v, list) else f"{v:.3f}"

    labels = {"flight_time_s": "flight time (s)", "flight_rotation_deg": "trunk rotation in flight (°)",
              "landing_com_velocity_m_s": "CoM velocity at mat touchdown (m/s)"}
    for key, label in labels.items():
        if key in c:
            t.add_row(label, text(c[key]["simulated"]), text(c[key]["measured"]))
    console.print(t)
    if "landing" in c:
        lc = c["landing"]
        console.print(f"landing against {lc['trial']}: score {lc['score']:.1f} % (VGRF {lc['vgrf']:.1f} %, "
                      f"HGRF {lc['hgrf']:.1f} %, joint angles {lc['joint_angles']:.1f} %, trunk {lc['trunk']:.1f}°)")
