"""Vault trial files: a TOML description plus a CSV sidecar of joint-angle histories.

The format is specified in ``docs/trials.md``. Conventions:

* World frame: the table-surface frame at rest, origin at the knuckle's first
  contact point, x forward along the run (towards the landing), y up.
* Units: degrees (deg, deg/s) at the file boundary, radians (rad, rad/s)
  inside :class:`VaultTrial`; SI (m, s, m/s) otherwise.
* Angles are converted exactly: a decimal degree value in a file becomes the
  correctly rounded double of ``value * pi / 180``, and the writer writes the
  shortest decimal that converts back to the same double, so
  ``load_vault_trial(save_vault_trial(trial))`` reproduces every float bit
  for bit.

Every input problem raises :class:`~handspring.common.errors.InputError` naming the
file (TOML or CSV), the field (``initial.com_velocity``, ``kinematics.file``,
``column hip_deg, line 19``) and the problem.
"""

from __future__ import annotations

import importlib.resources
import tomllib
from decimal import Context, Decimal
from pathlib import Path
from typing import Annotated

import numpy as np
from pydantic import BaseModel, BeforeValidator, ConfigDict, ValidationError, model_validator

from handspring.common.errors import InputError, InputErrors, raise_collected
from handspring.common.files import input_file, read_text
from handspring.common.toml_output import toml_string
from handspring.spec.splines import QUINTIC_MIN_SAMPLES, fit_quintic
from handspring.trials.origin import origin_label

JOINTS = ("shoulder", "wrist", "hip", "knee")  # prescribed joint angles, rad inside
# CSV column base name -> unit suffix; degrees become radians on load.
CSV_REQUIRED = {"time": "s", "shoulder": "deg", "wrist": "deg", "hip": "deg", "knee": "deg"}
CSV_OPTIONAL = {"shoulder_displacement": "m", "table_angle": "deg", "fingertip_tangential": "m",
                "trunk_angle": "deg", "com_x": "m", "com_y": "m"}
MEASURED_HISTORIES = tuple(CSV_OPTIONAL)  # keys of VaultTrial.measured_histories
POSE_HISTORIES = ("trunk_angle", "com_x", "com_y")  # the recorded whole-body pose (trials.recorded_pose)
ORIGINS = ("generated", "recorded")
KINDS = ("vault", "whole-vault")  # a whole-vault trial's kinematics run through the mat touchdown
GENERATED_NOTE = "# generated demonstration data, not a recorded performance"
_UNIT_NAMES = {"s": "seconds", "deg": "degrees", "m": "metres"}
_CTX = Context(prec=60)  # 60 significant digits: far beyond double precision
_PI = Decimal("3.14159265358979323846264338327950288419716939937510582097494459")
_RAD_PER_DEG = _CTX.divide(_PI, 180)
_DEG_PER_RAD = _CTX.divide(180, _PI)
_PYTHON = "<python>"

# --------------------------------------------------------------------------- degrees


def deg_to_rad(value) -> float:
    """Correctly rounded radians of a degree value (str, Decimal, int or float)."""
    return float(_CTX.multiply(Decimal(value), _RAD_PER_DEG))


def rad_to_deg_text(rad: float) -> str:
    """Short decimal degree text ``s`` with ``deg_to_rad(s) == rad`` (exact round trip).

    The shortest such text for values with up to 15 significant digits, else
    16 or more digits (the scan below 15 is skipped when 15 digits do not
    round-trip). A float literal valid in TOML and CSV: ``-60.0``, ``1e-07``.
    """
    rad = float(rad)
    if not np.isfinite(rad):
        return repr(float(np.rad2deg(rad)))
    exact = _CTX.multiply(Decimal(rad), _DEG_PER_RAD)
    round_trips_at_15 = deg_to_rad(format(exact, ".15g")) == rad
    for digits in range(1 if round_trips_at_15 else 16, 40):
        text = format(exact, f".{digits}g")
        if deg_to_rad(text) == rad:
            short = repr(float(text))  # same digits, Python's float spelling
            if deg_to_rad(short) == rad:
                return short
            return text if any(c in text for c in ".eE") else text + ".0"
    raise AssertionError(f"no decimal degree text found for {rad!r} rad")  # unreachable


# --------------------------------------------------------------------------- models


def _as_array(value, shape: tuple | None = None) -> np.ndarray:
    """Read-only float64 copy of ``value``: 1-D, or exactly ``shape`` and finite if given."""
    arr = np.array(value, dtype=np.float64)
    if shape is not None and arr.shape != shape:
        raise ValueError(f"wrong shape: expected {shape}, got {arr.shape}")
    if shape is None and arr.ndim != 1:
        raise ValueError(f"expected a 1-D array, got shape {arr.shape}")
    if shape is not None and not np.all(np.isfinite(arr)):
        raise ValueError(f"not finite: {arr.tolist()}")
    arr.setflags(write=False)
    return arr


Vec2 = Annotated[np.ndarray, BeforeValidator(lambda v: _as_array(v, (2,)))]
Vec3 = Annotated[np.ndarray, BeforeValidator(lambda v: _as_array(v, (3,)))]
Series = Annotated[np.ndarray, BeforeValidator(_as_array)]


def _same(a, b) -> bool:
    """Exact structural equality (arrays element-wise, NaN equal to NaN)."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (isinstance(a, np.ndarray) and isinstance(b, np.ndarray)
                and a.shape == b.shape and np.array_equal(a, b, equal_nan=True))
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, _Frozen):
        return type(a) is type(b) and all(
            _same(getattr(a, f), getattr(b, f)) for f in type(a).model_fields)
    return a == b


class _Frozen(BaseModel):
    """Frozen pydantic base: validation failures raise InputError('<python>', field, problem)."""

    model_config = ConfigDict(frozen=True, extra="forbid", arbitrary_types_allowed=True)

    def __init__(self, **data):
        try:
            super().__init__(**data)
        except ValidationError as exc:
            raise _as_input_error(exc) from None

    def __eq__(self, other) -> bool:
        return _same(self, other)

    __hash__ = None  # holds numpy arrays


def _as_input_error(exc: ValidationError) -> InputError:
    """Every validation problem (all at once: InputErrors when there are several)."""
    problems = []
    for err in exc.errors():
        loc = ".".join(str(p) for p in err["loc"])
        orig = err.get("ctx", {}).get("error")
        if isinstance(orig, InputError):
            problems.append(InputError(orig.source, ".".join(p for p in (loc, orig.field) if p), orig.problem))
        else:
            problems.append(InputError(_PYTHON, loc, str(orig) if isinstance(orig, Exception) else err["msg"]))
    return problems[0] if len(problems) == 1 else InputErrors(problems)


def _positive(source, field: str, value, unit: str, allow_zero: bool = False) -> None:
    arr = np.atleast_1d(value)
    bad = arr < 0 if allow_zero else arr <= 0
    if np.any(bad):
        word = "negative" if np.any(arr < 0) else "zero"
        need = "non-negative" if allow_zero else "positive"
        raise InputError(source, field, f"non-physical {word} value {np.asarray(value).tolist()} "
                                        f"{unit}: must be {need}")


class InitialState(_Frozen):
    """State just before the hands touch the table (world frame, SI, radians)."""

    time: float  # s, on the kinematics time axis
    com_position: Vec2  # m, gymnast's mass centre (x, y)
    com_velocity: Vec2  # m/s
    trunk_angle: float  # rad, θ_OR: upper-trunk headward axis, counter-clockwise from +x
    trunk_angular_velocity: float  # rad/s, counter-clockwise positive

    @model_validator(mode="after")
    def _finite(self):
        for name in ("time", "trunk_angle", "trunk_angular_velocity"):
            if not np.isfinite(getattr(self, name)):
                raise InputError(_PYTHON, name, f"not finite ({getattr(self, name)})")
        return self


class TableInfo(_Frozen):
    """Trial-specific table data; ``pivot`` (m, world frame) None = the model's default."""

    pivot: Vec2 | None = None


class MeasuredOutcome(_Frozen):
    """What the lab measured, for scoring; every field optional (None = not measured)."""

    contact_time: float | None = None  # s, > 0
    takeoff_com_velocity: Vec2 | None = None  # m/s
    takeoff_trunk_angle: float | None = None  # rad, θ_OR at take-off
    takeoff_trunk_angular_velocity: float | None = None  # rad/s
    max_depression: Vec3 | None = None  # m, (fingertip, knuckle, palm base), >= 0 = into surface
    max_fingertip_displacement: float | None = None  # m, max |tangential| from touchdown, >= 0
    flight_time: float | None = None  # s, take-off to the mat touchdown, > 0 (whole-vault trials)
    flight_rotation: float | None = None  # rad, the trunk's rotation in that flight, + counter-clockwise
    landing_com_velocity: Vec2 | None = None  # m/s, the CoM's at the mat touchdown

    @model_validator(mode="after")
    def _physical(self):
        for name in ("contact_time", "takeoff_trunk_angle", "takeoff_trunk_angular_velocity",
                     "max_fingertip_displacement", "flight_time", "flight_rotation"):
            value = getattr(self, name)
            if value is not None and not np.isfinite(value):
                raise InputError(_PYTHON, name, f"not finite ({value})")
        for name in ("contact_time", "flight_time"):
            if getattr(self, name) is not None:
                _positive(_PYTHON, name, getattr(self, name), "s")
        if self.max_depression is not None:
            _positive(_PYTHON, "max_depression", self.max_depression, "m", allow_zero=True)
        if self.max_fingertip_displacement is not None:
            _positive(_PYTHON, "max_fingertip_displacement", self.max_fingertip_displacement,
                      "m", allow_zero=True)
        return self


class VaultTrial(_Frozen):
    """One vault trial: initial state, prescribed joint-angle histories, measurements.

    ``time`` (s, strictly increasing, >= 6 samples); ``joint_angles`` keyed
    ``shoulder``, ``wrist``, ``hip``, ``knee`` (rad, finite, same length as
    ``time``); ``measured_histories`` keyed by a subset of
    ``shoulder_displacement`` (m), ``table_angle`` (rad) and
    ``fingertip_tangential`` (m), NaN where not measured. Arrays are read-only.
    ``origin`` says whether the data are ``generated`` or ``recorded``. ``kind``
    ``whole-vault``: the kinematics run on through the flight to the mat touchdown,
    which the flight's joints then follow; ``landing_file`` names the measured landing.
    """

    name: str
    kind: str = "vault"
    origin: str
    description: str = ""
    initial: InitialState
    table: TableInfo = TableInfo()
    time: Series
    joint_angles: dict[str, Series]
    measured_histories: dict[str, Series] = {}
    measured: MeasuredOutcome | None = None
    landing_file: str = ""  # a whole-vault trial's measured landing (landing-trial TOML), relative to the trial

    @model_validator(mode="after")
    def _consistent(self):
        if not self.name.strip():
            raise InputError(_PYTHON, "name", "empty trial name")
        if self.kind not in KINDS:
            raise InputError(_PYTHON, "kind", f"unknown kind {self.kind!r}: expected 'vault' or 'whole-vault'")
        if self.origin not in ORIGINS:
            raise InputError(_PYTHON, "origin", f"unknown origin {self.origin!r}: "
                                                f"expected 'generated' or 'recorded'")
        _check_time(self.time)
        _check_series(self.joint_angles, JOINTS, True, "joint_angles", self.time.size)
        _check_series(self.measured_histories, MEASURED_HISTORIES, False,
                      "measured_histories", self.time.size)
        t0, t1 = self.time[0], self.time[-1]
        if not t0 <= self.initial.time <= t1:
            raise InputError(_PYTHON, "initial.time", f"{self.initial.time!r} s is outside the "
                             f"kinematics time range [{float(t0)!r}, {float(t1)!r}] s")
        return self

    @property
    def origin_label(self) -> str:
        """Figure-title label: 'trial NAME: GENERATED demonstration data' or 'trial NAME: recorded data'."""
        return f"trial {self.name}: {origin_label(self.origin)}"

    def joint_splines(self, noise_sd: float | dict | None = None) -> dict:
        """Quintic splines of the joint angles: ``{joint: (breaks, coefs)}``, rad vs s.

        ``noise_sd`` (rad): None interpolates; a float smooths every joint with
        that measurement noise SD; a dict gives one value (or None) per joint.
        """
        sds = noise_sd if isinstance(noise_sd, dict) else dict.fromkeys(JOINTS, noise_sd)
        source = f"trial {self.name}"
        return {j: fit_quintic(self.time, self.joint_angles[j], sds.get(j), source=source,
                               field=f"joint_angles.{j}") for j in JOINTS}


def _check_time(time: np.ndarray) -> None:
    if time.size < QUINTIC_MIN_SAMPLES:
        raise InputError(_PYTHON, "time", f"too few samples: {QUINTIC_MIN_SAMPLES} needed "
                                          f"for quintic splines, got {time.size}")
    if not np.all(np.isfinite(time)):
        raise InputError(_PYTHON, "time", "not finite")
    bad = np.flatnonzero(np.diff(time) <= 0)
    if bad.size:
        raise InputError(_PYTHON, f"time[{bad[0] + 1}]", "time not strictly increasing")


def _check_series(series: dict, names: tuple, required: bool, field: str, n: int) -> None:
    keys = set(series)
    if keys - set(names):
        raise InputError(_PYTHON, field, f"unknown key(s) {sorted(keys - set(names))}: "
                                         f"expected {list(names)}")
    if required and set(names) - keys:
        raise InputError(_PYTHON, field, f"missing key(s) {sorted(set(names) - keys)}")
    for key, arr in series.items():
        if arr.size != n:
            raise InputError(_PYTHON, f"{field}.{key}", f"wrong length: {arr.size} samples, "
                                                        f"time has {n}")
        bad = np.flatnonzero(~np.isfinite(arr) if required else np.isinf(arr))
        if bad.size:
            raise InputError(_PYTHON, f"{field}.{key}[{bad[0]}]", f"not finite ({arr[bad[0]]})")


# --------------------------------------------------------------------------- TOML reading

# section -> key -> (kind, required, unit in the file). Kinds: text, number (SI),
# angle (deg or deg/s in the file, rad or rad/s inside), vec2, vec3 (SI).
_SCHEMA = {
    "trial": {"name": ("text", True, ""), "kind": ("text", True, ""),
              "origin": ("text", True, ""), "description": ("text", False, "")},
    "initial": {"time": ("number", True, "s"), "com_position": ("vec2", True, "m"),
                "com_velocity": ("vec2", True, "m/s"), "trunk_angle": ("angle", True, "deg"),
                "trunk_angular_velocity": ("angle", True, "deg/s")},
    "table": {"pivot": ("vec2", False, "m")},
    "kinematics": {"file": ("text", True, "")},
    "measured": {"contact_time": ("number", False, "s"),
                 "takeoff_com_velocity": ("vec2", False, "m/s"),
                 "takeoff_trunk_angle": ("angle", False, "deg"),
                 "takeoff_trunk_angular_velocity": ("angle", False, "deg/s"),
                 "max_depression": ("vec3", False, "m"),
                 "max_fingertip_displacement": ("number", False, "m"),
                 "flight_time": ("number", False, "s"),
                 "flight_rotation": ("angle", False, "deg"),
                 "landing_com_velocity": ("vec2", False, "m/s")},
    "landing": {"file": ("text", True, "")},
}
_REQUIRED_SECTIONS = ("trial", "initial", "kinematics")


def measured_unit(name: str) -> str:
    """The file's unit of the ``[measured]`` field ``name`` (deg for angles, which are rad inside)."""
    return _SCHEMA["measured"][name][2]
_TOML_TYPES = {str: "string", Decimal: "float", int: "integer", bool: "boolean",
               list: "array", dict: "table"}


def _type_name(value) -> str:
    return _TOML_TYPES.get(type(value), type(value).__name__)


def _number(src, field: str, value, angle: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, Decimal)):
        raise InputError(src, field, f"wrong type: expected a number, got {_type_name(value)}")
    if isinstance(value, Decimal) and not value.is_finite():
        raise InputError(src, field, f"not finite ({value})")
    try:
        out = deg_to_rad(value) if angle else float(value)
    except OverflowError:
        out = np.inf
    if not np.isfinite(out):
        raise InputError(src, field, f"not finite ({value} overflows a double)")
    return out


def _vector(src, field: str, value, n: int) -> np.ndarray:
    if not isinstance(value, list):
        raise InputError(src, field, f"wrong type: expected an array of {n} numbers, "
                                     f"got {_type_name(value)}")
    if len(value) != n:
        raise InputError(src, field, f"wrong length: expected {n} numbers, got {len(value)}")
    return np.array([_number(src, f"{field}[{i}]", v) for i, v in enumerate(value)])


def _convert(src, field: str, kind: str, value):
    if kind == "text":
        if not isinstance(value, str):
            raise InputError(src, field, f"wrong type: expected a string, got {_type_name(value)}")
        return value
    if kind in ("vec2", "vec3"):
        return _vector(src, field, value, int(kind[-1]))
    return _number(src, field, value, angle=kind == "angle")


def _read_toml(path: Path) -> dict:
    """Parse and type-check the TOML: ``{section: {key: converted value}}``."""
    text = read_text(path, "a vault trial (TOML)")
    try:
        raw = tomllib.loads(text, parse_float=Decimal)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(path, "file", f"invalid TOML: {exc}") from None
    for section in raw:
        if section not in _SCHEMA:
            raise InputError(path, section, f"unknown section: expected one of {list(_SCHEMA)}")
    out = {}
    for section in _SCHEMA:
        if section in raw:
            out[section] = _read_section(path, section, raw[section])
        elif section in _REQUIRED_SECTIONS:
            raise InputError(path, section, f"missing section [{section}]")
    return out


def _read_section(path: Path, section: str, table) -> dict:
    """One TOML table checked against ``_SCHEMA[section]``: ``{key: converted value}``."""
    keys = _SCHEMA[section]
    if not isinstance(table, dict):
        raise InputError(path, section, f"wrong type: expected a table, got {_type_name(table)}")
    for key in table:
        if key not in keys:
            raise InputError(path, f"{section}.{key}", f"unknown field: expected one of "
                                                       f"{list(keys)}")
    out = {}
    for key, (kind, required, _) in keys.items():
        if key in table:
            out[key] = _convert(path, f"{section}.{key}", kind, table[key])
        elif required:
            raise InputError(path, f"{section}.{key}", "missing field")
    return out


# --------------------------------------------------------------------------- CSV reading


def _parse_header(src: Path, cells: list[str], line: int) -> list[str]:
    """Column base names in file order; checks units, duplicates and required columns."""
    units = {**CSV_REQUIRED, **CSV_OPTIONAL}
    expected = {f"{b}_{u}": b for b, u in units.items()}
    bases = []
    for cell in cells:
        if cell in expected:
            if expected[cell] in bases:
                raise InputError(src, f"column {cell}", f"duplicate column (line {line})")
            bases.append(expected[cell])
            continue
        for base in sorted(units, key=len, reverse=True):  # longest base first
            if cell == base or cell.startswith(base + "_"):
                want = f"{base}_{units[base]}"
                raise InputError(src, f"column {cell}", f"wrong unit suffix: expected '{want}' "
                                 f"({_UNIT_NAMES[units[base]]})")
        raise InputError(src, f"column {cell}", f"unknown column: expected {list(expected)}")
    for base, unit in CSV_REQUIRED.items():
        if base not in bases:
            raise InputError(src, f"column {base}_{unit}", "missing column")
    return bases


def _parse_cell(src: Path, text: str, base: str, line: int) -> float:
    unit = {**CSV_REQUIRED, **CSV_OPTIONAL}[base]
    field = f"column {base}_{unit}, line {line}"
    required = base in CSV_REQUIRED
    if not text:
        if required:
            raise InputError(src, field, "missing value (required columns must be complete)")
        return float("nan")
    try:
        value = float(text)
    except ValueError:
        raise InputError(src, field, f"not a number: {text!r}") from None
    if np.isinf(value) or (required and np.isnan(value)):
        raise InputError(src, field, f"not finite ({text})")
    return deg_to_rad(text) if unit == "deg" and np.isfinite(value) else value


def _read_csv(src: Path) -> dict[str, np.ndarray]:
    """Columns of the kinematics CSV in SI/radians, keyed by base name; fully checked.

    Every bad cell and row is reported at once (InputErrors), up to 50."""
    rows = []
    for line, text in enumerate(read_text(src, "a vault trial CSV").splitlines(), start=1):
        if text.strip() and not text.lstrip().startswith("#"):
            rows.append((line, [c.strip() for c in text.split(",")]))
    if not rows:
        raise InputError(src, "header", "missing header row")
    bases = _parse_header(src, rows[0][1], rows[0][0])
    columns = {b: [] for b in bases}
    problems = []
    for line, cells in rows[1:]:
        if len(cells) != len(bases):
            problems.append(InputError(src, f"line {line}", f"wrong number of values: expected "
                                                            f"{len(bases)}, got {len(cells)}"))
            cells = (cells + [""] * len(bases))[: len(bases)]
        for base, text in zip(bases, cells):
            try:
                columns[base].append(_parse_cell(src, text, base, line))
            except InputError as exc:
                problems.append(exc)
                columns[base].append(float("nan"))
    raise_collected(problems)
    time = np.array(columns["time"])
    if time.size < QUINTIC_MIN_SAMPLES:
        raise InputError(src, "column time_s", f"too few samples: {QUINTIC_MIN_SAMPLES} needed "
                                               f"for quintic splines, got {time.size}")
    bad = np.flatnonzero(np.diff(time) <= 0)
    if bad.size:
        line = rows[bad[0] + 2][0]
        raise InputError(src, f"column time_s, line {line}", f"time not strictly increasing "
                         f"({float(time[bad[0] + 1])!r} after {float(time[bad[0]])!r})")
    return {b: np.array(v) for b, v in columns.items()}


# --------------------------------------------------------------------------- load / save

_TRIAL_KEYS = ("name", "kind", "origin", "description")


def load_vault_trial(path) -> VaultTrial:
    """Read and validate a vault trial (TOML + CSV sidecar); angles become radians."""
    path = Path(path)
    doc = _read_toml(path)
    csv_path = path.parent / doc["kinematics"]["file"]
    if not csv_path.is_file():
        problem = "a directory, not a file" if csv_path.is_dir() else "file not found"
        raise InputError(path, "kinematics.file", f"{problem}: {csv_path}")
    columns = _read_csv(csv_path)
    measured = doc.get("measured")
    try:
        return VaultTrial(
            **doc["trial"], initial=doc["initial"], table=doc.get("table", {}),
            time=columns["time"], joint_angles={j: columns[j] for j in JOINTS},
            measured_histories={k: columns[k] for k in MEASURED_HISTORIES if k in columns},
            measured=measured, landing_file=doc.get("landing", {}).get("file", ""))
    except InputError as exc:  # semantic checks of the model: re-source to the TOML
        def resourced(e):
            top = e.field.split(".")[0].split("[")[0]
            return InputError(path, f"trial.{e.field}" if top in _TRIAL_KEYS else e.field, e.problem)

        raise_collected([resourced(e) for e in getattr(exc, "problems", [exc])])


def save_vault_trial(trial: VaultTrial, path, *, overwrite: bool = False) -> Path:
    """Write ``path`` (.toml) and its CSV sidecar ``<stem>.csv``; returns the TOML path.

    Refuses (FileExistsError) to replace either file unless ``overwrite=True``.
    """
    path = Path(path)
    if path.suffix != ".toml":
        raise InputError(path, "path", "trial file name must end in .toml")
    csv_path = path.with_suffix(".csv")
    for target in (path, csv_path):
        if target.exists() and not overwrite:
            raise FileExistsError(f"{target}: exists; pass overwrite=True to replace it")
    note = [GENERATED_NOTE] if trial.origin == "generated" else []
    csv_path.write_text("\n".join(note + _csv_lines(trial)) + "\n", encoding="utf-8")
    head = note + ["# handspring vault trial; format and conventions: docs/trials.md"]
    body = _toml_lines(_toml_values(trial, csv_path.name))
    path.write_text("\n".join(head + body) + "\n", encoding="utf-8")
    return path


def _toml_values(trial: VaultTrial, csv_name: str) -> dict:
    """``{section: {key: value}}`` in internal units (None = omit), ordered as ``_SCHEMA``."""
    doc = {"trial": {k: getattr(trial, k) for k in _SCHEMA["trial"]},
           "initial": {k: getattr(trial.initial, k) for k in _SCHEMA["initial"]},
           "table": {"pivot": trial.table.pivot},
           "kinematics": {"file": csv_name}}
    if trial.measured is not None:
        doc["measured"] = {k: getattr(trial.measured, k) for k in _SCHEMA["measured"]}
    doc["landing"] = {"file": trial.landing_file or None}
    return doc


def _toml_lines(doc: dict) -> list[str]:
    """TOML text, one ``key = value  # unit`` line per set field; degrees for angles."""
    lines = []
    for section, values in doc.items():
        present = {k: v for k, v in values.items() if v is not None}
        if not present and section != "measured":  # an empty [measured] still means "given"
            continue
        lines += ["", f"[{section}]"]
        for key, value in present.items():
            kind, _, unit = _SCHEMA[section][key]
            text = f"{key} = {_toml_literal(kind, value)}"
            lines.append(f"{text}  # {unit}" if unit else text)
    return lines


def _toml_literal(kind: str, value) -> str:
    if kind == "text":
        return toml_string(value)
    if kind == "angle":
        return rad_to_deg_text(value)
    if kind == "number":
        return repr(float(value))
    return "[" + ", ".join(repr(float(v)) for v in value) + "]"


def _csv_lines(trial: VaultTrial) -> list[str]:
    units = {**CSV_REQUIRED, **CSV_OPTIONAL}
    cols = {"time": trial.time, **{j: trial.joint_angles[j] for j in JOINTS},
            **{k: trial.measured_histories[k] for k in MEASURED_HISTORIES
               if k in trial.measured_histories}}
    lines = [",".join(f"{b}_{units[b]}" for b in cols)]
    for i in range(trial.time.size):
        lines.append(",".join(_cell(float(cols[b][i]), units[b]) for b in cols))
    return lines


def _cell(value: float, unit: str) -> str:
    if np.isnan(value):
        return ""
    return rad_to_deg_text(value) if unit == "deg" else repr(value)


def resolve_trial(spec: str) -> Path:
    """``"demo:NAME"`` -> bundled ``handspring/data/trials/NAME.toml``; else an existing path."""
    if spec.startswith("demo:"):
        name = spec.removeprefix("demo:")
        root = importlib.resources.files("handspring") / "data" / "trials"
        names = sorted(p.name[:-5] for p in root.iterdir()
                       if p.name.endswith(".toml") and not p.name.startswith("landing-")) if root.is_dir() else []
        if name not in names:
            raise InputError(spec, "demo", f"unknown demo trial {name!r}; available: "
                                           f"{', '.join(names) or 'none bundled'}")
        return Path(str(root / f"{name}.toml"))
    return input_file(Path(spec).expanduser(), "trial file")
