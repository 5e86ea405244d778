"""Time of one sea-state optimum and of the default sea-state sweep.

- one golden-section optimum: 600 s of Pierson-Moskowitz sea (Hs 0.8 m, Tp 7.85 s) at
  1 ms steps, Load A, one seed, one core;
- the default sweep (Hs 0.5-3 m by 0.5 m, Tp 4-12 s by 2 s: 30 sea states, one seed,
  600 s per evaluation) on all cores, written to a temporary folder.

The first is timed after a warm-up optimum (JIT compile excluded); the sweep's worker
processes load the on-disk numba cache. Usage::

    python benchmarks/bench_optimize.py [--skip-sweep]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

import wec_gym as wg
from wec_gym.optimize import optimize_load, sweep_sea_states


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-sweep", action="store_true", help="time the single optimum only")
    args = parser.parse_args()
    config = wg.WECConfig.paper()
    wave = wg.IrregularWave(Hs=0.8, Tp=2 * np.pi / 0.8, seed=1)
    optimize_load(config, wave, 60.0, tol=0.2)  # warm-up
    t0 = time.perf_counter()
    opt = optimize_load(config, wave, 600.0)
    t_one = time.perf_counter() - t0
    print(f"one optimum, 600 s at 1 ms, one core: {t_one:.2f} s "
          f"({opt.n_simulations} simulations, R_opt = {opt.R:.3g} ohm, P = {opt.power:.0f} W)")  # fmt: skip
    if args.skip_sweep:
        return
    with tempfile.TemporaryDirectory() as folder:
        t0 = time.perf_counter()
        ds = sweep_sea_states(config, output=Path(folder) / "sweep.nc", progress=False)
        t_sweep = time.perf_counter() - t0
    n = ds.sizes["Hs"] * ds.sizes["Tp"]
    print(f"default sweep, {n} sea states on {os.cpu_count()} cores: {t_sweep:.0f} s "
          f"({t_sweep / 60:.1f} min; {int(ds['n_simulations'].sum())} simulations)")  # fmt: skip


if __name__ == "__main__":
    main()
