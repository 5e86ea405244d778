"""Sweeps, training runs and the hyperparameter search on Ray; and no Ray without --ray."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import wec_gym as wg
from wec_gym.cli import main
from wec_gym.sweeps import SeaStateJob, ray_tasks, sweep_sea_states

#: The 2 x 2 grid of tests/test_sweep_journal.py, shorter: about 0.3 s per sea state.
SWEEP = dict(
    Hs=[0.5, 1.0],
    Tp=[4.0, 5.0],
    duration=40.0,
    tol=0.2,
    bounds=[0.5, 20.0],
    seeds=[0],
    progress=False,
)
N_STATES = 4
#: Options of a run of a few seconds (as in tests/test_training.py).
TINY_TRAIN = [
    "--set", "n_envs=2", "n_steps=64", "batch_size=64", "n_epochs=1",
    "--env-kwargs", "warmup=10.0", "episode_duration=30.0", "--eval-seeds", "900",
    "--eval-freq", "128", "--checkpoint-freq", "128", "--no-progress",
]  # fmt: skip
RUN_FILES = {
    "model.zip", "best_model.zip", "vecnormalize.pkl", "config.json", "learning_curve.csv",
    "learning_curve.png", "checkpoints",
}  # fmt: skip
INSTALL = 'pip install "wec-gym[distributed]"'

DRIVER_SCRIPT = """
import json, sys
import wec_gym as wg
from wec_gym.ray_cluster import init_ray
from wec_gym.sweeps import sweep_sea_states
init_ray(sys.argv[1])
sweep_sea_states(wg.WECConfig.paper(), output=sys.argv[2], backend="ray",
                 **json.loads(sys.argv[3]))
"""


@pytest.fixture(scope="module")
def ray_address():
    """A Ray instance of two cores in this process, shared by the tests of this module."""
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray.get_runtime_context().gcs_address
    ray.shutdown()


@pytest.fixture(scope="module")
def pool_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("pool") / "sweep.nc"
    return sweep_sea_states(wg.WECConfig.paper(), output=out, workers=2, **SWEEP)


def rows_of(journal):
    text = journal.read_text()
    assert text.endswith("\n")
    header, *rows = (json.loads(line) for line in text.splitlines())
    assert header["journal"] == "wec-gym sea-state sweep"
    return rows


def assert_same_figures(ds, reference):
    """Equal to round-off: the same computation, in other processes."""
    assert list(ds.data_vars) == list(reference.data_vars) and ds.attrs == reference.attrs
    for name in reference.data_vars:
        np.testing.assert_allclose(ds[name], reference[name], rtol=1e-12, atol=0, err_msg=name)
        assert ds[name].attrs == reference[name].attrs


# ------------------------------------------------------------------- sweeps
def test_a_sweep_on_ray_equals_the_local_pool(ray_address, pool_sweep, tmp_path):
    out = tmp_path / "sweep.nc"
    ds = sweep_sea_states(wg.WECConfig.paper(), output=out, backend="ray", **SWEEP)
    assert_same_figures(ds, pool_sweep)
    with xr.open_dataset(out) as saved:
        assert_same_figures(saved.load(), pool_sweep)
    rows = rows_of(Path(f"{out}.jsonl"))
    assert sorted((r["Hs"], r["Tp"]) for r in rows) == [
        (0.5, 4.0),
        (0.5, 5.0),
        (1.0, 4.0),
        (1.0, 5.0),
    ]


def test_a_killed_driver_resumes_without_recomputing(
    ray_address, pool_sweep, tmp_path, monkeypatch
):
    """The driver (its own process, on the same cluster) is killed once two sea states are
    in the journal; the resumed sweep computes only the others."""
    out = tmp_path / "sweep.nc"
    journal = Path(f"{out}.jsonl")
    driver = subprocess.Popen(
        [sys.executable, "-c", DRIVER_SCRIPT, ray_address, str(out), json.dumps(SWEEP)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 90.0
    while not (journal.exists() and journal.read_text().count("\n") >= 3):
        if driver.poll() is not None:
            pytest.fail(f"the driver ended early: {driver.stderr.read()[-2000:]}")
        if time.monotonic() > deadline:
            driver.kill()
            pytest.fail("the driver wrote no two sea states within 90 s")
        time.sleep(0.01)
    os.kill(driver.pid, signal.SIGKILL)
    driver.wait(timeout=10)
    driver.stderr.close()
    kept = rows_of(journal)
    assert 2 <= len(kept) < N_STATES and not out.exists()

    computed = []
    run_sweep_jobs = ray_tasks.run_sweep_jobs

    def counting(jobs, *args, **kwargs):
        computed.extend(job.sea_state for job in jobs)
        return run_sweep_jobs(jobs, *args, **kwargs)

    monkeypatch.setattr(ray_tasks, "run_sweep_jobs", counting)
    ds = sweep_sea_states(wg.WECConfig.paper(), output=out, backend="ray", **SWEEP)
    rows = rows_of(journal)
    assert rows[: len(kept)] == kept  # the first rows untouched
    assert len(computed) == N_STATES - len(kept) == len(rows) - len(kept)
    assert not {(r["Hs"], r["Tp"]) for r in kept} & set(computed)
    assert_same_figures(ds, pool_sweep)


def test_the_sweep_command_runs_on_ray(ray_address, pool_sweep, tmp_path, capsys):
    out = tmp_path / "sweep.nc"
    code = main(["sweep", "--hs", "0.5", "1.0", "--tp", "4", "--duration", "40", "--tol",
                 "0.2", "--output", str(out), "--no-progress", "--ray", ray_address])  # fmt: skip
    assert code == 0, capsys.readouterr().err
    with xr.open_dataset(out) as ds:
        assert ds["R_opt"].shape == (2, 1)
    assert "sweep of 2 sea states" in capsys.readouterr().out


# ----------------------------------------------------------------- training
def test_train_on_ray_writes_a_complete_run_directory_per_seed(ray_address, tmp_path, capsys):
    code = main(["train", "--algo", "ppo", "--seeds", "0-1", "--timesteps", "128",
                 "--run-dir", str(tmp_path), "--ray", ray_address, *TINY_TRAIN])  # fmt: skip
    assert code == 0, capsys.readouterr().err
    for seed in (0, 1):
        run = tmp_path / f"ppo-WaveToWire-v1-seed{seed}"
        assert RUN_FILES <= {p.name for p in run.iterdir()}, run
        config = json.loads((run / "config.json").read_text())
        assert config["seed"] == seed and config["total_timesteps"] == 128
        assert f"--seed {seed} " in config["command"] and "--ray" not in config["command"]
        state = json.loads((run / "checkpoints" / "state.json").read_text())
        assert state["num_timesteps"] == 128 and len(state["curve"]) == 1
    assert (tmp_path / "tune").is_dir()  # Tune's checkpoints of the trials


def test_a_failed_trial_resumes_from_its_tune_checkpoint(tmp_path):
    """A new attempt of a trial gets Tune's checkpoint back into its run directory."""
    from training.ray_runs import _restore

    saved = tmp_path / "checkpoint"
    saved.mkdir()
    (saved / "model.zip").write_bytes(b"model")
    (saved / "state.json").write_text('{"num_timesteps": 128, "curve": []}')
    (saved / "config.json").write_text("{}")

    class Checkpoint:
        def as_directory(self):
            import contextlib

            return contextlib.nullcontext(str(saved))

    run_dir = tmp_path / "run"
    assert _restore(Checkpoint(), run_dir, resume=False) is True
    assert (run_dir / "checkpoints" / "model.zip").read_bytes() == b"model"
    assert (run_dir / "config.json").is_file()
    assert _restore(None, run_dir, resume=False) is False and not run_dir.exists()


def test_tune_writes_a_best_config_that_train_reads(ray_address, tmp_path, capsys):
    from training.train import load_hyperparams

    out = tmp_path / "search"
    code = main(["tune", "--algo", "ppo", "--samples", "2", "--timesteps", "128",
                 "--space", "learning_rate=[loguniform, 1e-4, 1e-3]", "--output", str(out),
                 "--ray", ray_address, *TINY_TRAIN[:-5], "--eval-freq", "128",
                 "--no-progress"])  # fmt: skip
    assert code == 0, capsys.readouterr().err
    assert "best config" in capsys.readouterr().out
    hp = load_hyperparams("ppo", "wec_gym/WaveToWire-v1", out / "best.yml")
    assert 1e-4 <= hp["learning_rate"] <= 1e-3 and hp["n_envs"] == 2 and hp["gamma"] == 0.9
    assert hp["policy_kwargs"] == "dict(net_arch=[64, 64])"
    table = (out / "trials.csv").read_text().splitlines()
    assert table[0].startswith("trial_id,learning_rate,") and len(table) == 3
    assert all(row.endswith(("completed", "stopped early")) for row in table[1:])
    assert (out / "trials.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    run = tmp_path / "retrained"
    code = main(["train", "--algo", "ppo", "-conf", str(out / "best.yml"), "--timesteps",
                 "128", "--run-dir", str(run), *TINY_TRAIN[5:]])  # fmt: skip
    assert code == 0 and json.loads((run / "config.json").read_text())["hyperparams"][
        "learning_rate"
    ] == pytest.approx(hp["learning_rate"])


# ------------------------------------------------------------ without Ray
def test_without_the_extra_ray_options_say_what_to_install(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "ray", None)  # makes `import ray` fail
    out = tmp_path / "sweep.nc"
    commands = [
        ["sweep", "--hs", "0.5", "--tp", "4", "--duration", "100", "--output", str(out),
         "--ray", "local"],
        ["train", "--algo", "ppo", "--seeds", "0-1", "--run-dir", str(tmp_path / "runs"),
         "--ray", "auto"],
        ["tune", "--algo", "ppo", "--output", str(tmp_path / "search")],
    ]  # fmt: skip
    for command in commands:
        assert main(command) == 2, command
        assert INSTALL in capsys.readouterr().err, command
    assert not any(tmp_path.iterdir())  # nothing written
    with pytest.raises(ImportError, match=r"wec-gym\[distributed\]"):
        sweep_sea_states(wg.WECConfig.paper(), backend="ray", **SWEEP)


def test_a_bad_ray_address_is_refused_by_name(tmp_path, capsys):
    out = tmp_path / "sweep.nc"
    assert (
        main(["sweep", "--hs", "0.5", "--tp", "4", "--output", str(out), "--ray", "nowhere"]) == 2
    )
    assert "the Ray address must be 'local'" in capsys.readouterr().err
    with pytest.raises(ValueError, match="backend must be one of"):
        sweep_sea_states(wg.WECConfig.paper(), backend="dask", **SWEEP)
    with pytest.raises(ValueError, match="ray_address applies to backend 'ray' only"):
        sweep_sea_states(wg.WECConfig.paper(), ray_address="auto", **SWEEP)
    assert not any(tmp_path.iterdir())


def test_nothing_imports_ray_without_the_switch(tmp_path):
    code = f"""
import sys
import wec_gym, training, agents, training.cli, training.train, agents.policies
from wec_gym.cli import main
for command in (["train", "--help"], ["tune", "--help"], ["sweep", "--help"]):
    try:
        main(command)
    except SystemExit:
        pass
assert main(["sweep", "--hs", "0.5", "--tp", "4", "--duration", "30", "--tol", "0.5",
             "--workers", "1", "--output", {str(tmp_path / "s.nc")!r}, "--no-progress"]) == 0
assert main(["train", "--algo", "ppo", "--seeds", "0-1", "--timesteps", "64",
             "--run-dir", {str(tmp_path / "runs")!r}, "--set", "n_envs=1", "n_steps=64",
             "batch_size=64", "n_epochs=1", "--env-kwargs", "warmup=10.0",
             "episode_duration=20.0", "--eval-seeds", "900", "--no-progress"]) == 0
assert "ray" not in sys.modules, sorted(m for m in sys.modules if m.startswith("ray"))
"""
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-3000:]
    runs = sorted(p.name for p in (tmp_path / "runs").iterdir())
    assert runs == ["ppo-WaveToWire-v1-seed0", "ppo-WaveToWire-v1-seed1"]


def test_a_worker_killed_mid_task_is_retried(ray_address, tmp_path):
    """Ray's task retries: each job's first attempt kills its worker process."""
    marker_dir = str(tmp_path)

    def task(job):
        marker = os.path.join(marker_dir, f"{job.Hs}-{job.Tp}")
        if not os.path.exists(marker):
            with open(marker, "w"):
                pass
            os._exit(1)  # the worker dies in the middle of the task
        return {"Hs": job.Hs, "Tp": job.Tp}

    settings = dict(spectrum="pierson-moskowitz", seeds=(0,), duration=40.0,
                    bounds=(0.5, 20.0), tol=0.2, dt=1e-3)  # fmt: skip
    jobs = [
        SeaStateJob(wg.WECConfig.paper(), hs, tp, **settings)
        for hs, tp in [(0.5, 4.0), (1.0, 5.0)]
    ]
    rows = []
    ray_tasks.run_sweep_jobs(jobs, rows.append, task)
    assert sorted((row["Hs"], row["Tp"]) for row in rows) == [(0.5, 4.0), (1.0, 5.0)]
    assert sorted(os.listdir(marker_dir)) == ["0.5-4.0", "1.0-5.0"]  # both first tries died
