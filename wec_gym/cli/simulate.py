"""``wec-gym simulate``: the heave model in one wave, its power summary, series and plot."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from .argument_types import non_negative, positive
from .options import (
    add_load_arguments,
    add_sea_state_arguments,
    check_averaging,
    check_load_flags,
    check_plot,
    check_sea_state_flags,
    check_wave_fits,
    check_writable,
    load_from_args,
    refuse_ignored,
    wave_from_args,
)

__all__ = ["add_command", "run"]


def add_command(commands: argparse._SubParsersAction) -> None:
    """Add ``simulate`` to the subcommands ``commands``."""
    sim = commands.add_parser(
        "simulate",
        help="simulate the buoy in a wave and summarise its power",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    add_sea_state_arguments(sim)
    run_group = sim.add_argument_group("run")
    run_group.add_argument("--duration", type=positive, default=300.0, help="simulated time [s]")
    run_group.add_argument("--dt", type=positive, default=1e-3, help="time step [s]")
    run_group.add_argument("--record-dt", type=positive, default=0.01,
                           help="output sample spacing [s]")  # fmt: skip
    run_group.add_argument("--t-start", type=non_negative, default=None,
                           help="start of the averaging window [s] (default: a third of the "
                           "run, and not before the wave's ramp of two peak periods ends)")  # fmt: skip
    add_load_arguments(sim)
    pto = sim.add_argument_group("power take-off")
    pto.add_argument("--pto", choices=["generator", "damper"], default="generator",
                     help="generator chain (seed study) or a linear mechanical damper")  # fmt: skip
    pto.add_argument("--damping", type=non_negative, default=4.0e4,
                     help="linear damper c [N s/m] (with --pto damper)")  # fmt: skip
    out = sim.add_argument_group("output")
    out.add_argument("--output", type=Path, default=None, help="time series file (.nc or .csv)")
    out.add_argument("--plot", type=Path, default=None, help="PNG of the time series")
    out.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    sim.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Run ``wec-gym simulate``; returns the exit status."""
    from ..physics.checks import require_time_step, steps_per_interval
    from ..physics.config import LinearDamperPTO, WECConfig
    from ..physics.simulator import simulate

    check_sea_state_flags(args)
    electrical = ("load", "resistance", "capacitance", "source_voltage", "connection")
    if args.pto == "damper":
        refuse_ignored(args, electrical, "--pto damper has no electrical load")
    else:
        refuse_ignored(args, ("damping",), "it sets the linear damper (add --pto damper)")
        check_load_flags(args)
    if args.output is not None:
        check_writable("--output", args.output, [".nc", ".csv"])
    check_plot("--plot", args.plot)
    wave, label = wave_from_args(args)
    config = WECConfig.paper()
    if args.pto == "damper":
        config = config.with_pto(LinearDamperPTO(c=args.damping))
        pto_label = f"linear damper c = {args.damping:g} N s/m"
    else:
        load = load_from_args(args, args.resistance)
        config = config.with_load(load)
        pto_label = f"generator with {load}"
    check_wave_fits(wave, config)
    require_time_step("dt", args.dt)
    steps_per_interval("record_dt", args.record_dt, "dt", args.dt)
    steps_per_interval("duration", args.duration, "record_dt", args.record_dt)
    ramp = 2.0 * wave.peak_period  # the simulator's default ramp
    if args.t_start is None:
        t_start = max(args.duration / 3, ramp)
        check_averaging(args.duration, t_start, args.record_dt,
                        f"the power is averaged from the end of the wave's start-up ramp of "
                        f"two peak periods ({ramp:g} s)", " or an explicit --t-start")  # fmt: skip
    else:
        t_start = args.t_start
        if t_start + args.record_dt > args.duration + 1e-9:
            raise ValueError(
                f"--t-start must be in [0, {args.duration - args.record_dt:g}] s (the duration "
                f"less one record interval); got {t_start:g}"
            )
    started = time.perf_counter()
    result = simulate(
        config,
        wave,
        args.duration,
        args.dt,
        record_dt=args.record_dt,
        progress=not args.no_progress,
    )
    elapsed = time.perf_counter() - started
    ledger = result.energy_ledger(t_start=t_start)
    print(f"{label}; {pto_label}")
    print(f"simulated {args.duration:g} s at dt = {args.dt:g} s in {elapsed:.2f} s "
          f"({args.duration / elapsed:,.0f} x real time; a first run includes compiling the kernels)")  # fmt: skip
    print(f"averaged over t >= {t_start:g} s:")
    kinds = ["excitation", "radiated", "mechanical"]
    if args.pto == "generator":
        kinds += ["stator_copper_loss", "cable_copper_loss", "diode_loss", "load"]
    for kind in kinds:
        name = kind.replace("_", " ")
        print(f"  mean {name:<18s} power {result.mean_power(kind, t_start) / 1e3:10.3f} kW")
    print(f"  heave std {np.std(result.position[result.time >= t_start]):.3f} m, "
          f"energy ledger residual {ledger['residual']:.3e} J "
          f"({abs(ledger['residual']) / max(abs(ledger['pto_work']), 1e-300):.1e} of PTO work)")  # fmt: skip
    if args.output is not None:
        args.output.parent.mkdir(parents=True, exist_ok=True)
        print(f"time series written to {result.save(args.output)}")
    if args.plot is not None:
        from ..plotting import plot_time_series

        args.plot.parent.mkdir(parents=True, exist_ok=True)
        plot_time_series(result, args.plot, title=label)
        print(f"plot written to {args.plot}")
    return 0
