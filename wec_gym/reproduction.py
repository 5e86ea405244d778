"""Reproduction of the seed study's results, written as a Markdown page with figures.

``wec-gym reproduce`` runs the cases of Wang et al. (Energy): Table 1 (regular wave,
H = 0.8 m, omega = 0.8 rad/s, Loads A, B and C) and the irregular case
(Pierson-Moskowitz, Hs = 0.8 m, omega_p = 0.8 rad/s, Load A with 3 ohm), and sets them
beside the frequency-domain power bounds of the same buoy, so that a difference from the
seed's numbers is explained by physics rather than tuned away.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from tqdm.auto import tqdm

from .physics.circuit import ResistiveLoad, dc_load
from .physics.config import WECConfig
from .physics.constants import DEFAULT_RESISTANCE_RANGE
from .physics.frequency_domain import regular_wave_bounds
from .physics.simulator import simulate
from .physics.waves import IrregularWave, RegularWave

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["SEED_TABLE_1", "reproduce_seed_study"]

#: Seed study, Table 1: (load type, R [ohm], C [F], E [V], time-averaged load power [W]).
SEED_TABLE_1 = (
    ("A", 2.0, None, None, 6.1e3),
    ("A", 10.0, None, None, 3.8e3),
    ("A", 20.0, None, None, 2.4e3),
    ("B", 2.0, 0.06, None, 6.2e3),
    ("B", 10.0, 0.06, None, 3.9e3),
    ("B", 20.0, 0.06, None, 2.6e3),
    ("C", 2.0, 0.06, 100.0, 5.4e3),
    ("C", 2.0, 0.06, 200.0, 2.9e3),
    ("C", 10.0, 0.06, 100.0, 2.7e3),
    ("C", 10.0, 0.06, 200.0, 1.5e3),
)
#: Seed study, irregular case: mechanical and load power [W], peak-to-mean load power [-].
SEED_IRREGULAR = {"mechanical": 11e3, "load": 6.1e3, "peak_to_mean": 6.0}


@dataclass(frozen=True)
class _Row:
    load: str
    R: float
    C: float | None
    E: float | None
    seed_power: float
    load_power: float
    mechanical_power: float
    load_power_double_amplitude: float


def _figure(width: float, height: float) -> Figure:
    """A figure of its own (Agg renderer on saving); the user's backend is left alone."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def reproduce_seed_study(
    output_dir: str | Path = "docs",
    duration: float = 300.0,
    irregular_duration: float = 1200.0,
    progress: bool = True,
) -> Path:
    """Run the seed study's cases and write ``seed_reproduction.md`` with PNG figures.

    Parameters
    ----------
    output_dir : str or Path
        Folder of the page; figures go to ``output_dir/figures``.
    duration : float
        Length of each regular-wave run [s]; power is averaged over its last two thirds.
    irregular_duration : float
        Length of the irregular-wave run [s]; averaged after the first 100 s.
    progress : bool
        Show a progress bar over the runs.

    Returns
    -------
    Path
        The written Markdown file.
    """
    out = Path(output_dir)
    figures = out / "figures"
    figures.mkdir(parents=True, exist_ok=True)
    paper = WECConfig.paper()
    hydro, buoy = paper.hydro, paper.buoy
    wave = RegularWave(amplitude=0.4, omega=0.8)
    wave_double = RegularWave(amplitude=0.8, omega=0.8)  # if "height 0.8 m" were the amplitude
    t_avg = duration / 3

    rows: list[_Row] = []
    sweep_r = np.geomspace(*DEFAULT_RESISTANCE_RANGE, 15)
    sweep_power = []
    n_runs = len(SEED_TABLE_1) + len(sweep_r) + 1
    with tqdm(total=n_runs, disable=not progress, desc="seed cases", unit="run") as bar:
        for kind, R, C, E, seed_power in SEED_TABLE_1:
            config = paper.with_load(dc_load(kind, R, C, E))
            res = simulate(config, wave, duration, record_dt=0.01)
            if (kind, R) == ("A", 2.0):  # equivalent linear damping of the generator chain
                speed = res.velocity[res.time >= t_avg]
                c_equivalent = res.mean_power("mechanical", t_avg) / float(np.mean(speed**2))
            double = simulate(config, wave_double, duration, record_dt=0.01)
            rows.append(
                _Row(
                    kind, R, C, E, seed_power, res.mean_power("load", t_avg),
                    res.mean_power("mechanical", t_avg), double.mean_power("load", t_avg),
                )
            )  # fmt: skip
            bar.update()
        for R in sweep_r:
            res = simulate(paper.with_load(ResistiveLoad(R=R)), wave, duration, record_dt=0.01)
            sweep_power.append(
                (res.mean_power("load", t_avg), res.mean_power("mechanical", t_avg))
            )
            bar.update()
        sea = IrregularWave(Hs=0.8, Tp=2 * np.pi / 0.8, spectrum="pierson-moskowitz", seed=1)
        irr = simulate(
            paper.with_load(ResistiveLoad(R=3.0)), sea, irregular_duration, record_dt=0.005
        )
        bar.update()

    # frequency-domain bounds of this buoy in the regular wave
    m, k_h, a = buoy.moving_mass, buoy.hydrostatic_stiffness, wave.amplitude
    bounds = regular_wave_bounds(hydro, wave.omega, a, m, k_h)
    c_opt, passive_bound = bounds.optimal_damping, bounds.passive_damper
    absolute_bound = bounds.complex_conjugate
    natural = float(np.sqrt(k_h / (m + hydro.added_mass_at(2.0))))
    amplitude_for_seed = a * np.sqrt(6.1e3 / passive_bound)
    ratio_double = np.array([r.load_power_double_amplitude / r.seed_power for r in rows])
    resonant_mass = k_h / wave.omega**2 - float(hydro.added_mass_at(wave.omega))

    # irregular-wave statistics
    t0 = 100.0
    keep = irr.time >= t0
    p_load = irr.mean_power("load", t0)
    p_mech = irr.mean_power("mechanical", t0)
    peak_to_mean = float(np.max(irr.load_power[keep]) / p_load)
    window = (irr.time >= t0) & (irr.time <= t0 + 200.0)
    peak_to_mean_window = float(np.max(irr.load_power[window]) / p_load)

    # ---- figures
    fig = _figure(8, 4)
    ax = fig.subplots()
    labels = [f"{r.load} R={r.R:g}" + (f" E={r.E:g}" if r.E else "") for r in rows]
    pos = np.arange(len(rows))
    ax.bar(pos - 0.2, [r.seed_power / 1e3 for r in rows], 0.4, label="seed study")
    ax.bar(pos + 0.2, [r.load_power / 1e3 for r in rows], 0.4, label="wec-gym")
    ax.axhline(
        passive_bound / 1e3,
        color="k",
        ls="--",
        lw=1,
        label="passive linear damper bound (mechanical)",
    )
    ax.set_xticks(pos, labels, rotation=45, ha="right")
    ax.set_ylabel("mean load power [kW]")
    ax.set_title("Regular wave H = 0.8 m, ω = 0.8 rad/s (seed Table 1)")
    ax.legend()
    fig.savefig(figures / "seed_table1.png", dpi=110)

    fig = _figure(7, 4)
    ax = fig.subplots()
    ax.semilogx(sweep_r, [p[0] / 1e3 for p in sweep_power], "o-", label="wec-gym load power")
    ax.semilogx(
        sweep_r, [p[1] / 1e3 for p in sweep_power], "s--", label="wec-gym mechanical power"
    )
    seed_a = [r for r in rows if r.load == "A"]
    ax.semilogx(
        [r.R for r in seed_a],
        [r.seed_power / 1e3 for r in seed_a],
        "k^",
        ms=9,
        label="seed study, Load A",
    )
    ax.axhline(passive_bound / 1e3, color="k", ls=":", label="passive linear damper bound")
    ax.set_xlabel("load resistance R [Ω]")
    ax.set_ylabel("mean power [kW]")
    ax.set_title("Load A in the regular wave")
    ax.legend()
    fig.savefig(figures / "seed_load_sweep.png", dpi=110)

    fig = _figure(9, 5)
    axes = fig.subplots(2, 1, sharex=True)
    axes[0].plot(irr.time[window], irr.eta[window], lw=0.7)
    axes[0].set_ylabel("elevation η [m]")
    axes[1].plot(irr.time[window], irr.velocity[window], lw=0.7, color="tab:orange")
    axes[1].set_ylabel("velocity ż [m/s]")
    axes[1].set_xlabel("time [s]")
    fig.suptitle("Irregular wave: PM, Hs = 0.8 m, ωp = 0.8 rad/s, Load A 3 Ω")
    fig.savefig(figures / "seed_irregular_motion.png", dpi=110)

    fig = _figure(9, 5.5)
    axes = fig.subplots(2, 1)
    axes[0].plot(irr.time[window], irr.load_power[window] / 1e3, lw=0.6)
    axes[0].axhline(p_load / 1e3, color="k", ls="--", label=f"mean {p_load / 1e3:.2f} kW")
    axes[0].set_ylabel("load power [kW]")
    axes[0].set_xlabel("time [s]")
    axes[0].legend(loc="upper right")
    ten = (irr.time >= t0) & (irr.time <= t0 + 10.0)
    for k, name in enumerate("abc"):
        axes[1].plot(irr.time[ten], irr.phase_emf[ten, k], lw=0.8, label=f"phase {name}")
    axes[1].set_ylabel("no-load voltage [V]")
    axes[1].set_xlabel("time [s]")
    axes[1].legend(loc="upper right")
    fig.savefig(figures / "seed_irregular_power.png", dpi=110)

    # ---- page
    lines = [
        "# Reproduction of the seed study",
        "",
        "Written by `wec-gym reproduce` (do not edit by hand). The cases of Wang et al.,",
        '"Improving electric power generation of a standalone wave energy converter via',
        'optimal electric load control" (Energy), run with the stated parameters and the',
        "package's documented assumptions (Capytaine hydrodynamics, stator 2.0 m and",
        "translator 1.0 m, diodes 0.7 V and 5 mΩ, moving mass = displaced mass",
        f"{m:,.0f} kg). Nothing was tuned to match the seed's numbers.",
        "",
        f"Regular runs last {duration:g} s (averaged over the last two thirds); the irregular",
        f"run lasts {irregular_duration:g} s (averaged after {t0:g} s), time step 1 ms.",
        "",
        "## Table 1: regular wave, H = 0.8 m, ω = 0.8 rad/s",
        "",
        "| load | R [Ω] | C [mF] | E [V] | seed power [kW] | wec-gym load power [kW] | wec-gym mechanical power [kW] | wec-gym load power, amplitude 0.8 m [kW] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        c = f"{r.C * 1e3:g}" if r.C else "–"
        e = f"{r.E:g}" if r.E else "–"
        lines.append(
            f"| {r.load} | {r.R:g} | {c} | {e} | {r.seed_power / 1e3:.1f} | "
            f"{r.load_power / 1e3:.2f} | {r.mechanical_power / 1e3:.2f} | "
            f"{r.load_power_double_amplitude / 1e3:.2f} |"
        )
    best = int(np.argmax([p[0] for p in sweep_power]))
    lines += [
        "",
        "![Table 1](figures/seed_table1.png)",
        "",
        "![Load A sweep](figures/seed_load_sweep.png)",
        "",
        "What agrees: the ordering. Load power falls with R from 2 to 20 Ω, the capacitor",
        "of Load B changes little, and the source of Load C cuts the power, more so at",
        "200 V, since the bridge conducts only while the line-to-line EMF exceeds E.",
        f"Over R = {sweep_r[0]:g}-{sweep_r[-1]:g} Ω our best Load A gives {sweep_power[best][0] / 1e3:.2f} kW at",
        f"R ≈ {sweep_r[best]:.2g} Ω.",
        "",
        "What differs: the level. The seed's powers are several times ours, and the",
        "hydrodynamics of this buoy say why:",
        "",
        f"- The best a passive linear damper can absorb from this wave is {passive_bound / 1e3:.2f} kW",
        f"  (damping c_opt = |Z_i| = {c_opt:,.0f} N s/m, frequency-domain solution of the",
        "  same BEM data). The generator behind a diode bridge and a resistor is a passive",
        "  PTO, so its mechanical power stays below that, and its load power lower still.",
        f"  The seed's 6.1 kW of load power with Load A at 2 Ω is {6.1e3 / passive_bound:.1f}",
        "  times this bound.",
        f"- Even ideal reactive control could take only |X a|^2 / (8 B) = {absolute_bound / 1e3:.1f} kW,",
        "  which needs a PTO that returns power to the buoy: no diode bridge does that.",
        f"- The buoy is stiff and light: its heave natural frequency is about {natural:.2f} rad/s,",
        "  far above 0.8 rad/s, so it rides the wave and the relative motion a damper can",
        "  use is small. Resonance at 0.8 rad/s would need a moving mass of",
        f"  {resonant_mass:,.0f} kg, not the {m:,.0f} kg a freely floating 4 m x 0.5 m cylinder has.",
        "- The generator chain with Load A at 2 Ω loads the buoy like a damper of about",
        f"  {c_equivalent:,.0f} N s/m (mechanical power / mean squared speed), "
        f"{c_equivalent / c_opt:.2f} of c_opt: with the stated N_c = 10 and",
        "  psi_pm = 0.4 Wb the electromagnetic force is too weak to reach even the passive",
        f"  bound; a flux linkage {np.sqrt(c_opt / c_equivalent):.1f} times larger (more coils in series per",
        "  phase, as full-scale linear generators have) would be needed to load it optimally.",
        "",
        "Which stated or assumed value would explain the gap: the wave amplitude. For the",
        f"passive bound alone to reach 6.1 kW the amplitude must be at least {amplitude_for_seed:.2f} m.",
        "The seed's text says amplitude 0.4 m, its Table 1 caption height 0.8 m; had 0.8 m",
        "been used as the *amplitude*, our load powers (last column) come to",
        f"{ratio_double.min():.2f}-{ratio_double.max():.2f} times the seed's. An unstated moving mass",
        "(translator, ballast) that brings the buoy towards resonance would also raise the",
        "power, and so would a stronger generator coupling (above). None of these is given,",
        "so none is assumed in the package's defaults.",
        "",
        "## Irregular wave: Pierson-Moskowitz, Hs = 0.8 m, ωp = 0.8 rad/s, Load A with 3 Ω",
        "",
        "| quantity | seed | wec-gym |",
        "|---|---|---|",
        f"| mean mechanical power [kW] | {SEED_IRREGULAR['mechanical'] / 1e3:.1f} | {p_mech / 1e3:.2f} |",
        f"| mean load power [kW] | {SEED_IRREGULAR['load'] / 1e3:.1f} | {p_load / 1e3:.2f} |",
        f"| load / mechanical [-] | {SEED_IRREGULAR['load'] / SEED_IRREGULAR['mechanical']:.2f} | {p_load / p_mech:.2f} |",
        f"| peak-to-mean load power, 200 s shown [-] | about {SEED_IRREGULAR['peak_to_mean']:.0f} | {peak_to_mean_window:.1f} |",
        f"| peak-to-mean load power, whole record [-] | – | {peak_to_mean:.1f} |",
        "",
        "![Irregular motion](figures/seed_irregular_motion.png)",
        "",
        "![Irregular power](figures/seed_irregular_power.png)",
        "",
        "The three-phase no-load voltage varies in amplitude and frequency with the buoy",
        "speed, as in the seed's Fig. 10(b). The absolute powers are far below the seed's",
        "for the reasons above; the share of mechanical power that reaches the load and the",
        "peakiness of the load power are properties of the electrical chain and compare",
        "directly.",
        "",
    ]
    page = out / "seed_reproduction.md"
    page.write_text("\n".join(lines))
    return page
