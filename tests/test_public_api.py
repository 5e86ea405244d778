"""The public names of DESIGN.md section 4, used exactly as written there."""

import gymnasium
import numpy as np

import wec_gym as wg


def test_design_names_work_as_documented():
    cfg = wg.WECConfig.paper()
    cfg2 = cfg.with_load(wg.ResistiveLoad(R=2.0))
    assert isinstance(wg.RCLoad(R=2.0, C=0.06), wg.RCLoad)
    assert wg.BatteryLoad(R=2.0, C=0.06, E=100.0).E == 100.0
    cfg3 = cfg.with_pto(wg.LinearDamperPTO(c=4.0e4))
    assert cfg3.pto.c == 4.0e4
    wave = wg.RegularWave(amplitude=0.4, omega=0.8)
    irregular = wg.IrregularWave(Hs=0.8, Tp=2 * np.pi / 0.8, spectrum="pierson-moskowitz", seed=1)
    bench = wg.PrescribedMotion.constant_velocity(0.5)
    res = wg.simulate(cfg2, wave, duration=30.0, dt=1e-3)
    res = wg.simulate(cfg2, irregular, duration=30.0, resistance=lambda t: 2.0 + (t > 15.0))
    assert set(np.unique(res.load_resistance)) == {2.0, 3.0}
    for series in (res.time, res.eta, res.position, res.velocity, res.dc_voltage):
        assert series.shape == res.time.shape and np.all(np.isfinite(series))
    assert res.mean_power("load", t_start=10.0) > 0
    assert "residual" in res.energy_ledger(t_start=10.0)
    assert wg.simulate(cfg2, bench, duration=0.5).mean_power("load") > 0
    hydro = wg.HydroData.default()
    for name in ("omega", "added_mass", "radiation_damping", "excitation"):
        assert getattr(hydro, name).shape == hydro.omega.shape
    assert hydro.added_mass_inf > 0 and hydro.hydrostatic_stiffness > 0
    assert "radiation_damping" in hydro.to_xarray()
    opt = wg.optimize_load(cfg2, wave, duration=60.0, tol=0.1)
    assert opt.R > 0 and opt.power > 0 and len(opt.history) > 0
    env = gymnasium.make("wec_gym/WaveToWire-v1")
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    env.close()


def test_physics_core_does_not_import_rl_libraries():
    """The layering of DESIGN.md: nothing under wec_gym/physics imports gymnasium, SB3 or torch."""
    import ast
    from pathlib import Path

    forbidden = {"gymnasium", "gym", "stable_baselines3", "torch"}
    for path in (Path(wg.__file__).parent / "physics").glob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names = [alias.name.split(".")[0] for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module.split(".")[0]]
            else:
                continue
            assert not forbidden.intersection(names), f"{path.name} imports {names}"
