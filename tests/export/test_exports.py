"""Exports and data commands: .mot read back by OpenSim's own reader (and a second parser), Parquet
and CSV round trips, `handspring plot`, `handspring trials show|make-demo`."""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from handspring.cli.main import app
from handspring.export.opensim_mot import write_mot
from handspring.export.results import load_result
from handspring.trials.importers import read_mot

runner = CliRunner()


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    d = tmp_path_factory.mktemp("saved")
    assert runner.invoke(app, ["simulate", "vault", "--save", str(d / "v.npz")]).exit_code == 0
    assert runner.invoke(app, ["simulate", "vault", "--friction", "pseudo-coulomb", "--save",
                               str(d / "v-pc.npz")]).exit_code == 0
    assert runner.invoke(app, ["simulate", "landing", "--model", "2", "--save", str(d / "l.npz")]).exit_code == 0
    return d


@pytest.mark.parametrize("name", ["v.npz", "l.npz"])
def test_mot_export_read_back_by_opensim_and_by_a_second_parser(saved, tmp_path, name):
    mot = tmp_path / "motion.mot"
    res = runner.invoke(app, ["export", str(saved / name), "--out", str(mot)])
    assert res.exit_code == 0, res.output
    result = load_result(saved / name)
    coords = result.coordinates_for_motion()
    time, cols, fields = read_mot(mot)
    np.testing.assert_allclose(time, result.columns["time_s"], rtol=1e-9, atol=1e-12)
    assert fields["inDegrees"] == "yes" and int(fields["nColumns"]) == len(coords) + 1
    for k, (values, _) in coords.items():
        np.testing.assert_allclose(cols[k], values, rtol=1e-9, atol=1e-9)
    osim = pytest.importorskip("opensim", reason="OpenSim's Python package is not installed")
    table = osim.TimeSeriesTable(str(mot))
    labels = list(table.getColumnLabels())
    assert labels == list(coords)
    times = np.array(table.getIndependentColumn())
    np.testing.assert_allclose(times, result.columns["time_s"], rtol=1e-9, atol=1e-12)
    for j, k in enumerate(labels):
        col = table.getDependentColumnAtIndex(j)
        np.testing.assert_allclose([col[i] for i in range(col.size())], coords[k][0], rtol=1e-9, atol=1e-9)


def test_parquet_and_csv_round_trips(saved, tmp_path):
    import pyarrow.parquet as pq

    result = load_result(saved / "l.npz")
    for suffix in (".parquet", ".csv"):
        out = tmp_path / f"t{suffix}"
        assert runner.invoke(app, ["export", str(saved / "l.npz"), "--out", str(out)]).exit_code == 0
        back = load_result(out).columns if suffix == ".csv" else {
            k: v.to_numpy() for k, v in zip(pq.read_table(out).column_names, pq.read_table(out).columns)}
        assert list(back) == list(result.columns)
        for k in result.columns:
            np.testing.assert_allclose(back[k], result.columns[k], rtol=1e-8, atol=1e-12)
    res = runner.invoke(app, ["export", str(saved / "l.npz"), "--out", str(tmp_path / "t.csv")])
    assert res.exit_code == 2 and "--force" in res.output


def test_write_and_read_mot_directly(tmp_path):
    t = np.linspace(0, 1, 11)
    path = write_mot(tmp_path / "a.mot", t, {"knee": np.sin(t), "hip": t ** 2})
    time, cols, fields = read_mot(path)
    np.testing.assert_allclose(cols["hip"], t ** 2) and np.testing.assert_allclose(time, t)
    assert fields["nRows"] == "11"


@pytest.mark.parametrize("name, trial", [("v.npz", "demo:vault-L1"), ("l.npz", "demo:landing-BR")])
def test_plot_command_writes_a_figure(saved, tmp_path, name, trial):
    from matplotlib.image import imread

    out = tmp_path / "f.png"
    res = runner.invoke(app, ["plot", str(saved / name), "--vs", trial, "--out", str(out)])
    assert res.exit_code == 0, res.output
    img = imread(out)
    assert img.shape[0] > 500 and img[..., :3].std() > 0.05


def test_plot_compares_two_state_and_pseudo_coulomb(saved, tmp_path):
    """Two vault results and the trial on one figure (the paper's Figures 6–7): two panels, the
    two simulations in different colours, the caption says the data are generated; a landing
    result among them is refused with the file named."""
    from matplotlib.image import imread

    out = tmp_path / "cmp.png"
    res = runner.invoke(app, ["plot", str(saved / "v.npz"), str(saved / "v-pc.npz"), "--vs", "demo:vault-L1",
                              "--out", str(out)])
    assert res.exit_code == 0, res.output
    rgb = imread(out)[..., :3]
    blue = (rgb[..., 2] > 0.6) & (rgb[..., 0] < 0.3)  # matplotlib C0 (two-state)
    orange = (rgb[..., 0] > 0.9) & (rgb[..., 1] > 0.4) & (rgb[..., 1] < 0.6) & (rgb[..., 2] < 0.2)  # C1
    assert blue.sum() > 200 and orange.sum() > 200
    bad = runner.invoke(app, ["plot", str(saved / "v.npz"), str(saved / "l.npz"), "--out", str(tmp_path / "x.png")])
    assert bad.exit_code != 0 and "v.npz" in bad.output and "only for the vault" in _text(bad.output)


def _text(output: str) -> str:
    """Table output as one line of words (rich wraps cells at the terminal width)."""
    return " ".join(output.replace("│", " ").split())


def test_trials_show_and_make_demo(tmp_path):
    res = runner.invoke(app, ["trials", "show", "demo:vault-L2"])
    assert res.exit_code == 0 and "GENERATED" in _text(res.output) and "(480 Hz)" in _text(res.output)
    res = runner.invoke(app, ["trials", "show", "demo:landing-BR"])
    assert res.exit_code == 0 and "(1000 Hz)" in _text(res.output) and "(250 Hz)" in _text(res.output)
    res = runner.invoke(app, ["trials", "make-demo", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    assert {p.name for p in tmp_path.glob("*.toml")} == {"vault-L1.toml", "vault-L2.toml", "vault-L3.toml",
                                                          "landing-BR.toml", "landing-FR.toml", "whole-vault.toml"}
    assert (tmp_path / "whole-vault-landing" / "landing.toml").is_file()
    res = runner.invoke(app, ["trials", "make-demo", "--out", str(tmp_path)])
    assert res.exit_code == 2 and "--force" in res.output
    res = runner.invoke(app, ["trials", "show", "demo:nothing"])
    assert res.exit_code == 2 and "unknown demo" in res.output


@pytest.mark.parametrize("name", ["v.npz", "l.npz"])
def test_animate_writes_a_gif_with_frames_and_a_sequence(saved, tmp_path, name):
    from matplotlib.image import imread
    from PIL import Image

    gif, seq = tmp_path / "a.gif", tmp_path / "s.png"
    res = runner.invoke(app, ["animate", str(saved / name), "--out", str(gif), "--sequence", str(seq)])
    assert res.exit_code == 0, res.output
    with Image.open(gif) as im:
        assert im.n_frames >= 20  # one frame per 4 ms of a 100-200 ms contact
        first = np.asarray(im.convert("L"), float)
        im.seek(im.n_frames - 1)
        last = np.asarray(im.convert("L"), float)
    assert first.std() > 5 and np.abs(first - last).mean() > 0.1  # drawn, and the figure moves
    assert imread(seq)[..., :3].std() > 0.05
    res = runner.invoke(app, ["animate", str(saved / name), "--out", str(tmp_path / "a.avi")])
    assert res.exit_code == 2 and ".gif" in res.output
