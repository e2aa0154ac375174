"""Landing trials: force-plate GRFs and sagittal-plane angles after touchdown.

A trial is a TOML file plus two CSV sidecars (docs/trials.md)::

    [trial]
    name = "landing-FR"
    kind = "landing"
    vault = "forward"            # backward | forward: selects Table A7/A8
    origin = "generated"         # generated | recorded
    description = "..."

    [forces]                     # 1000 Hz in the paper's laboratory
    file = "landing-FR-forces.csv"        # time_s, vgrf_N, hgrf_N

    [kinematics]                 # 250 Hz
    file = "landing-FR-kinematics.csv"    # time_s, ankle_deg, knee_deg, hip_deg, shoulder_deg, trunk_deg

Time is measured from touchdown (s) and must start at or before 0 and reach
the 100 ms the model simulates. Forces are those of the plate on the mat
(N, tared), HGRF positive in the direction of travel. Angles follow
:mod:`handspring.models.landing_gymnast` (degrees, 180° straight, trunk from
the vertical, positive leaning back). Every problem names the file and the
field (column and line for CSV cells).
"""

from __future__ import annotations

import importlib.resources
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from handspring.common.errors import InputError, raise_collected
from handspring.common.files import input_file, read_text
from handspring.common.toml_input import read_toml
from handspring.common.toml_output import toml_string
from handspring.trials.origin import origin_label

FORCE_COLUMNS = ("time_s", "vgrf_N", "hgrf_N")
ANGLE_NAMES = ("ankle", "knee", "hip", "shoulder", "trunk")
KINEMATIC_COLUMNS = ("time_s", *(f"{a}_deg" for a in ANGLE_NAMES))
ORIGINS = ("generated", "recorded")
VAULT_NAMES = ("backward", "forward")
GENERATED_NOTE = "# GENERATED demonstration data, not a recorded performance"
REQUIRED_DURATION = 0.100  # s after touchdown


@dataclass
class LandingTrial:
    """A landing trial in SI units (angles kept in degrees, as the score uses them)."""

    name: str
    vault: str
    origin: str
    description: str
    force_time: np.ndarray  # s
    vgrf: np.ndarray  # N
    hgrf: np.ndarray  # N, + direction of travel
    kinematics_time: np.ndarray  # s
    angles: dict = field(default_factory=dict)  # ANGLE_NAMES -> degrees

    def plot_series(self) -> dict:
        """The trial as :func:`handspring.viz.landing_plots.plot_landing` draws it (``measured``)."""
        return {"time": self.force_time, "vgrf": self.vgrf, "hgrf": self.hgrf, "angle_time": self.kinematics_time,
                "trunk_angle": self.angles["trunk"],
                **{f"{a}_angle": self.angles[a] for a in ("ankle", "knee", "hip", "shoulder")}}

    @property
    def origin_label(self) -> str:
        """Figure-title label: 'trial NAME: GENERATED demonstration data' or 'trial NAME: recorded data'."""
        return f"trial {self.name}: {origin_label(self.origin)}"

    def __eq__(self, other) -> bool:
        if not isinstance(other, LandingTrial):
            return NotImplemented
        same = all(getattr(self, k) == getattr(other, k) for k in ("name", "vault", "origin", "description"))
        arrays = all(np.array_equal(getattr(self, k), getattr(other, k))
                     for k in ("force_time", "vgrf", "hgrf", "kinematics_time"))
        return same and arrays and all(np.array_equal(self.angles[a], other.angles[a]) for a in ANGLE_NAMES)


def read_columns(path: Path, required: tuple[str, ...], extra_suffix: str | None = None,
                 window: bool = True) -> dict[str, np.ndarray]:
    """A comma-separated file with one header row (``#`` lines skipped): the ``required``
    columns (plus any whose name ends in ``extra_suffix``), finite numbers, strictly
    increasing ``time_s``, and with ``window`` a time axis from touchdown to 0.1 s."""
    path = Path(path)
    rows = [(n, line) for n, line in enumerate(read_text(path, "a CSV file").splitlines(), start=1)
            if line.strip() and not line.lstrip().startswith("#")]
    if not rows:
        raise InputError(path, "header", "missing header row")
    header = [c.strip() for c in rows[0][1].split(",")]
    raise_collected([InputError(path, f"column {name}", f"missing column (header: {', '.join(header)})")
                     for name in required if name not in header]
                    + [InputError(path, f"column {c}", f"unknown column (expected {', '.join(required)}"
                                  + (f" and *{extra_suffix} columns)" if extra_suffix else ")"))
                       for c in header if c not in required and not (extra_suffix and c.endswith(extra_suffix))])
    values = np.full((len(rows) - 1, len(header)), np.nan)
    problems = []  # every bad row and cell, reported together
    for r, (n, line) in enumerate(rows[1:]):
        cells = [c.strip() for c in line.split(",")]
        if len(cells) != len(header):
            problems.append(InputError(path, f"line {n}", f"expected {len(header)} values, got {len(cells)}"))
            continue
        for c, text in enumerate(cells):
            try:
                v = float(text)
            except ValueError:
                problems.append(InputError(path, f"column {header[c]}, line {n}", f"not a number: {text!r}"))
                continue
            if not np.isfinite(v):
                problems.append(InputError(path, f"column {header[c]}, line {n}", f"not finite ({text})"))
            values[r, c] = v
    raise_collected(problems)
    cols = {name: values[:, i] for i, name in enumerate(header)}
    t = cols["time_s"]
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        raise InputError(path, f"column time_s, line {rows[bad[0] + 2][0]}",
                         f"time not strictly increasing ({t[bad[0] + 1]!r} after {t[bad[0]]!r})")
    if window and (t.size < 2 or t[0] > 1e-12 or t[-1] < REQUIRED_DURATION - 1e-9):
        raise InputError(path, "column time_s", f"must run from touchdown (<= 0 s) to at least "
                         f"{REQUIRED_DURATION} s; got {t[0] if t.size else 'no samples'} to {t[-1] if t.size else ''}")
    return cols


def _text(doc, path, section, key, allowed=None) -> str:
    v = doc.get(section, {}).get(key)
    if not isinstance(v, str):
        raise InputError(path, f"{section}.{key}", "missing or not a string")
    if allowed and v not in allowed:
        raise InputError(path, f"{section}.{key}", f"must be one of {', '.join(allowed)}, got {v!r}")
    return v


def load_landing_trial(path) -> LandingTrial:
    """Read and validate a landing trial (TOML + two CSV sidecars); every problem
    of the three files is reported at once (:class:`~handspring.common.errors.InputErrors`)."""
    path = Path(path)
    doc = read_toml(path)
    problems, got = [], {}

    def attempt(key, fn):
        try:
            got[key] = fn()
        except InputError as exc:
            problems.extend(getattr(exc, "problems", [exc]))

    attempt("kind", lambda: _text(doc, path, "trial", "kind", ("landing",)))
    for key, allowed in (("name", None), ("vault", VAULT_NAMES), ("origin", ORIGINS), ("description", None)):
        attempt(key, lambda k=key, a=allowed: _text(doc, path, "trial", k, a))
    attempt("forces", lambda: read_columns(path.parent / _text(doc, path, "forces", "file"), FORCE_COLUMNS))
    attempt("kinematics", lambda: read_columns(path.parent / _text(doc, path, "kinematics", "file"),
                                               KINEMATIC_COLUMNS))
    raise_collected(problems)
    forces, kin = got["forces"], got["kinematics"]
    return LandingTrial(
        name=got["name"], vault=got["vault"], origin=got["origin"], description=got["description"],
        force_time=forces["time_s"], vgrf=forces["vgrf_N"], hgrf=forces["hgrf_N"], kinematics_time=kin["time_s"],
        angles={a: kin[f"{a}_deg"] for a in ANGLE_NAMES},
    )


def save_landing_trial(trial: LandingTrial, path, overwrite: bool = False) -> Path:
    """Write ``trial`` as ``path`` (TOML) with ``<stem>-forces.csv`` and ``<stem>-kinematics.csv``."""
    path = Path(path)
    forces, kin = path.with_name(f"{path.stem}-forces.csv"), path.with_name(f"{path.stem}-kinematics.csv")
    for p in (path, forces, kin):
        if p.exists() and not overwrite:
            raise FileExistsError(f"{p} exists; use --force to overwrite")
    note = GENERATED_NOTE + "\n" if trial.origin == "generated" else ""
    path.write_text(
        f"{note}# handspring landing trial; format and conventions: docs/trials.md\n\n[trial]\n"
        f"name = {toml_string(trial.name)}\nkind = \"landing\"\nvault = {toml_string(trial.vault)}\n"
        f"origin = {toml_string(trial.origin)}\ndescription = {toml_string(trial.description)}\n\n"
        f"[forces]\nfile = {toml_string(forces.name)}\n\n[kinematics]\nfile = {toml_string(kin.name)}\n")
    _write_csv(forces, note, FORCE_COLUMNS, [trial.force_time, trial.vgrf, trial.hgrf])
    _write_csv(kin, note, KINEMATIC_COLUMNS, [trial.kinematics_time, *(trial.angles[a] for a in ANGLE_NAMES)])
    return path


def _write_csv(path: Path, note: str, names, columns) -> None:
    with path.open("w") as fh:
        fh.write(note + ",".join(names) + "\n")
        np.savetxt(fh, np.column_stack(columns), delimiter=",", fmt="%.17g")


def resolve_landing_trial(spec: str) -> Path:
    """``"demo:landing-BR"`` -> the bundled trial; else an existing path."""
    if spec.startswith("demo:"):
        name = spec.removeprefix("demo:")
        root = importlib.resources.files("handspring") / "data" / "trials"
        names = sorted(p.name[:-5] for p in root.iterdir() if p.name.startswith("landing-") and p.name.endswith(".toml"))
        if name not in names:
            raise InputError(spec, "demo", f"unknown demo landing {name!r}; available: {', '.join(names) or 'none'}")
        return Path(str(root / f"{name}.toml"))
    return input_file(Path(spec).expanduser(), "trial file")
