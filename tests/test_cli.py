"""The wec-gym command line."""

import numpy as np
import pytest
import xarray as xr

from wec_gym.cli import main


def test_simulate_writes_series_and_plot(tmp_path, capsys):
    out, png = tmp_path / "run.nc", tmp_path / "run.png"
    code = main(["simulate", "--duration", "30", "--record-dt", "0.05", "--no-progress",
                 "--output", str(out), "--plot", str(png)])  # fmt: skip
    assert code == 0
    text = capsys.readouterr().out
    assert "mean mechanical" in text and "mean load" in text
    with xr.open_dataset(out) as ds:
        assert ds["position"].attrs["units"] == "m"
        assert ds.sizes["time"] == 601
        assert np.all(np.isfinite(ds["pto_power"].values))
    assert png.stat().st_size > 10_000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_irregular_wave_to_csv(tmp_path, capsys):
    out = tmp_path / "run.csv"
    code = main(["simulate", "--wave", "irregular", "--spectrum", "jonswap", "--hs", "1.2",
                 "--tp", "7", "--duration", "20", "--record-dt", "0.1", "--no-progress",
                 "--output", str(out)])  # fmt: skip
    assert code == 0
    assert "jonswap sea Hs = 1.2 m" in capsys.readouterr().out
    assert out.read_text().startswith("time [s],")


def test_bad_values_are_reported(capsys):
    with pytest.raises(SystemExit):
        main(["simulate", "--duration", "-5"])
    assert "must be a finite number > 0" in capsys.readouterr().err
    assert main(["simulate", "--duration", "10", "--record-dt", "0.0015", "--no-progress"]) == 2
    assert "record_dt" in capsys.readouterr().err


def test_reproduce_writes_page_and_figures(tmp_path, capsys):
    code = main(["reproduce", "--output-dir", str(tmp_path), "--duration", "40",
                 "--irregular-duration", "150", "--no-progress"])  # fmt: skip
    assert code == 0
    page = (tmp_path / "seed_reproduction.md").read_text()
    table = [
        line
        for line in page.splitlines()
        if line.startswith("| A |") or line.startswith("| B |") or line.startswith("| C |")
    ]
    assert len(table) == 10
    for name in (
        "seed_table1",
        "seed_load_sweep",
        "seed_irregular_motion",
        "seed_irregular_power",
    ):
        assert (tmp_path / "figures" / f"{name}.png").stat().st_size > 10_000
    assert "passive linear damper" in page


def test_simulate_with_each_load(tmp_path, capsys):
    for load in ("A", "B", "C", "ac"):
        assert main(["simulate", "--load", load, "--duration", "20", "--no-progress"]) == 0
        assert "mean load" in capsys.readouterr().out
    assert main(["simulate", "--pto", "damper", "--duration", "20", "--no-progress"]) == 0


def test_optimize_prints_the_optimum_and_writes_the_history(tmp_path, capsys):
    png = tmp_path / "history.png"
    code = main(["optimize", "--duration", "60", "--tol", "0.1", "--plot", str(png)])
    assert code == 0
    text = capsys.readouterr().out
    assert "optimal resistance R =" in text and "simulations" in text
    assert png.stat().st_size > 10_000


def test_sweep_writes_dataset_and_heat_map(tmp_path, capsys):
    out = tmp_path / "sweep.nc"
    code = main(["sweep", "--hs", "0.5", "1.0", "--tp", "6", "--duration", "60", "--tol", "0.2",
                 "--workers", "1", "--output", str(out), "--no-progress"])  # fmt: skip
    assert code == 0
    with xr.open_dataset(out) as ds:
        assert ds["R_opt"].shape == (2, 1)
        assert ds["R_opt"].attrs["units"] == "ohm"
    assert out.with_suffix(".png").stat().st_size > 10_000
    assert "sweep of 2 sea states" in capsys.readouterr().out
