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
