"""OpenSim motion files (.mot): the coordinates of a result for the OpenSim GUI.

Format (OpenSim Storage, version 1): a name line, ``version=1``,
``nRows=…``, ``nColumns=…`` (time included), ``inDegrees=yes``,
``endheader``, then one tab-separated header row (``time`` and the
coordinate names) and the rows. Rotational coordinates are written in
degrees, translational ones in metres, as OpenSim expects with
``inDegrees=yes``. A planar OpenSim model whose coordinates carry the same
names plays the file (the names are handspring's: docs/models/*.md).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from handspring.errors import InputError


def write_mot(path, time, coordinates: dict, name: str = "handspring") -> Path:
    """Write ``coordinates`` {name: values (deg or m)} sampled at ``time`` (s)."""
    path = Path(path)
    names = list(coordinates)
    data = np.column_stack([np.asarray(time, float), *(np.asarray(coordinates[n], float) for n in names)])
    header = (f"{name}\nversion=1\nnRows={data.shape[0]}\nnColumns={data.shape[1]}\ninDegrees=yes\nendheader\n"
              + "\t".join(["time", *names]) + "\n")
    with path.open("w") as fh:
        fh.write(header)
        np.savetxt(fh, data, delimiter="\t", fmt="%.10g")
    return path


def read_mot(path) -> tuple[np.ndarray, dict, dict]:
    """(time, {column: values}, header fields) of a .mot/.sto file."""
    path = Path(path)
    lines = path.read_text().splitlines()
    try:
        end = next(i for i, line in enumerate(lines) if line.strip().lower() == "endheader")
    except StopIteration:
        raise InputError(path, "header", "no 'endheader' line: not an OpenSim storage file") from None
    fields = dict(line.split("=", 1) for line in lines[1:end] if "=" in line)
    names = lines[end + 1].split("\t")
    data = np.loadtxt(path, delimiter="\t", skiprows=end + 2, ndmin=2)
    if names[0] != "time" or data.shape[1] != len(names):
        raise InputError(path, "columns", "expected 'time' first and one value per column name")
    return data[:, 0], {n: data[:, i] for i, n in enumerate(names) if i}, fields
