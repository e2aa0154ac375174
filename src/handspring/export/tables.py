"""Saved results as CSV or Parquet tables (columns with units in their names, metadata kept)."""

from __future__ import annotations

import json
from pathlib import Path

from handspring.errors import InputError
from handspring.history_files import write_columns

FORMATS = (".csv", ".npz", ".parquet", ".mot")


def write_table(path, columns: dict, meta: dict, overwrite: bool = False) -> Path:
    """CSV/NPZ through :func:`handspring.history_files.write_columns`; Parquet with pyarrow
    (the metadata under the schema key ``handspring``, JSON)."""
    path = Path(path)
    if path.suffix == ".parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        if path.exists() and not overwrite:
            raise FileExistsError(f"{path} exists; use --force to overwrite")
        table = pa.table(columns).replace_schema_metadata({"handspring": json.dumps(meta)})
        pq.write_table(table, path)
        return path
    if path.suffix in (".csv", ".npz"):
        return write_columns(path, columns, meta, overwrite)
    raise InputError(path, "(suffix)", f"unknown table format {path.suffix!r}; use .csv, .npz or .parquet")
