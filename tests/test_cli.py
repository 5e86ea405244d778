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


def test_bem_help_lists_the_options(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["bem", "--help"])
    assert exit_info.value.code == 0
    text = capsys.readouterr().out
    for option in ("--output", "--diameter", "--draft", "--depth", "--rho", "--g",
                   "--resolution", "--omega-min", "--omega-max", "--omega-step",
                   "--no-convergence", "--no-progress", "pip install wec-gym[bem]"):  # fmt: skip
        assert option in text, option


def test_bem_help_does_not_import_capytaine():
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from wec_gym.cli import main\n"
        "try:\n    main(['bem', '--help'])\nexcept SystemExit:\n    pass\n"
        "assert 'capytaine' not in sys.modules"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "--resolution" in done.stdout


def test_bem_without_capytaine_says_what_to_install(tmp_path, monkeypatch, capsys):
    import sys

    monkeypatch.setitem(sys.modules, "capytaine", None)  # makes `import capytaine` fail
    out = tmp_path / "cylinder.nc"
    code = main(["bem", "--output", str(out), "--omega-min", "1", "--omega-max", "1",
                 "--resolution", "coarse", "--no-progress"])  # fmt: skip
    assert code == 2
    assert "pip install wec-gym[bem]" in capsys.readouterr().err
    assert not out.exists()


def test_bem_reports_bad_values(tmp_path, capsys):
    out = tmp_path / "cylinder.nc"
    assert main(["bem", "--output", str(out), "--draft", "30"]) == 2
    assert "draft" in capsys.readouterr().err
    assert main(["bem", "--output", str(out), "--omega-min", "2", "--omega-max", "1"]) == 2
    assert "omega_max" in capsys.readouterr().err


@pytest.mark.slow
def test_bem_writes_a_dataset_hydro_data_reads(tmp_path, capsys):
    """Coarse mesh, four frequencies: a few seconds on one core."""
    pytest.importorskip("capytaine")
    from wec_gym.physics.hydro import HydroData

    out = tmp_path / "cylinder.nc"
    code = main(["bem", "--output", str(out), "--resolution", "coarse", "--omega-min", "0.5",
                 "--omega-max", "2.0", "--omega-step", "0.5", "--no-progress"])  # fmt: skip
    assert code == 0
    assert f"wrote {out}: 4 frequencies" in capsys.readouterr().out
    data = HydroData.from_netcdf(out)
    np.testing.assert_allclose(data.omega, [0.5, 1.0, 1.5, 2.0])
    assert data.attrs["diameter"] == 4.0 and data.attrs["water_depth"] == 20.0
    shipped = HydroData.default()
    np.testing.assert_allclose(data.added_mass, shipped.added_mass_at(data.omega), rtol=0.03)


def test_python_m_wec_gym_is_the_command():
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "wec_gym", "bem", "--help"],
                          capture_output=True, text=True)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "--omega-step" in done.stdout
    done = subprocess.run([sys.executable, "-m", "wec_gym", "simulate", "--duration", "-5"],
                          capture_output=True, text=True)  # fmt: skip
    assert done.returncode == 2
    assert "argument --duration: must be a finite number > 0" in done.stderr
