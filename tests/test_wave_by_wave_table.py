"""The table generator of the wave-by-wave law: journal, resume, checks, command line."""

import json

import pytest
import xarray as xr

from agents.wave_by_wave import WaveByWaveAgent, WaveByWaveTable
from agents.wave_by_wave_table import main, tune_wave_by_wave_table
from wec_gym.envs import EnvConfig


def test_table_generator_journals_and_resumes(tmp_path, monkeypatch):
    output = tmp_path / "table.nc"
    settings = dict(seeds=(0,), duration=10.0, output=output, max_evaluations=4, progress=False)
    cfg = EnvConfig(warmup=5.0, n_components=50)
    ds = tune_wave_by_wave_table((1.0,), (6.0,), env_config=cfg, **settings)
    assert output.exists()
    journal = (tmp_path / "table.nc.jsonl").read_text().splitlines()
    assert len(journal) == 2 and json.loads(journal[1])["Hs"] == 1.0
    assert float(ds["P_law"][0, 0]) >= float(ds["P_constant"][0, 0])
    table = WaveByWaveTable.from_netcdf(output)
    assert table.parameters(1.0, 6.0) == pytest.approx(
        (float(ds["R0"][0, 0]), float(ds["k"][0, 0]), float(ds["phi"][0, 0]))
    )

    import agents.wave_by_wave_table as module

    def no_tuning(*args, **kwargs):
        raise AssertionError("a journaled sea state was tuned again")

    monkeypatch.setattr(module, "tune_wave_by_wave_agent", no_tuning)
    again = tune_wave_by_wave_table((1.0,), (6.0,), env_config=cfg, **settings)
    xr.testing.assert_identical(again[["R0", "k", "phi"]], ds[["R0", "k", "phi"]])
    with pytest.raises(ValueError, match="written with other settings"):
        tune_wave_by_wave_table((1.0,), (6.0,), env_config=cfg, **(settings | {"seeds": (1,)}))


def test_table_generator_bad_arguments(tmp_path):
    with pytest.raises(ValueError, match="Hs"):
        tune_wave_by_wave_table((), (6.0,), progress=False)
    with pytest.raises(ValueError, match=r"Tp\[0\] = -6.0 is not a peak period"):
        tune_wave_by_wave_table((1.0,), (-6.0,), progress=False)
    with pytest.raises(ValueError, match="sea state"):
        tune_wave_by_wave_table((1.0,), (100.0,), progress=False)
    with pytest.raises(ValueError, match="folder"):
        tune_wave_by_wave_table((1.0,), (6.0,), output=tmp_path / "no" / "t.nc", progress=False)


def test_main_writes_a_table(tmp_path, capsys, monkeypatch):
    import agents.wave_by_wave_table as module

    def fake_tuning(cfg, seeds, max_evaluations, tol):
        history = [(3.0, 0.0, 0.0, 100.0), (2.0, 0.5, 0.1, 110.0)]
        return WaveByWaveAgent(2.0, 0.5, 0.1, cfg), history

    monkeypatch.setattr(module, "tune_wave_by_wave_agent", fake_tuning)
    output = tmp_path / "t.nc"
    assert main(["--output", str(output), "--Hs", "1", "2", "--Tp", "6", "--no-progress"]) == 0
    ds = xr.open_dataset(output)
    assert ds["R0"].shape == (2, 1) and float(ds["P_law"][0, 0]) == 110.0
    assert ds.attrs["command"].startswith("wec-gym wave-by-wave-table --output")
    assert "10.0 to 10.0 %" in capsys.readouterr().out
    ds.close()
