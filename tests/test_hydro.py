"""The shipped BEM data: physical consistency, the data class and the import layering."""

import ast
import pickle
from pathlib import Path

import numpy as np
import pytest

import wec_gym as wg
import wec_gym.physics
from wec_gym.physics.radiation import (
    default_radiation_state_space,
    fit_radiation_state_space,
    impulse_response,
    kramers_kronig_added_mass,
)
from wec_gym.physics.waves import group_velocity, wavenumber

PHYSICS = Path(wec_gym.physics.__file__).parent

#: The data layer of the physics core, lowest first: a module may import only those
#: before it (bem and radiation both build on hydro and do not import each other).
LAYERS = {"constants": 0, "waves": 1, "hydro": 2, "radiation": 3, "bem": 3}


def imported_physics_modules(module: str, folder: Path = PHYSICS) -> set[str]:
    """Every wec_gym.physics module of ``LAYERS`` that ``module`` imports in its source.

    Imports inside functions and ``if TYPE_CHECKING:`` blocks count as well.
    """
    tree = ast.parse((folder / f"{module}.py").read_text())
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level == 1:  # from .x import y / from . import x
                base = f"wec_gym.physics.{node.module}" if node.module else "wec_gym.physics"
            elif node.level == 0:
                base = node.module or ""
            else:  # from ..x: above the physics package
                base = "wec_gym"
            names = [base] + [f"{base}.{alias.name}" for alias in node.names]
        else:
            continue
        for name in names:
            if name.startswith("wec_gym.physics."):
                found.add(name.split(".")[2])
    return found & set(LAYERS) - {module}


@pytest.mark.parametrize("module", sorted(LAYERS))
def test_data_layer_imports_point_one_way(module):
    """constants <- waves <- hydro <- {radiation, bem}: no import, lazy or not, goes back up."""
    upward = {m for m in imported_physics_modules(module) if LAYERS[m] >= LAYERS[module]}
    assert not upward, f"{module}.py imports {sorted(upward)}"


def test_layer_check_sees_lazy_imports(tmp_path):
    """The check above finds imports hidden in functions (the old hydro -> bem, radiation)."""
    source = (
        "def f():\n    from .bem import compute_cylinder_hydrodynamics\n"
        "def g():\n    import wec_gym.physics.radiation\n"
    )
    (tmp_path / "hydro.py").write_text(source)
    assert imported_physics_modules("hydro", tmp_path) == {"bem", "radiation"}


def test_dispersion_relation():
    w = np.array([0.1, 0.8, 3.0])
    k = wavenumber(w, 20.0)
    np.testing.assert_allclose(9.81 * k * np.tanh(20.0 * k), w**2, rtol=1e-12)
    np.testing.assert_allclose(wavenumber(w, np.inf), w**2 / 9.81)
    assert wec_gym.physics.wavenumber is wavenumber


def test_the_default_radiation_fit_is_cached_and_pickled_with_the_data(hydro, monkeypatch):
    """The default fit is fit_radiation_state_space's, once per instance; a pickle carries it."""
    from wec_gym.physics import radiation

    ss = default_radiation_state_space(hydro)
    assert default_radiation_state_space(hydro) is ss
    fresh = fit_radiation_state_space(hydro)
    assert ss.order == fresh.order
    np.testing.assert_allclose(ss.transfer(hydro.omega), fresh.transfer(hydro.omega))
    for name in ("A", "B", "C"):  # the same fit, called explicitly: the same numbers
        np.testing.assert_array_equal(getattr(ss, name), getattr(fresh, name))
    copy = pickle.loads(pickle.dumps(hydro))
    monkeypatch.setattr(radiation, "fit_radiation_state_space", None)  # no second fit
    np.testing.assert_array_equal(default_radiation_state_space(copy).A, ss.A)
    assert copy.cached("radiation_state_space", None) is default_radiation_state_space(copy)


def test_cached_computes_once_per_key(hydro):
    data = wg.HydroData.from_xarray(hydro.to_xarray())
    calls = []
    first = data.cached("test", lambda h: calls.append(h) or len(calls))
    assert data.cached("test", lambda h: calls.append(h) or len(calls)) == first == 1
    assert calls == [data]
    assert not hasattr(data, "radiation_state_space")  # nothing installed by imports


def test_haskind_capture_width_bound(hydro):
    """|X|^2 / (8 B) = J lambda / (2 pi) per unit wave amplitude, within 2 % (finite depth).

    J = rho g c_g / 2 is the incident energy flux per metre of crest per m^2 of amplitude
    and lambda / (2 pi) = 1 / k the capture width of an axisymmetric heaving body.
    Checked up to 5 rad/s (wavelength 2.5 m, 0.6 buoy diameters), which holds every
    sea state's energy; above, where B is below 10 % of its peak and the waves are
    shorter than the mesh resolves well, the shipped data deviate by up to a few per
    cent (35 % at 7-8 rad/s, where B is 0.2-0.5 % of its peak).
    """
    rho, g, h = hydro.rho, hydro.g, hydro.water_depth
    w = hydro.omega
    k = wavenumber(w, h, g)
    bound = 0.5 * rho * g * group_velocity(w, h, g) / k
    b = hydro.radiation_damping
    significant = w <= 5.0
    ratio = (np.abs(hydro.excitation) ** 2 / (8 * b))[significant] / bound[significant]
    assert significant.sum() > 0.6 * w.size
    np.testing.assert_allclose(ratio, 1.0, atol=0.02)


def test_low_frequency_excitation_tends_to_hydrostatic_stiffness(hydro):
    """The buoy follows a very long wave: X(omega -> 0) -> +K_h (within 1 % at the lowest omega)."""
    x0 = hydro.excitation[0]
    assert x0.real == pytest.approx(hydro.hydrostatic_stiffness, rel=0.01)
    assert abs(x0.imag) < 0.01 * abs(x0)


def test_hydrostatics_match_geometry(hydro, paper_config):
    buoy = paper_config.buoy
    assert hydro.hydrostatic_stiffness == pytest.approx(buoy.hydrostatic_stiffness, rel=1e-6)
    assert hydro.displaced_mass == pytest.approx(buoy.displaced_mass, rel=1e-6)


def test_kramers_kronig_consistency(hydro):
    """A(omega) - A_inf from B(omega) through K(t) matches the BEM added mass.

    Within 2 % of max |A - A_inf| over 0.2-6 rad/s: the BEM grid stops at its highest
    frequency and K(t) is truncated at 60 s, which bounds the agreement.
    """
    w = hydro.omega[(hydro.omega >= 0.2) & (hydro.omega <= 6.0)]
    bem = hydro.added_mass_at(w) - hydro.added_mass_inf
    kk = kramers_kronig_added_mass(hydro, w)
    scale = np.max(np.abs(hydro.added_mass - hydro.added_mass_inf))
    assert np.max(np.abs(kk - bem)) < 0.02 * scale


def test_impulse_response_recovers_damping(hydro):
    """B(omega) = int K(t) cos(omega t) dt (the inverse transform), within 1 % of max B."""
    t = np.arange(0.0, 60.0, 0.01)
    k = impulse_response(hydro, t)
    w = hydro.omega[(hydro.omega >= 0.2) & (hydro.omega <= 6.0)]
    weights = np.full_like(t, 0.01)
    weights[[0, -1]] /= 2
    b = np.cos(np.outer(w, t)) @ (weights * k)
    assert np.max(np.abs(b - hydro.radiation_damping_at(w))) < 0.01 * hydro.radiation_damping.max()


def test_netcdf_round_trip(hydro, tmp_path):
    path = tmp_path / "hydro.nc"
    hydro.to_netcdf(path)
    back = wg.HydroData.from_netcdf(path)
    np.testing.assert_array_equal(back.excitation, hydro.excitation)
    np.testing.assert_array_equal(back.added_mass, hydro.added_mass)
    assert back.added_mass_inf == hydro.added_mass_inf
    ds = back.to_xarray()
    assert ds["radiation_damping"].attrs["units"] == "N s/m"
    assert ds["excitation"].attrs["units"] == "N/m"
    assert ds.attrs["water_depth"] == 20.0


def test_provenance_is_recorded(hydro):
    for key in ("capytaine_version", "mesh", "mesh_convergence", "time_convention"):
        assert key in hydro.attrs, key
    assert hydro.attrs["time_convention"] == "exp(+i omega t)"


def test_interpolation_outside_the_grid_is_an_error(hydro):
    with pytest.raises(ValueError, match="omega must lie in"):
        hydro.excitation_at([hydro.omega[-1] * 1.5])


def test_invalid_data_is_rejected(hydro):
    with pytest.raises(ValueError, match="radiation_damping"):
        wg.HydroData(
            omega=hydro.omega,
            added_mass=hydro.added_mass,
            radiation_damping=-hydro.radiation_damping,
            excitation=hydro.excitation,
            added_mass_inf=hydro.added_mass_inf,
            hydrostatic_stiffness=hydro.hydrostatic_stiffness,
            displaced_mass=hydro.displaced_mass,
        )
    with pytest.raises(ValueError, match="added_mass_inf"):
        wg.HydroData(
            omega=hydro.omega,
            added_mass=hydro.added_mass,
            radiation_damping=hydro.radiation_damping,
            excitation=hydro.excitation,
            added_mass_inf=np.nan,
            hydrostatic_stiffness=hydro.hydrostatic_stiffness,
            displaced_mass=hydro.displaced_mass,
        )
