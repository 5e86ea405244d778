"""The env's configuration object and observation layout."""

import dataclasses
import json
import re

import gymnasium as gym
import numpy as np
import pytest

import wec_gym as wg
from wec_gym.envs import ENV_ID, OBSERVABLES, EnvConfig, ObservationLayout, WaveToWireEnv
from wec_gym.physics.kernel_interface import DC_VOLTAGE, POSITION, VELOCITY

FAST = dict(warmup=10.0, episode_duration=20.0)


def _docstring_table():
    """Rows of the observation table in the env's docstring: name -> (scale, unit, bounds)."""
    doc = WaveToWireEnv.__doc__
    assert doc is not None
    rows = re.findall(
        r"^\s*\| ``(\w+)``: [^|]+\| ([\d.e+-]+) \| ([^|]+?) \| \[([-\d.]+), ([-\d.]+)\] \|",
        doc,
        flags=re.M,
    )
    return {name: (float(s), unit.strip(), float(lo), float(hi)) for name, s, unit, lo, hi in rows}


def test_docstring_table_lists_every_observable_as_defined():
    table = _docstring_table()
    assert set(table) == set(OBSERVABLES)
    for name, (scale, unit, low, high) in table.items():
        obs = OBSERVABLES[name]
        assert (scale, low, high) == (obs.scale, obs.low, obs.high), name
        assert unit == obs.unit, name


@pytest.mark.parametrize("history", [1, 3])
def test_observation_index_reads_the_documented_sample(history):
    """observation_index(name, lag) holds the signal of ``lag`` intervals ago, scaled as the
    docstring table says, for every observable and lag."""
    names = tuple(OBSERVABLES)
    env = WaveToWireEnv(observations=names, history=history, **FAST)
    obs, _ = env.reset(seed=2)
    sim = env.simulator
    table = _docstring_table()
    past = []
    for k in range(history + 2):
        r = (0.6, 20.0, 3.0, 1.0, 45.0)[k]
        obs, _, _, _, info = env.step(np.array([env.action_of(r)], dtype=np.float32))
        series = sim.last_series
        past.append(
            {
                "eta": float(sim.elevation(sim.time)),
                "velocity": series[VELOCITY],
                "position": series[POSITION],
                "dc_voltage": series[DC_VOLTAGE],
                "dc_current": info["dc_voltage"] / r,  # Load A: i_dc = V / R
                "resistance": env.action_of(r),
            }
        )
    for name in names:
        scale, _, low, high = table[name]
        for lag in range(history):
            i = env.observation_index(name, lag)
            assert i == (history - 1 - lag) * len(names) + names.index(name)
            expected = np.clip(past[-1 - lag][name] / scale, low, high)
            assert obs[i] == pytest.approx(expected, rel=1e-5, abs=1e-6), (name, lag)
    assert (
        ObservationLayout(names, history).labels()[env.observation_index("velocity", 0)]
        == "velocity"
    )
    with pytest.raises(ValueError, match="lag"):
        env.observation_index("eta", history)
    with pytest.raises(KeyError, match="not observed"):
        WaveToWireEnv(observations=("eta",)).observation_index("velocity")


def test_env_config_round_trips_through_a_plain_dict():
    cfg = EnvConfig(
        config=wg.WECConfig.paper().with_load(wg.BatteryLoad(R=2.0, C=0.06, E=90.0)),
        sea_state=wg.SeaStateDistribution.scatter(Hs=(0.5, 2.0), Tp=(6.0, 9.0)),
        ctrl_dt=0.5,
        observations=("eta", "velocity", "position"),
        history=4,
        sea_state_drift=0.5,
    )
    data = cfg.to_dict()
    again = EnvConfig.from_dict(json.loads(json.dumps(data)))
    assert again == cfg
    assert again.config.hydro is wg.HydroData.default()
    env = WaveToWireEnv(env_config=data)
    assert env.env_config == cfg and env.n_substeps == 500


def test_every_field_passes_through_gymnasium_make():
    cfg = EnvConfig(
        sea_state=wg.SeaState(Hs=1.2, Tp=6.5, spectrum="jonswap"),
        ctrl_dt=0.5, sim_dt=5e-4, resistance_range=(1.0, 20.0), reward_scale=1e-2,
        observations=("velocity", "dc_voltage"), history=2, warmup=5.0,
        episode_duration=10.0, sea_state_drift=0.1, n_components=50,
    )  # fmt: skip
    env = gym.make(ENV_ID, **cfg.kwargs())
    assert env.unwrapped.env_config == cfg
    assert gym.make(ENV_ID, env_config=cfg).unwrapped.env_config == cfg
    assert env.unwrapped.n_substeps == 1000 and env.observation_space.shape == (4,)
    _, info = env.reset(seed=0)
    assert (info["Hs"], info["Tp"]) == (cfg.sea_state.Hs, cfg.sea_state.Tp)
    assert env.unwrapped.current_sea_state == cfg.sea_state
    _, _, _, _, info = env.step(env.action_space.sample())
    assert (info["Hs"], info["Tp"]) == (cfg.sea_state.Hs, cfg.sea_state.Tp)


@pytest.mark.parametrize(
    "field, value, error",
    [
        ("config", "paper", TypeError),
        ("config", wg.WECConfig.paper().with_pto(wg.LinearDamperPTO(c=1.0)), ValueError),
        ("config", wg.WECConfig.paper().with_load(wg.ACResistiveLoad(R=2.0)), ValueError),
        ("sea_state", (1.0, 6.0), TypeError),
        ("ctrl_dt", 0.0, ValueError),
        ("ctrl_dt", "0.25", TypeError),
        ("ctrl_dt", 0.2505, ValueError),
        ("sim_dt", 1.0, ValueError),
        ("resistance_range", (5.0, 1.0), ValueError),
        ("resistance_range", (0.0, 1.0), ValueError),
        ("resistance_range", 5.0, ValueError),
        ("reward_scale", -1.0, ValueError),
        ("reward_scale", float("nan"), ValueError),
        ("observations", ("eta", "speed"), ValueError),
        ("observations", ("eta", "eta"), ValueError),
        ("observations", (), ValueError),
        ("history", 0, ValueError),
        ("history", 2.5, TypeError),
        ("history", True, TypeError),
        ("history", "2", TypeError),
        ("warmup", -1.0, ValueError),
        ("episode_duration", 0.1, ValueError),
        ("sea_state_drift", -2.0, ValueError),
        ("n_components", 3, ValueError),
        ("n_components", 50.5, TypeError),
    ],
)
def test_every_bad_field_is_rejected_by_name(field, value, error):
    with pytest.raises(error, match=field):
        EnvConfig(**{field: value})
    with pytest.raises(error, match=field):
        WaveToWireEnv(**{field: value})


def test_unknown_arguments_and_dicts_are_rejected():
    with pytest.raises(TypeError, match="unknown arguments"):
        WaveToWireEnv(ctrldt=0.5)
    with pytest.raises(ValueError, match="type"):
        EnvConfig.from_dict({"config": {"type": "Nothing"}})
    copy = dataclasses.replace(wg.HydroData.default())  # equal data, not the shipped object
    with pytest.raises(ValueError, match="hydro"):
        EnvConfig(config=wg.WECConfig(hydro=copy)).to_dict()


def test_render_leaves_the_matplotlib_backend_alone():
    import matplotlib

    before = matplotlib.get_backend()
    env = WaveToWireEnv(render_mode="rgb_array", **FAST)
    env.reset(seed=0)
    env.step(np.zeros(1, dtype=np.float32))
    frame = env.render()
    assert frame is not None and frame.ndim == 3 and frame.shape[2] == 3
    assert matplotlib.get_backend() == before


def test_regular_sea_draws_a_phase_per_seed_and_round_trips():
    from wec_gym.envs import RegularSea

    cfg = EnvConfig(sea_state=RegularSea(amplitude=0.4, omega=0.8), **FAST)
    assert EnvConfig.from_dict(json.loads(json.dumps(cfg.to_dict()))) == cfg
    env = WaveToWireEnv(env_config=cfg)
    first = [env.reset(seed=s)[0][0] for s in (0, 1, 0)]
    assert first[0] == first[2] and first[0] != first[1]  # same seed, same phase
    info = env.reset(seed=3)[1]
    assert (info["Hs"], info["Tp"]) == (pytest.approx(0.8), pytest.approx(2 * np.pi / 0.8))
    with pytest.raises(ValueError, match=r"amplitude|omega|steep"):
        RegularSea(amplitude=15.0, omega=0.8)
    with pytest.raises(ValueError, match="omega"):
        RegularSea(amplitude=0.001, omega=20.0)
