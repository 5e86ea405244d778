"""Golden-section search of the optimal constant load, and sea-state sweeps."""

import math

import numpy as np
import pytest
import xarray as xr

import wec_gym as wg
from wec_gym.optimize import optimize_load
from wec_gym.physics.waves import wave_power
from wec_gym.plotting import plot_history
from wec_gym.search import NonUnimodalWarning, golden_section_maximum
from wec_gym.sweeps import sweep_sea_states


def test_golden_section_agrees_with_dense_grid_on_a_smooth_function():
    """Location within the tolerance, value within 0.2 %, of a 100,001-point grid."""

    def f(x):
        return 3.0 - (x - 1.234) ** 2 + 0.1 * np.sin(3 * x)

    res = golden_section_maximum(f, -2.0, 4.0, tol=1e-3)
    grid = np.linspace(-2.0, 4.0, 100_001)
    best = grid[np.argmax(f(grid))]
    assert abs(res.x - best) <= 1e-3
    assert res.value == pytest.approx(f(best), rel=0.002)
    assert res.unimodal


def test_non_unimodal_curve_is_reported():
    def f(x):
        return np.exp(-((x - 1.0) ** 2) / 0.05) + 1.2 * np.exp(-((x - 3.0) ** 2) / 0.05)

    with pytest.warns(NonUnimodalWarning, match="local maxima"):
        res = golden_section_maximum(f, 0.0, 4.0, tol=1e-3, n_grid=9)
    assert not res.unimodal
    assert res.x == pytest.approx(3.0, abs=0.01)  # the higher peak is refined


def test_seed_regular_wave_converges_within_30_simulations(paper_config):
    opt = optimize_load(paper_config, wg.RegularWave(0.4, 0.8), duration=200.0, tol=0.01)
    assert opt.n_simulations <= 30
    assert opt.unimodal
    assert 0.5 < opt.R < 50.0
    assert len(opt.history) == opt.n_simulations


@pytest.mark.slow
def test_optimum_agrees_with_dense_grid_on_the_simulator(paper_config):
    """Golden-section R within its 2 % tolerance of a 41-point grid's best (refined
    by a parabola through the top three), power within 0.2 %."""
    wave = wg.RegularWave(0.4, 0.8)
    duration = 150.0
    opt = optimize_load(paper_config, wave, duration, bounds=(0.5, 20.0), tol=0.02)
    t0 = opt.attrs["t_start"]
    log_r = np.linspace(math.log(0.5), math.log(20.0), 41)
    powers = np.array([
        wg.simulate(paper_config.with_load(wg.ResistiveLoad(R=math.exp(x))), wave, duration,
                    record_dt=0.1).mean_power("load", t0)
        for x in log_r
    ])  # fmt: skip
    i = int(np.argmax(powers))
    a, b, _ = np.polyfit(log_r[i - 1 : i + 2], powers[i - 1 : i + 2], 2)
    x_best = -b / (2 * a)
    assert abs(math.log(opt.R) - x_best) <= math.log1p(0.02)
    assert opt.power == pytest.approx(powers.max(), rel=0.002)


def test_common_random_numbers_and_seed_averaging(paper_config):
    wave = wg.IrregularWave(Hs=0.8, Tp=7.0, seed=5)
    opt = optimize_load(paper_config, wave, 120.0, seeds=[1, 2], tol=0.05)
    assert opt.n_simulations == 2 * len(opt.history)
    assert opt.attrs["seeds"] == 2


def test_all_dc_loads_can_be_optimised(paper_config):
    for load in (wg.RCLoad(R=2.0, C=0.06), wg.BatteryLoad(R=2.0, C=0.06, E=50.0)):
        opt = optimize_load(
            paper_config.with_load(load), wg.RegularWave(0.4, 0.8), 100.0, tol=0.05
        )
        assert opt.power > 0


def test_bad_optimize_arguments(paper_config):
    wave = wg.RegularWave(0.4, 0.8)
    with pytest.raises(ValueError, match="bounds"):
        optimize_load(paper_config, wave, 100.0, bounds=(10.0, 1.0))
    with pytest.raises(ValueError, match="tol"):
        optimize_load(paper_config, wave, 100.0, tol=0.0)
    with pytest.raises(ValueError, match="GeneratorPTO"):
        optimize_load(paper_config.with_pto(wg.LinearDamperPTO(c=1e4)), wave, 100.0)


def test_history_figure(paper_config, tmp_path):
    opt = optimize_load(paper_config, wg.RegularWave(0.4, 0.8), 60.0, tol=0.1)
    path = plot_history(opt, tmp_path / "history.png")
    assert path.stat().st_size > 10_000


def test_wave_power_is_the_one_of_the_waves_module():
    from wec_gym import optimize
    from wec_gym.physics import waves

    assert optimize.wave_power is wave_power is waves.wave_power


def test_the_old_import_paths_still_work_for_one_release():
    """The names that left wec_gym.optimize and wec_gym.distributed are the same objects."""
    import subprocess
    import sys

    from wec_gym import distributed, optimize, plotting, ray_cluster, search, sweeps
    from wec_gym.physics import netcdf
    from wec_gym.sweeps import ray_tasks

    moved = {
        optimize: {
            sweeps: ("sweep_sea_states", "SeaStateJournal", "journaled_output_paths",
                     "sweep_settings", "TruncatedJournalWarning", "JOURNAL_FORMAT",
                     "JOURNAL_KIND", "SWEEP_N_GRID", "SWEEP_BACKENDS"),
            plotting: ("plot_history", "plot_sweep"),
            search: ("golden_section_maximum", "SearchResult", "NonUnimodalWarning"),
            netcdf: ("write_netcdf_atomically",),
        },
        distributed: {
            ray_cluster: ("INSTALL_HINT", "RayNotInstalledError", "check_address", "init_ray",
                          "require_ray"),
            ray_tasks: ("run_sweep_jobs", "SWEEP_MAX_RETRIES"),
        },
    }  # fmt: skip
    for old, homes in moved.items():
        for home, names in homes.items():
            for name in names:
                assert getattr(old, name) is getattr(home, name), (old.__name__, name)
    with pytest.raises(AttributeError, match="no attribute 'no_such_name'"):
        optimize.no_such_name  # noqa: B018
    code = "from wec_gym.optimize import *; from wec_gym.distributed import *"
    for first in ("wec_gym.optimize", "wec_gym.sweeps", "wec_gym.distributed"):
        done = subprocess.run([sys.executable, "-c", f"import {first}; {code}"],
                              capture_output=True, text=True)  # fmt: skip
        assert done.returncode == 0, done.stderr


def test_default_bounds_are_the_shared_resistance_range():
    import inspect

    from wec_gym.physics.constants import DEFAULT_RESISTANCE_RANGE

    for function in (optimize_load, sweep_sea_states):
        default = inspect.signature(function).parameters["bounds"].default
        assert default == DEFAULT_RESISTANCE_RANGE


PLOTTING_SCRIPT = """
import sys
from types import SimpleNamespace

import matplotlib
import numpy as np
import xarray as xr

matplotlib.use("svg")  # a user's choice, not Agg
from wec_gym.optimize import LoadOptimum
from wec_gym.plotting import plot_history, plot_sweep, plot_time_series

out = sys.argv[1]
opt = LoadOptimum(R=3.0, power=2e3, mechanical_power=3e3, history=[(1.0, 1e3), (3.0, 2e3)],
                  n_simulations=2, unimodal=True)
plot_history(opt, out + "/history.png")
grid = np.ones((2, 2))
ds = xr.Dataset({name: (("Hs", "Tp"), grid) for name in ("R_opt", "P_opt", "efficiency")},
                coords={"Hs": [0.5, 1.0], "Tp": [6.0, 8.0]})
plot_sweep(ds, out + "/sweep.png")
t = np.linspace(0.0, 10.0, 101)
result = SimpleNamespace(time=t, eta=np.sin(t), position=np.cos(t), velocity=-np.sin(t),
                         pto_power=t, load_power=0.9 * t, dc_voltage=2 * t)
plot_time_series(result, out + "/series.png", title="series")
assert matplotlib.get_backend() == "svg", matplotlib.get_backend()
assert "matplotlib.pyplot" not in sys.modules, "pyplot was imported"
"""


def test_figures_leave_the_users_backend_alone(tmp_path):
    """plot_history, plot_sweep and plot_time_series neither switch nor load a backend."""
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-c", PLOTTING_SCRIPT, str(tmp_path)],
                          capture_output=True, text=True)  # fmt: skip
    assert done.returncode == 0, done.stderr
    for name in ("history", "sweep", "series"):
        assert (tmp_path / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name


def test_no_figure_code_uses_pyplot_or_switches_the_backend():
    from pathlib import Path

    import wec_gym

    root = Path(wec_gym.__file__).parent
    for name in ("optimize.py", "plotting.py", "reproduction.py"):
        source = (root / name).read_text()
        for pattern in ("matplotlib.pyplot", "import pyplot", "matplotlib.use("):
            assert pattern not in source, (name, pattern)


def test_wave_power_deep_water_limit():
    """J = rho g^2 Hs^2 T_e / (64 pi) in deep water, within 1 %."""
    wave = wg.IrregularWave(Hs=2.0, Tp=5.0)
    t_e = 0.857 * 5.0
    expected = 1025 * 9.81**2 * 2.0**2 * t_e / (64 * np.pi)
    assert wave_power(wave, water_depth=1000.0) == pytest.approx(expected, rel=0.01)


def test_sweep_writes_results_and_resumes(paper_config, tmp_path):
    out = tmp_path / "sweep.nc"
    kwargs = dict(
        Hs=(0.5, 1.0), Tp=(6.0,), duration=60.0, tol=0.1, output=out, workers=1, progress=False
    )
    ds = sweep_sea_states(paper_config, **kwargs)
    assert ds["R_opt"].shape == (2, 1)
    assert ds["P_opt"].attrs["units"] == "W"
    assert np.all(ds["P_opt"].values > 0)
    assert np.all((ds["efficiency"].values > 0) & (ds["efficiency"].values < 1))
    journal = out.with_name("sweep.nc.jsonl")
    assert len(journal.read_text().splitlines()) == 3  # the settings header and 2 rows
    # drop one finished sea state from the journal: a rerun computes only that one
    journal.write_text("\n".join(journal.read_text().splitlines()[:2]) + "\n")
    again = sweep_sea_states(paper_config, **kwargs)
    assert len(journal.read_text().splitlines()) == 3
    np.testing.assert_allclose(again["R_opt"].values, ds["R_opt"].values)
    with xr.open_dataset(out) as saved:
        np.testing.assert_allclose(saved["P_opt"].values, ds["P_opt"].values)


def test_unseeded_waves_give_common_random_numbers():
    """An unseeded irregular wave is drawn once: every evaluation sees the same sea."""
    from wec_gym.optimize import _realisations

    (fixed,) = _realisations(wg.IrregularWave(Hs=1.0, Tp=6.0), None)
    a, b = fixed.components(), fixed.components()
    np.testing.assert_array_equal(a.phase, b.phase)
    seeded = _realisations(wg.IrregularWave(Hs=1.0, Tp=6.0), [3, 4])
    assert not np.allclose(seeded[0].components().phase, seeded[1].components().phase)
