"""The ``wec-gym`` command line.

``wec-gym simulate`` runs the heave model in a regular or irregular wave, prints a
power summary and writes the time series (netCDF or CSV) and a plot; ``optimize`` and
``sweep`` search the best constant load; ``reproduce`` writes the seed-study page;
``bem`` computes the hydrodynamic dataset of a cylinder with Capytaine (the ``bem``
extra, imported only when the command runs).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

__all__ = ["main"]


def _positive(text: str) -> float:
    value = float(text)
    if not (np.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0; got {text}")
    return value


def _non_negative(text: str) -> float:
    value = float(text)
    if not (np.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0; got {text}")
    return value


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``wec-gym`` and its subcommands."""
    from .physics.constants import DEFAULT_RESISTANCE_RANGE
    from .physics.waves import SPECTRA

    parser = argparse.ArgumentParser(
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
                     help="start of the averaging window [s] (default: a third of the run)")  # fmt: skip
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
    opt.add_argument("--seeds", type=int, nargs="+", default=[1], help="wave seeds averaged over")
    opt.add_argument("--r-min", type=_positive, default=DEFAULT_RESISTANCE_RANGE[0],
                     help="lowest resistance [ohm]")  # fmt: skip
    opt.add_argument("--r-max", type=_positive, default=DEFAULT_RESISTANCE_RANGE[1],
                     help="highest resistance [ohm]")  # fmt: skip
    opt.add_argument("--tol", type=_positive, default=0.01, help="relative tolerance on R [-]")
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
    swp.add_argument("--seeds", type=int, nargs="+", default=[0], help="wave seeds per sea state")
    swp.add_argument(
        "--duration", type=_positive, default=600.0, help="simulated time per evaluation [s]"
    )
    swp.add_argument("--tol", type=_positive, default=0.02, help="relative tolerance on R [-]")
    swp.add_argument(
        "--workers", type=int, default=None, help="worker processes (default: all cores)"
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
    bem.add_argument("--diameter", type=float, default=4.0, help="diameter [m]")
    bem.add_argument("--draft", type=float, default=0.5, help="draft [m]")
    bem.add_argument("--depth", type=float, default=20.0,
                     help="water depth [m] ('inf' for deep water)")  # fmt: skip
    bem.add_argument("--rho", type=float, default=RHO, help="water density [kg/m^3]")
    bem.add_argument("--g", type=float, default=G, help="gravity [m/s^2]")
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
    wave.add_argument("--seed", type=int, default=1, help="seed of the wave phases")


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


def _wave(args: argparse.Namespace):
    from .physics.waves import IrregularWave, RegularWave

    if args.wave == "regular":
        return RegularWave(amplitude=args.height / 2, omega=args.omega), (
            f"regular wave H = {args.height:g} m, omega = {args.omega:g} rad/s"
        )
    wave = IrregularWave(
        Hs=args.hs, Tp=args.tp, spectrum=args.spectrum, gamma=args.gamma, seed=args.seed
    )
    return wave, f"{args.spectrum} sea Hs = {args.hs:g} m, Tp = {args.tp:.3g} s, seed {args.seed}"


def _load(args: argparse.Namespace, resistance: float):
    from .physics.circuit import ACResistiveLoad, dc_load

    if args.load == "ac":
        return ACResistiveLoad(R=resistance, connection=args.connection)
    return dc_load(args.load, resistance, args.capacitance, args.source_voltage)


def _optimize(args: argparse.Namespace) -> int:
    from .optimize import optimize_load, plot_history
    from .physics.config import WECConfig

    wave, label = _wave(args)
    config = WECConfig.paper().with_load(_load(args, resistance=1.0))
    started = time.perf_counter()
    opt = optimize_load(config, wave, args.duration, bounds=(args.r_min, args.r_max), tol=args.tol,
                        seeds=args.seeds)  # fmt: skip
    elapsed = time.perf_counter() - started
    print(f"{label}; load {args.load}")
    print(f"optimal resistance R = {opt.R:.4g} ohm: mean load power {opt.power / 1e3:.3f} kW, "
          f"mechanical {opt.mechanical_power / 1e3:.3f} kW")  # fmt: skip
    print(f"{opt.n_simulations} simulations of {args.duration:g} s in {elapsed:.1f} s"
          + ("" if opt.unimodal else "; WARNING: the power curve has more than one maximum"))  # fmt: skip
    if args.plot is not None:
        plot_history(opt, args.plot, title=f"{label}: R_opt = {opt.R:.3g} ohm")
        print(f"history figure written to {args.plot}")
    return 0


def _sweep(args: argparse.Namespace) -> int:
    from .optimize import plot_sweep, sweep_sea_states
    from .physics.config import WECConfig

    config = WECConfig.paper().with_load(_load(args, resistance=1.0))
    args.output.parent.mkdir(parents=True, exist_ok=True)
    ds = sweep_sea_states(config, args.hs, args.tp, args.spectrum, args.seeds, args.duration,
                          tol=args.tol, output=args.output, workers=args.workers,
                          progress=not args.no_progress)  # fmt: skip
    plot = args.plot or args.output.with_suffix(".png")
    plot_sweep(ds, plot)
    print(
        f"sweep of {ds.sizes['Hs'] * ds.sizes['Tp']} sea states written to {args.output}; heat map {plot}"
    )
    return 0


def _simulate(args: argparse.Namespace) -> int:
    from .physics.config import LinearDamperPTO, WECConfig
    from .physics.simulator import simulate

    wave, label = _wave(args)
    config = WECConfig.paper()
    if args.pto == "damper":
        config = config.with_pto(LinearDamperPTO(c=args.damping))
        pto_label = f"linear damper c = {args.damping:g} N s/m"
    else:
        load = _load(args, args.resistance)
        config = config.with_load(load)
        pto_label = f"generator with {load}"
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
    t_start = args.duration / 3 if args.t_start is None else args.t_start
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
        print(f"time series written to {result.save(args.output)}")
    if args.plot is not None:
        from .plotting import plot_time_series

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
    n = round((args.omega_max - args.omega_min) / args.omega_step) + 1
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


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``wec-gym`` console script."""
    args = build_parser().parse_args(argv)
    try:
        if args.command == "simulate":
            return _simulate(args)
        if args.command == "optimize":
            return _optimize(args)
        if args.command == "sweep":
            return _sweep(args)
        if args.command == "bem":
            return _bem(args)
        if args.command == "reproduce":
            from .reproduction import reproduce_seed_study

            page = reproduce_seed_study(
                args.output_dir, args.duration, args.irregular_duration, not args.no_progress
            )
            print(f"seed-study reproduction written to {page}")
            return 0
    except ValueError as error:
        print(f"wec-gym: error: {error}", file=sys.stderr)
        return 2
    return 1  # pragma: no cover - argparse rejects unknown commands


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
