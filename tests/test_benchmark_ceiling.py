"""The benchmark's ceiling (the gap-closed column) and its frequency-domain yardstick."""

from __future__ import annotations

import csv
import functools
import json

import numpy as np
import pytest

from agents import ConstantLoadAgent, PreviewAgent
from wec_gym import benchmark
from wec_gym.benchmark import ORACLE, BenchmarkSeaState, BenchmarkSuite, write_report, yardstick
from wec_gym.envs import EnvConfig, RegularSea, SeaState
from wec_gym.physics import WECConfig, heave_response
from wec_gym.physics.frequency_domain import regular_wave_bounds

SUITE = BenchmarkSuite(
    name="ceiling",
    sea_states=(
        BenchmarkSeaState("irregular", SeaState(0.8, 2 * np.pi / 0.8)),
        BenchmarkSeaState("regular", RegularSea(0.4, 0.8)),
    ),
    seeds=(1000, 1001),
    episode_duration=20.0,
    warmup=10.0,
    oracle_seeds=(0,),
    tolerance=0.05,
    trace_sea_state="irregular",
)


def _low_constant(cfg: EnvConfig) -> ConstantLoadAgent:
    return ConstantLoadAgent(1.0, cfg)


@pytest.fixture(scope="module")
def result() -> benchmark.BenchmarkResult:
    controllers = {
        "preview": functools.partial(PreviewAgent, horizon=1.5, candidates=4, lookahead_dt=5e-3),
        "low-constant": _low_constant,
    }
    return benchmark.run(controllers, SUITE, progress=False, ceiling="preview")


def test_gap_closed_runs_from_the_oracle_to_the_ceiling(result) -> None:
    for sea in result.sea_state_names:
        ceiling = result.row(sea, "preview").summary()["ratio_to_oracle"]
        assert ceiling > 1.0
        assert result.gap_closed(sea, ORACLE) == 0.0
        assert result.gap_closed(sea, "preview") == pytest.approx(1.0, rel=1e-12)
        low = result.row(sea, "low-constant").summary()["ratio_to_oracle"]
        assert result.gap_closed(sea, "low-constant") == pytest.approx(
            (low - 1.0) / (ceiling - 1.0), rel=1e-12
        )
    # a non-causal reference is never the best controller; it acts at the suite's interval
    assert result.best_controller() == "low-constant"
    assert result.track("preview") == "clairvoyant"
    assert {row.ctrl_dt for row in result.rows} == {SUITE.ctrl_dt}
    assert {t.controller for t in result.traces} == {"low-constant", "preview", ORACLE}


def test_the_report_carries_the_ceiling_and_the_yardstick(result, tmp_path) -> None:
    files = write_report(result, tmp_path)
    text = files["markdown"].read_text()
    assert "gap closed [-]" in text and "Ceiling: **preview**" in text
    assert "the ceiling, preview, reaches" in text
    assert "best passive linear damper" in text  # the regular sea's yardstick
    data = json.loads(files["json"].read_text())
    assert data["ceiling"] == "preview"
    assert data["gap_closed"]["regular"]["preview"] == pytest.approx(1.0)
    assert set(data["yardsticks"]) == {"regular"}
    with files["csv"].open() as f:
        rows = list(csv.DictReader(f))
    assert {float(r["gap_closed"]) for r in rows if r["controller"] == ORACLE} == {0.0}
    assert "gap closed" in result.table()


def test_without_a_ceiling_there_is_no_gap_column() -> None:
    suite = BenchmarkSuite(
        "plain", SUITE.sea_states[:1], (1000,), 10.0, warmup=10.0, oracle_seeds=(0,),
        tolerance=0.05, trace_sea_state="irregular",
    )  # fmt: skip
    out = benchmark.run({"low": _low_constant}, suite, progress=False, trace=False)
    assert np.isnan(out.gap_closed("irregular", "low"))
    assert "gap closed" not in out.table()
    with pytest.raises(ValueError, match="ceiling must be the name of one of the controllers"):
        benchmark.run({"low": _low_constant}, suite, progress=False, ceiling="preview")


def test_passive_damper_bound_is_the_best_constant_damper_of_the_linear_model() -> None:
    """Against a brute-force scan of the frequency-domain power over the damping."""
    config = WECConfig()
    hydro, buoy = config.hydro, config.buoy
    amplitude, omega = 0.4, 0.8
    bounds = regular_wave_bounds(
        hydro, omega, amplitude, buoy.moving_mass, buoy.hydrostatic_stiffness
    )
    dampings = np.geomspace(bounds.optimal_damping / 30, bounds.optimal_damping * 30, 20001)
    scan = np.array(
        [
            heave_response(
                hydro, omega, buoy.moving_mass, buoy.hydrostatic_stiffness, c
            ).absorbed_power[0]
            for c in dampings[::100]
        ]
    )
    best = float(scan.max()) * amplitude**2
    assert bounds.passive_damper >= best * (1 - 1e-12)
    assert bounds.passive_damper == pytest.approx(best, rel=1e-3)  # grid step 1.7 %
    # complex-conjugate control: the best PTO impedance c + i x, scanned over both
    w = np.array([omega])
    intrinsic = complex(
        hydro.radiation_damping_at(w)[0]
        + 1j * (omega * (buoy.moving_mass + hydro.added_mass_at(w)[0])
                - buoy.hydrostatic_stiffness / omega)
    )  # fmt: skip
    force = abs(complex(hydro.excitation_at(w)[0])) * amplitude
    c, x = np.meshgrid(
        np.linspace(0.2, 5.0, 801) * intrinsic.real, np.linspace(-3.0, 3.0, 1201) * intrinsic.imag
    )
    power = 0.5 * c * force**2 / np.abs(intrinsic + c + 1j * x) ** 2
    assert bounds.complex_conjugate == pytest.approx(power.max(), rel=1e-4)
    assert bounds.complex_conjugate > bounds.passive_damper
    assert yardstick(SUITE, SUITE.sea_state("regular")) == bounds
    assert yardstick(SUITE, SUITE.sea_state("irregular")) is None


def test_the_suite_adds_the_preview_only_when_asked() -> None:
    from agents.suite import PREVIEW, PREVIEW_SETTINGS, default_controllers

    assert PREVIEW not in default_controllers(switching="fixed")
    controllers = default_controllers(switching="fixed", preview=PREVIEW_SETTINGS)
    assert (controllers[PREVIEW].track, controllers[PREVIEW].tuning) == ("clairvoyant", "none")
    agent = controllers[PREVIEW].controller(SUITE.env_config_for(SUITE.sea_states[0]))
    assert isinstance(agent, PreviewAgent)
    assert agent.settings["horizon"] == PREVIEW_SETTINGS["horizon"]
    with pytest.raises(TypeError, match="preview must be a mapping"):
        default_controllers(switching="fixed", preview=3.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="horizon"):
        default_controllers(switching="fixed", preview={"horizon": -1.0})


class _PositionReader:
    """Holds one action; checks that it sees its own, longer observation."""

    def __init__(self, env_config: EnvConfig) -> None:
        self.env_config = env_config.replace(observations=(*env_config.observations, "position"))
        self.size = self.env_config.observation_layout.size
        self.seen: set[int] = set()

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        self.seen.add(np.asarray(observation).shape[-1])
        return np.zeros(1, dtype=np.float32), state


def test_a_factory_may_build_a_controller_that_observes_more() -> None:
    suite = BenchmarkSuite(
        "plain", SUITE.sea_states[:1], (1000,), 10.0, warmup=10.0, oracle_seeds=(0,),
        tolerance=0.05, trace_sea_state="irregular",
    )  # fmt: skip
    built: list[_PositionReader] = []

    def factory(cfg: EnvConfig) -> _PositionReader:
        built.append(_PositionReader(cfg))
        return built[-1]

    out = benchmark.run({"reader": factory}, suite, progress=False, trace=False)
    (reader,) = built
    assert reader.seen == {reader.size}
    assert reader.size == suite.env_config.observation_layout.size + 1
    assert out.row("irregular", "reader").evaluation.seeds == (1000,)
