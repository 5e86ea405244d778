"""``wec-gym optimize``: the golden-section optimum of a constant load in one sea state."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from .argument_types import positive, seed, tolerance
from .options import (
    OPTIMIZE_DT,
    add_load_arguments,
    add_sea_state_arguments,
    check_averaging,
    check_load_flags,
    check_plot,
    check_sea_state_flags,
    check_wave_fits,
    load_from_args,
    refuse_ignored,
    require_distinct,
    wave_from_args,
)

__all__ = ["add_command", "run"]


def add_command(commands: argparse._SubParsersAction) -> None:
    """Add ``optimize`` to the subcommands ``commands``."""
    from ..physics.constants import DEFAULT_RESISTANCE_RANGE

    opt = commands.add_parser(
        "optimize",
        help="golden-section search of the best constant load resistance for a sea state",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    add_sea_state_arguments(opt)
    add_load_arguments(opt, with_resistance=False)
    opt.add_argument(
        "--duration", type=positive, default=600.0, help="simulated time per evaluation [s]"
    )
    opt.add_argument("--seeds", type=seed, nargs="+", default=[1],
                     help="wave seeds averaged over (irregular waves)")  # fmt: skip
    opt.add_argument("--r-min", type=positive, default=DEFAULT_RESISTANCE_RANGE[0],
                     help="lowest resistance [ohm]")  # fmt: skip
    opt.add_argument("--r-max", type=positive, default=DEFAULT_RESISTANCE_RANGE[1],
                     help="highest resistance [ohm]")  # fmt: skip
    opt.add_argument("--tol", type=tolerance, default=0.01, help="relative tolerance on R [-]")
    opt.add_argument("--plot", type=Path, default=None, help="PNG of the search history")
    opt.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Run ``wec-gym optimize``; returns the exit status."""
    from ..optimize import optimize_load, plot_history
    from ..physics.checks import steps_per_interval
    from ..physics.config import WECConfig

    check_sea_state_flags(args)
    check_load_flags(args)
    refuse_ignored(args, ("seed",), "optimize averages over the seeds of --seeds")
    if args.wave == "regular":
        refuse_ignored(args, ("seeds",), "a regular wave has no random phases")
    require_distinct("--seeds", args.seeds)
    if not args.r_min < args.r_max:
        raise ValueError(f"--r-max must be > --r-min = {args.r_min:g} ohm; got {args.r_max:g} ohm")
    check_plot("--plot", args.plot)
    wave, label = wave_from_args(args)
    config = WECConfig.paper().with_load(load_from_args(args, resistance=1.0))
    check_wave_fits(wave, config)
    steps_per_interval("duration", args.duration, "dt", OPTIMIZE_DT)
    first = max(args.duration / 5.0, 4.0 * wave.peak_period)  # optimize_load's t_start
    check_averaging(args.duration, first, 0.1,
                    f"the power is averaged from max(duration / 5, 4 peak periods = "
                    f"{4.0 * wave.peak_period:g} s)")  # fmt: skip
    started = time.perf_counter()
    opt = optimize_load(config, wave, args.duration, bounds=(args.r_min, args.r_max), tol=args.tol,
                        seeds=args.seeds if args.wave == "irregular" else None)  # fmt: skip
    elapsed = time.perf_counter() - started
    print(f"{label}; load {args.load}")
    print(f"optimal resistance R = {opt.R:.4g} ohm: mean load power {opt.power / 1e3:.3f} kW, "
          f"mechanical {opt.mechanical_power / 1e3:.3f} kW")  # fmt: skip
    print(f"{opt.n_simulations} simulations of {args.duration:g} s in {elapsed:.1f} s"
          + ("" if opt.unimodal else "; WARNING: the power curve has more than one maximum"))  # fmt: skip
    if args.plot is not None:
        args.plot.parent.mkdir(parents=True, exist_ok=True)
        plot_history(opt, args.plot, title=f"{label}: R_opt = {opt.R:.3g} ohm")
        print(f"history figure written to {args.plot}")
    return 0
