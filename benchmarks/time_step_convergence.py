"""Convergence of load power and energy ledger with the integration step; writes docs/time_step.md.

For loads A, B and C, a regular wave (amplitude 1 m, omega 0.8 rad/s) and an irregular
sea (Pierson-Moskowitz, Hs 2 m, Tp 8 s), with a constant resistance and with one
jumping every 0.25 s (log-uniform in [0.5, 50] ohm, the same draw for every step
size), each step size ``dt`` is run for ``--duration`` seconds and compared with
``dt = 0.1 ms``: the mean load power after ``--t-start`` and the ledger residual as a
share of PTO work. The largest step that keeps the load power within 0.1 % of the
0.1 ms answer and the ledger within 0.1 % in every case, and divides the env's control
interval of 0.25 s, is the recommended default. Usage::

    python benchmarks/time_step_convergence.py [--duration 200] [--output docs/time_step.md]
"""

from __future__ import annotations

import argparse
import math
import os
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np
from tqdm.auto import tqdm

import wec_gym as wg

REFERENCE_DT = 1e-4
STEPS = (2.5e-4, 5e-4, 1e-3, 2e-3, 2.5e-3, 4e-3, 5e-3)
CONTROL_INTERVAL = 0.25
POWER_TOLERANCE = 1e-3
LEDGER_TOLERANCE = 1e-3
LOADS = {
    "A": wg.ResistiveLoad(R=3.0),
    "B": wg.RCLoad(R=3.0, C=0.06),
    "C": wg.BatteryLoad(R=3.0, C=0.06, E=100.0),
}
WAVES = {
    "regular": wg.RegularWave(amplitude=1.0, omega=0.8),
    "irregular": wg.IrregularWave(Hs=2.0, Tp=8.0, seed=1),
}


def _schedules(duration: float) -> dict[str, object]:
    rng = np.random.default_rng(0)
    table = np.exp(rng.uniform(np.log(0.5), np.log(50.0), math.ceil(duration / 0.25) + 2))

    def jumping(t: np.ndarray) -> np.ndarray:
        return table[np.floor(np.asarray(t) / CONTROL_INTERVAL + 1e-9).astype(int)]

    return {"constant": None, "jumping": jumping}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=200.0, help="simulated time [s]")
    parser.add_argument("--t-start", type=float, default=50.0, help="averaging start [s]")
    parser.add_argument("--output", type=Path, default=Path("docs/time_step.md"))
    args = parser.parse_args()
    args.output.parent.mkdir(parents=True, exist_ok=True)
    cases = [(w, load, s) for w in WAVES for load in LOADS for s in _schedules(args.duration)]
    rows = []
    worst = {dt: (0.0, 0.0) for dt in STEPS}
    t_wall = time.perf_counter()
    for wave_name, load_name, schedule_name in tqdm(cases, desc="cases"):
        config = wg.WECConfig.paper().with_load(LOADS[load_name])
        schedule = _schedules(args.duration)[schedule_name]
        figures = {}
        for dt in (REFERENCE_DT, *STEPS):
            res = wg.simulate(
                config, WAVES[wave_name], args.duration, dt, resistance=schedule,
                record_dt=round(0.01 / dt) * dt if dt < 0.01 else dt,
            )  # fmt: skip
            ledger = res.energy_ledger(t_start=args.t_start)
            figures[dt] = (
                res.mean_power("load", t_start=args.t_start),
                ledger["residual"] / ledger["pto_work"],
            )
        p_ref = figures[REFERENCE_DT][0]
        row = [
            wave_name,
            load_name,
            schedule_name,
            f"{p_ref:.1f}",
            f"{figures[REFERENCE_DT][1]:+.1e}",
        ]
        for dt in STEPS:
            power, residual = figures[dt]
            error = power / p_ref - 1.0
            row.append(f"{100 * error:+.3f} / {residual:+.1e}")
            worst[dt] = (max(worst[dt][0], abs(error)), max(worst[dt][1], abs(residual)))
        rows.append(row)
    wall = time.perf_counter() - t_wall

    passing = [
        dt
        for dt in STEPS
        if worst[dt][0] <= POWER_TOLERANCE
        and worst[dt][1] <= LEDGER_TOLERANCE
        and abs(CONTROL_INTERVAL / dt - round(CONTROL_INTERVAL / dt)) < 1e-9
    ]
    largest = max(passing) if passing else None
    head = ["wave", "load", "resistance", "P_load at 0.1 ms [W]", "ledger at 0.1 ms"]
    head += [f"dt = {1e3 * dt:g} ms" for dt in STEPS]
    lines = [
        "# Integration step: convergence of load power and energy ledger",
        "",
        "Written by `python benchmarks/time_step_convergence.py"
        f" --duration {args.duration:g} --t-start {args.t_start:g}` "
        f"({wall:.0f} s on one core). Each cell: load power error against dt = 0.1 ms [%] / "
        "ledger residual as a share of PTO work, averaged from "
        f"{args.t_start:g} s to {args.duration:g} s. Regular wave: amplitude 1 m, omega "
        "0.8 rad/s; irregular: Pierson-Moskowitz, Hs 2 m, Tp 8 s, seed 1. Jumping "
        "resistance: log-uniform in [0.5, 50] ohm, a new value every 0.25 s (the env's "
        "control interval).",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
        *("| " + " | ".join(row) + " |" for row in rows),
        "",
        "Worst case over all rows:",
        "",
        "| dt [ms] | worst load power error [%] | worst ledger residual | divides 0.25 s |",
        "|---|---|---|---|",
        *(
            f"| {1e3 * dt:g} | {100 * worst[dt][0]:.3f} | {worst[dt][1]:.1e} | "
            f"{'yes' if abs(CONTROL_INTERVAL / dt - round(CONTROL_INTERVAL / dt)) < 1e-9 else 'no'} |"
            for dt in STEPS
        ),
        "",
        (
            f"Largest step within {100 * POWER_TOLERANCE:g} % of the 0.1 ms load power and "
            f"with the ledger closed within {100 * LEDGER_TOLERANCE:g} % in every case, "
            f"dividing the control interval: **{1e3 * largest:g} ms**."
            if largest is not None
            else "No step meets both tolerances in every case."
        ),
        "",
    ]
    args.output.write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
