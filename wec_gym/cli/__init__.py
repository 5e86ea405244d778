"""The ``wec-gym`` command line.

``wec-gym simulate`` runs the heave model in a regular or irregular wave, prints a
power summary and writes the time series (netCDF or CSV) and a plot; ``optimize`` and
``sweep`` search the best constant load; ``reproduce`` writes the seed-study page;
``bem`` computes the hydrodynamic dataset of a cylinder with Capytaine (the ``bem``
extra, imported only when the command runs); ``train`` trains an SB3 load controller,
``tune`` searches its hyperparameters with Ray Tune and ``benchmark`` scores controllers
against the golden-section optimum. ``--ray ADDRESS`` sends the sea states of ``sweep``
and the runs of ``train`` to a Ray cluster (the ``distributed`` extra, imported only then).
"""

from __future__ import annotations

import argparse
import math
import os
import shlex
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["main"]

#: Integration step of ``optimize`` and ``sweep`` [s] (optimize_load's default).
OPTIMIZE_DT = 1e-3
#: Smallest relative tolerance on R accepted: well within the search's evaluation limit.
MIN_TOLERANCE = 1e-6


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number; got {text!r}") from None


def _positive(text: str) -> float:
    value = _number(text)
    if not (np.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0; got {text}")
    return value


def _non_negative(text: str) -> float:
    value = _number(text)
    if not (np.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0; got {text}")
    return value


def _tolerance(text: str) -> float:
    value = _number(text)
    if not (np.isfinite(value) and MIN_TOLERANCE <= value < 1):
        raise argparse.ArgumentTypeError(
            f"must be a relative tolerance in [{MIN_TOLERANCE:g}, 1); got {text}"
        )
    return value


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer; got {text!r}") from None


def _seed(text: str) -> int:
    value = _integer(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be a seed, an integer >= 0; got {text}")
    return value


def _workers(text: str) -> int:
    value = _integer(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a number of processes >= 1; got {text}")
    return value


class _Store(argparse.Action):
    """argparse's ``store``, remembering which options were given (``args.given``)."""

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: Any,
        option_string: str | None = None,
    ) -> None:
        setattr(namespace, self.dest, values)
        namespace.given = getattr(namespace, "given", frozenset()) | {self.dest}


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose plain options record that they were given."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.register("action", None, _Store)
        self.register("action", "store", _Store)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``wec-gym`` and its subcommands."""
    from .physics.constants import DEFAULT_RESISTANCE_RANGE
    from .physics.waves import SPECTRA

    parser = _Parser(
        prog="wec-gym", description="Wave-to-wire model of a point-absorber wave energy converter."
    )
    sub = parser.add_subparsers(dest="command", required=True)
    sim = sub.add_parser(
        "simulate",
        help="simulate the buoy in a wave and summarise its power",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    _add_sea_state_arguments(sim)
    run = sim.add_argument_group("run")
    run.add_argument("--duration", type=_positive, default=300.0, help="simulated time [s]")
    run.add_argument("--dt", type=_positive, default=1e-3, help="time step [s]")
    run.add_argument("--record-dt", type=_positive, default=0.01, help="output sample spacing [s]")
    run.add_argument("--t-start", type=_non_negative, default=None,
                     help="start of the averaging window [s] (default: a third of the run, "
                     "and not before the wave's ramp of two peak periods ends)")  # fmt: skip
    _add_load_arguments(sim)
    pto = sim.add_argument_group("power take-off")
    pto.add_argument("--pto", choices=["generator", "damper"], default="generator",
                     help="generator chain (seed study) or a linear mechanical damper")  # fmt: skip
    pto.add_argument("--damping", type=_non_negative, default=4.0e4,
                     help="linear damper c [N s/m] (with --pto damper)")  # fmt: skip
    out = sim.add_argument_group("output")
    out.add_argument("--output", type=Path, default=None, help="time series file (.nc or .csv)")
    out.add_argument("--plot", type=Path, default=None, help="PNG of the time series")
    out.add_argument("--no-progress", action="store_true", help="hide the progress bar")

    opt = sub.add_parser(
        "optimize",
        help="golden-section search of the best constant load resistance for a sea state",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    _add_sea_state_arguments(opt)
    _add_load_arguments(opt, with_resistance=False)
    opt.add_argument(
        "--duration", type=_positive, default=600.0, help="simulated time per evaluation [s]"
    )
    opt.add_argument("--seeds", type=_seed, nargs="+", default=[1],
                     help="wave seeds averaged over (irregular waves)")  # fmt: skip
    opt.add_argument("--r-min", type=_positive, default=DEFAULT_RESISTANCE_RANGE[0],
                     help="lowest resistance [ohm]")  # fmt: skip
    opt.add_argument("--r-max", type=_positive, default=DEFAULT_RESISTANCE_RANGE[1],
                     help="highest resistance [ohm]")  # fmt: skip
    opt.add_argument("--tol", type=_tolerance, default=0.01, help="relative tolerance on R [-]")
    opt.add_argument("--plot", type=Path, default=None, help="PNG of the search history")

    swp = sub.add_parser(
        "sweep",
        help="optimal constant resistance over a grid of sea states (parallel, resumable)",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    swp.add_argument("--hs", type=_positive, nargs="+", default=[0.5, 1.0, 1.5, 2.0, 2.5, 3.0],
                     help="significant wave heights [m]")  # fmt: skip
    swp.add_argument("--tp", type=_positive, nargs="+", default=[4.0, 6.0, 8.0, 10.0, 12.0],
                     help="peak periods [s]")  # fmt: skip
    swp.add_argument("--spectrum", choices=SPECTRA, default="pierson-moskowitz")
    _add_load_arguments(swp, with_resistance=False)
    swp.add_argument(
        "--seeds", type=_seed, nargs="+", default=[0], help="wave seeds per sea state"
    )
    swp.add_argument(
        "--duration", type=_positive, default=600.0, help="simulated time per evaluation [s]"
    )
    swp.add_argument("--tol", type=_tolerance, default=0.02, help="relative tolerance on R [-]")
    swp.add_argument(
        "--workers", type=_workers, default=None, help="worker processes (default: all cores)"
    )
    swp.add_argument(
        "--output",
        type=Path,
        default=Path("sweep.nc"),
        help="result (netCDF); resumes from <output>.jsonl",
    )
    swp.add_argument(
        "--plot", type=Path, default=None, help="heat-map PNG (default: beside the output)"
    )
    swp.add_argument(
        "--ray", default=None, metavar="ADDRESS",
        help="run each sea state as a Ray task: 'local' (Ray in this process), 'auto' (the "
        "cluster running here) or HOST:PORT of a head node; --workers then caps the tasks "
        "in flight (needs the distributed extra)",
    )  # fmt: skip
    swp.add_argument("--no-progress", action="store_true", help="hide the progress bar")

    rep = sub.add_parser(
        "reproduce",
        help="run the seed study's cases and write docs/seed_reproduction.md with figures",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    rep.add_argument("--output-dir", type=Path, default=Path("docs"), help="folder of the page")
    rep.add_argument("--duration", type=_positive, default=300.0, help="regular-wave run [s]")
    rep.add_argument("--irregular-duration", type=_positive, default=1200.0,
                     help="irregular-wave run [s]")  # fmt: skip
    rep.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    _add_bem_parser(sub)
    from training.benchmark_cli import add_arguments as add_benchmark_arguments
    from training.cli import add_arguments as add_train_arguments
    from training.cli import add_tune_arguments

    add_train_arguments(
        sub.add_parser(
            "train",
            help="train a PPO, SAC or recurrent PPO load controller into a run directory",
            formatter_class=argparse.ArgumentDefaultsHelpFormatter,
        )
    )
    add_tune_arguments(
        sub.add_parser(
            "tune",
            help="search hyperparameters with Ray Tune (Optuna, ASHA); writes the best as YAML",
            formatter_class=argparse.ArgumentDefaultsHelpFormatter,
        )
    )
    from agents.wave_by_wave_table import TABLE_COMMAND_DESCRIPTION
    from agents.wave_by_wave_table import add_arguments as add_table_arguments

    add_table_arguments(
        sub.add_parser(
            "wave-by-wave-table",
            help="tune the wave-by-wave resistor law over a grid of sea states (netCDF)",
            description=TABLE_COMMAND_DESCRIPTION,
            formatter_class=argparse.ArgumentDefaultsHelpFormatter,
        )
    )
    add_benchmark_arguments(
        sub.add_parser(
            "benchmark",
            help="score the shipped policies and the baselines on the same held-out waves",
            formatter_class=argparse.ArgumentDefaultsHelpFormatter,
        )
    )
    return parser


def _add_bem_parser(sub: argparse._SubParsersAction) -> None:
    from .physics.bem import RESOLUTIONS
    from .physics.constants import RHO, G

    bem = sub.add_parser(
        "bem",
        help="heave hydrodynamics of a floating vertical cylinder (Capytaine BEM, 'bem' extra)",
        description="Compute the heave added mass, radiation damping and excitation of a "
        "floating vertical cylinder with Capytaine and write them as netCDF (needs the "
        "'bem' extra: pip install wec-gym[bem]).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    bem.add_argument("--output", required=True, type=Path, help="output netCDF file")
    bem.add_argument("--diameter", type=_number, default=4.0, help="diameter [m]")
    bem.add_argument("--draft", type=_number, default=0.5, help="draft [m]")
    bem.add_argument("--depth", type=_number, default=20.0,
                     help="water depth [m] ('inf' for deep water)")  # fmt: skip
    bem.add_argument("--rho", type=_number, default=RHO, help="water density [kg/m^3]")
    bem.add_argument("--g", type=_number, default=G, help="gravity [m/s^2]")
    bem.add_argument("--resolution", default="fine", choices=sorted(RESOLUTIONS),
                     help="mesh preset")  # fmt: skip
    bem.add_argument("--omega-min", type=_positive, default=0.05, help="first frequency [rad/s]")
    bem.add_argument("--omega-max", type=_positive, default=8.0, help="last frequency [rad/s]")
    bem.add_argument("--omega-step", type=_positive, default=0.05, help="frequency step [rad/s]")
    bem.add_argument("--no-convergence", action="store_true",
                     help="skip the mesh-convergence table (only made for 'fine')")  # fmt: skip
    bem.add_argument("--no-progress", action="store_true", help="no progress bar")


def _add_sea_state_arguments(parser: argparse.ArgumentParser) -> None:
    from .physics.waves import SPECTRA

    wave = parser.add_argument_group("wave")
    wave.add_argument("--wave", choices=["regular", "irregular"], default="regular")
    wave.add_argument("--height", type=_positive, default=0.8, help="regular wave height H [m]")
    wave.add_argument(
        "--omega", type=_positive, default=0.8, help="regular wave frequency [rad/s]"
    )
    wave.add_argument("--hs", type=_positive, default=0.8, help="significant wave height [m]")
    wave.add_argument("--tp", type=_positive, default=2 * np.pi / 0.8, help="peak period [s]")
    wave.add_argument("--spectrum", choices=SPECTRA, default="pierson-moskowitz")
    wave.add_argument("--gamma", type=_positive, default=3.3, help="JONSWAP peak enhancement [-]")
    wave.add_argument("--seed", type=_seed, default=1, help="seed of the wave phases (irregular)")


def _add_load_arguments(parser: argparse.ArgumentParser, with_resistance: bool = True) -> None:
    pto = parser.add_argument_group("load")
    pto.add_argument("--load", choices=["A", "B", "C"] + (["ac"] if with_resistance else []), default="A",
                     help="A: resistor; B: R parallel C; C: C parallel (R + source E)"
                     + ("; ac: three-phase resistive load without rectifier" if with_resistance else ""))  # fmt: skip
    if with_resistance:
        pto.add_argument(
            "--resistance", type=_positive, default=3.0, help="load resistance R [ohm]"
        )
    pto.add_argument("--capacitance", type=_positive, default=0.06, help="DC capacitance C [F]")
    pto.add_argument("--source-voltage", type=_non_negative, default=100.0,
                     help="Load C source voltage E [V]")  # fmt: skip
    if with_resistance:
        pto.add_argument("--connection", choices=["star", "delta"], default="delta",
                         help="connection of the AC load")  # fmt: skip


def _flag(dest: str) -> str:
    return "--" + dest.replace("_", "-")


def _refuse_ignored(args: argparse.Namespace, dests: Sequence[str], reason: str) -> None:
    """ValueError if one of the options ``dests`` was given although it would be ignored."""
    given: frozenset[str] = getattr(args, "given", frozenset())
    for dest in dests:
        if dest in given:
            raise ValueError(f"{_flag(dest)} would be ignored: {reason}")


def _check_sea_state_flags(args: argparse.Namespace) -> None:
    if args.wave == "regular":
        _refuse_ignored(args, ("hs", "tp", "spectrum", "gamma", "seed"),
                        "it sets the irregular sea and this run has --wave regular "
                        "(add --wave irregular)")  # fmt: skip
        return
    _refuse_ignored(args, ("height", "omega"),
                    "it sets the regular wave and this run has --wave irregular")  # fmt: skip
    if args.spectrum != "jonswap":
        _refuse_ignored(args, ("gamma",),
                        f"it sets the JONSWAP peak and this run has --spectrum {args.spectrum}")  # fmt: skip


def _check_load_flags(args: argparse.Namespace) -> None:
    load = args.load
    if load not in ("B", "C"):
        _refuse_ignored(args, ("capacitance",),
                        f"--load {load} has no capacitor (only --load B and C have one)")  # fmt: skip
    if load != "C":
        _refuse_ignored(args, ("source_voltage",),
                        f"--load {load} has no source (only --load C has one)")  # fmt: skip
    if load != "ac":
        _refuse_ignored(args, ("connection",),
                        f"--load {load} is a DC load (only --load ac has a connection)")  # fmt: skip


def _plot_formats() -> set[str]:
    from matplotlib.figure import Figure

    return {f".{name}" for name in Figure().canvas.get_supported_filetypes()}


def _check_writable(flag: str, path: Path, suffixes: Sequence[str] | None = None) -> None:
    """ValueError unless ``path`` can be written (its missing folders created) [before a run].

    ``suffixes`` lists the file endings allowed; ``None`` for a folder.
    """
    if suffixes is not None and path.suffix.lower() not in suffixes:
        raise ValueError(f"{flag} must end in {', '.join(sorted(suffixes))}; got {str(path)!r}")
    if suffixes is not None and path.is_dir():
        raise ValueError(f"{flag} must be a file, not the folder {str(path)!r}")
    if suffixes is None and path.exists() and not path.is_dir():
        raise ValueError(f"{flag} must be a folder; {str(path)!r} is a file")
    folder = path.parent if suffixes is not None else path
    existing = folder.absolute()
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise ValueError(f"{flag} {str(path)!r} cannot be created: {str(existing)!r} is a file")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise ValueError(
            f"{flag} {str(path)!r} cannot be written: no permission in {str(existing)!r}"
        )
    if suffixes is not None and path.exists() and not os.access(path, os.W_OK):
        raise ValueError(f"{flag} {str(path)!r} cannot be written: the file is read-only")


def _check_plot(flag: str, path: Path | None) -> None:
    if path is not None:
        _check_writable(flag, path, sorted(_plot_formats()))


def _wave(args: argparse.Namespace) -> tuple[Any, str]:
    from .physics.waves import IrregularWave, RegularWave

    if args.wave == "regular":
        return RegularWave(amplitude=args.height / 2, omega=args.omega), (
            f"regular wave H = {args.height:g} m, omega = {args.omega:g} rad/s"
        )
    wave = IrregularWave(
        Hs=args.hs, Tp=args.tp, spectrum=args.spectrum, gamma=args.gamma, seed=args.seed
    )
    return wave, f"{args.spectrum} sea Hs = {args.hs:g} m, Tp = {args.tp:.3g} s, seed {args.seed}"


def _check_wave_fits(wave: Any, config: Any) -> None:
    """The wave must exist in the buoy's water depth and lie inside its hydrodynamic data."""
    from .envs.sea_states import SeaState
    from .physics.waves import IrregularWave

    wave.check_depth(config.buoy.water_depth)
    if isinstance(wave, IrregularWave):
        SeaState(wave.Hs, wave.Tp, wave.spectrum, wave.gamma).check_frequency_range(config.hydro)
    else:
        config.hydro.excitation_at(np.array([wave.omega]))  # names omega and the range


def _check_averaging(
    duration: float, first: float, record_dt: float, what: str, hint: str = ""
) -> None:
    """``duration`` must leave one record interval after the averaging start ``first``."""
    last = math.floor(duration / record_dt + 1e-9) * record_dt
    if first + record_dt > last + 1e-9:
        raise ValueError(
            f"--duration = {duration:g} s is too short: {what} and needs one {record_dt:g} s "
            f"record after that; give --duration >= {first + record_dt:g} s{hint}"
        )


def _load(args: argparse.Namespace, resistance: float):
    from .physics.circuit import ACResistiveLoad, dc_load

    if args.load == "ac":
        return ACResistiveLoad(R=resistance, connection=args.connection)
    return dc_load(args.load, resistance, args.capacitance, args.source_voltage)


def _distinct(flag: str, values: Sequence[float]) -> None:
    if len(set(values)) != len(values):
        raise ValueError(
            f"{flag} values must be distinct; got {' '.join(f'{v:g}' for v in values)}"
        )


def _optimize(args: argparse.Namespace) -> int:
    from .optimize import optimize_load, plot_history
    from .physics.checks import steps_per_interval
    from .physics.config import WECConfig

    _check_sea_state_flags(args)
    _check_load_flags(args)
    _refuse_ignored(args, ("seed",), "optimize averages over the seeds of --seeds")
    if args.wave == "regular":
        _refuse_ignored(args, ("seeds",), "a regular wave has no random phases")
    _distinct("--seeds", args.seeds)
    if not args.r_min < args.r_max:
        raise ValueError(f"--r-max must be > --r-min = {args.r_min:g} ohm; got {args.r_max:g} ohm")
    _check_plot("--plot", args.plot)
    wave, label = _wave(args)
    config = WECConfig.paper().with_load(_load(args, resistance=1.0))
    _check_wave_fits(wave, config)
    steps_per_interval("duration", args.duration, "dt", OPTIMIZE_DT)
    first = max(args.duration / 5.0, 4.0 * wave.peak_period)  # optimize_load's t_start
    _check_averaging(args.duration, first, 0.1,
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


def _sweep(args: argparse.Namespace) -> int:
    from .envs.sea_states import SeaState
    from .optimize import plot_sweep, sweep_sea_states
    from .physics.checks import steps_per_interval
    from .physics.config import WECConfig

    _check_load_flags(args)
    _distinct("--hs", args.hs)
    _distinct("--tp", args.tp)
    _distinct("--seeds", args.seeds)
    if args.ray is not None:
        from .distributed import check_address, require_ray

        check_address(args.ray)
        require_ray()
    _check_writable("--output", args.output, [".nc"])
    _check_writable("--output", Path(f"{args.output}.jsonl"), [".jsonl"])
    plot = args.plot or args.output.with_suffix(".png")
    _check_plot("--plot", plot)
    config = WECConfig.paper().with_load(_load(args, resistance=1.0))
    for hs in args.hs:  # every sea state of the grid, before any is run
        for tp in args.tp:
            sea = SeaState(hs, tp, args.spectrum)
            sea.check_frequency_range(config.hydro)
            sea.check_depth(config.buoy.water_depth)
    steps_per_interval("duration", args.duration, "dt", OPTIMIZE_DT)
    longest = max(args.tp)
    first = max(args.duration / 5.0, 4.0 * longest)
    _check_averaging(args.duration, first, 0.1,
                     f"the power is averaged from max(duration / 5, 4 peak periods = "
                     f"{4.0 * longest:g} s at Tp = {longest:g} s)")  # fmt: skip
    args.output.parent.mkdir(parents=True, exist_ok=True)
    ds = sweep_sea_states(config, args.hs, args.tp, args.spectrum, args.seeds, args.duration,
                          tol=args.tol, output=args.output, workers=args.workers,
                          progress=not args.no_progress,
                          backend="pool" if args.ray is None else "ray",
                          ray_address=args.ray)  # fmt: skip
    plot.parent.mkdir(parents=True, exist_ok=True)
    plot_sweep(ds, plot)
    print(
        f"sweep of {ds.sizes['Hs'] * ds.sizes['Tp']} sea states written to {args.output}; heat map {plot}"
    )
    return 0


def _simulate(args: argparse.Namespace) -> int:
    from .physics.checks import require_time_step, steps_per_interval
    from .physics.config import LinearDamperPTO, WECConfig
    from .physics.simulator import simulate

    _check_sea_state_flags(args)
    electrical = ("load", "resistance", "capacitance", "source_voltage", "connection")
    if args.pto == "damper":
        _refuse_ignored(args, electrical, "--pto damper has no electrical load")
    else:
        _refuse_ignored(args, ("damping",), "it sets the linear damper (add --pto damper)")
        _check_load_flags(args)
    if args.output is not None:
        _check_writable("--output", args.output, [".nc", ".csv"])
    _check_plot("--plot", args.plot)
    wave, label = _wave(args)
    config = WECConfig.paper()
    if args.pto == "damper":
        config = config.with_pto(LinearDamperPTO(c=args.damping))
        pto_label = f"linear damper c = {args.damping:g} N s/m"
    else:
        load = _load(args, args.resistance)
        config = config.with_load(load)
        pto_label = f"generator with {load}"
    _check_wave_fits(wave, config)
    require_time_step("dt", args.dt)
    steps_per_interval("record_dt", args.record_dt, "dt", args.dt)
    steps_per_interval("duration", args.duration, "record_dt", args.record_dt)
    ramp = 2.0 * wave.peak_period  # the simulator's default ramp
    if args.t_start is None:
        t_start = max(args.duration / 3, ramp)
        _check_averaging(args.duration, t_start, args.record_dt,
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
        from .plotting import plot_time_series

        args.plot.parent.mkdir(parents=True, exist_ok=True)
        plot_time_series(result, args.plot, title=label)
        print(f"plot written to {args.plot}")
    return 0


def _bem(args: argparse.Namespace) -> int:
    from .physics.bem import INSTALL_HINT, compute_cylinder_hydrodynamics
    from .physics.hydro import write_hydro_netcdf

    if args.omega_max < args.omega_min:
        raise ValueError(
            f"omega_max must be >= omega_min = {args.omega_min:g} rad/s; got {args.omega_max:g}"
        )
    span = (args.omega_max - args.omega_min) / args.omega_step
    if abs(span - round(span)) > 1e-6:
        raise ValueError(
            f"--omega-max - --omega-min = {args.omega_max - args.omega_min:g} rad/s must be a "
            f"whole multiple of --omega-step = {args.omega_step:g} rad/s (the grid is not "
            "rounded)"
        )
    _check_writable("--output", args.output, [".nc"])
    n = round(span) + 1
    omega = np.round(args.omega_min + args.omega_step * np.arange(n), 10)
    try:
        ds = compute_cylinder_hydrodynamics(
            diameter=args.diameter,
            draft=args.draft,
            water_depth=args.depth,
            omega=omega,
            rho=args.rho,
            g=args.g,
            resolution=args.resolution,
            progress=not args.no_progress,
            convergence=(args.resolution == "fine" and not args.no_convergence),
        )
    except ImportError as error:
        hint = "" if INSTALL_HINT in str(error) else f"; {INSTALL_HINT}"
        print(f"wec-gym: error: {error}{hint}", file=sys.stderr)
        return 2
    args.output.parent.mkdir(parents=True, exist_ok=True)
    write_hydro_netcdf(ds, args.output)
    print(f"wrote {args.output}: {ds.sizes['omega']} frequencies, "
          f"A_inf = {float(ds['added_mass_inf']):.1f} kg")  # fmt: skip
    print(ds.attrs["haskind_check"])
    print(ds.attrs["mesh_convergence"])
    return 0


def _reproduce(args: argparse.Namespace) -> int:
    from .physics.checks import steps_per_interval
    from .reproduction import reproduce_seed_study

    _check_writable("--output-dir", args.output_dir)
    # the page's runs record every 0.01 s (regular) and 0.005 s (irregular) and average
    # the irregular run after its first 100 s
    steps_per_interval("--duration", args.duration, "its record interval", 0.01)
    steps_per_interval("--irregular-duration", args.irregular_duration,
                       "its record interval", 0.005)  # fmt: skip
    if not args.irregular_duration > 100.0 + 0.005:
        raise ValueError(
            "--irregular-duration must be > 100 s (the power is averaged after the first "
            f"100 s); got {args.irregular_duration:g} s"
        )
    page = reproduce_seed_study(
        args.output_dir, args.duration, args.irregular_duration, not args.no_progress
    )
    print(f"seed-study reproduction written to {page}")
    return 0


def _train(args: argparse.Namespace) -> int:
    """``wec-gym train``: an SB3 load controller (see :mod:`training.train`)."""
    from training.cli import run

    return run(args)


def _tune(args: argparse.Namespace) -> int:
    """``wec-gym tune``: a hyperparameter search with Ray Tune (see :mod:`training.tune`)."""
    from training.cli import run_tune

    return run_tune(args)


def _wave_by_wave_table(args: argparse.Namespace) -> int:
    """``wec-gym wave-by-wave-table``: the tuned law over a grid (see :mod:`agents.wave_by_wave`)."""
    from agents.wave_by_wave_table import run

    return run(args, shlex.join(["wec-gym", *sys.argv[1:]]))


def _benchmark(args: argparse.Namespace) -> int:
    """``wec-gym benchmark``: every controller on the same held-out waves."""
    from training.benchmark_cli import run

    return run(args)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``wec-gym`` console script.

    Bad options end the command before any computation with one line on stderr,
    ``wec-gym: error: ...``, and exit status 2 (argparse's own errors add the usage).
    """
    args = build_parser().parse_args(argv)
    commands = {
        "simulate": _simulate,
        "optimize": _optimize,
        "sweep": _sweep,
        "bem": _bem,
        "reproduce": _reproduce,
        "train": _train,
        "tune": _tune,
        "benchmark": _benchmark,
        "wave-by-wave-table": _wave_by_wave_table,
    }
    from .distributed import RayNotInstalledError

    try:
        return commands[args.command](args)
    except RayNotInstalledError as error:
        print(f"wec-gym: error: {error}", file=sys.stderr)
        return 2
    except ValueError as error:
        print(f"wec-gym: error: {error}", file=sys.stderr)
        return 2
    except OSError as error:
        print(f"wec-gym: error: {error}", file=sys.stderr)
        return 1
    except FloatingPointError as error:
        print(f"wec-gym: error: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        resume = " (run the same command again to resume)" if args.command == "sweep" else ""
        print(f"wec-gym: interrupted{resume}", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
