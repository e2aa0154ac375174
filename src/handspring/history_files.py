"""Writing named time-history columns to CSV or NPZ (docs/output-format.md).

CSV: ``# key: json-value`` metadata lines, one header row of column names
(units in the names), then the data. NPZ: one array per column plus a
``meta`` JSON string.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np


def write_columns(path: str | Path, cols: dict[str, np.ndarray], meta: dict, overwrite: bool = False) -> Path:
    """Write ``cols`` (equal-length 1-D arrays) and ``meta`` to ``path`` (.npz by suffix, else CSV)."""
    path = Path(path)
    if path.exists() and not overwrite:
        raise FileExistsError(f"{path} exists; use --force to overwrite")
    if path.suffix == ".npz":
        np.savez_compressed(path, meta=json.dumps(meta), **cols)
        return path
    names = list(cols)
    header = "".join(f"# {k}: {json.dumps(v)}\n" for k, v in meta.items())
    with path.open("w") as fh:
        fh.write(header + ",".join(names) + "\n")
        np.savetxt(fh, np.column_stack([cols[n] for n in names]), delimiter=",", fmt="%.9g")
    return path
