"""Exports of saved results: CSV, Parquet and OpenSim motion (.mot) files."""
