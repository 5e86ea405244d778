"""Tests of the Capytaine BEM computation and of the shipped hydrodynamic dataset.

The reference solution used for the shipped dataset is a semi-analytical eigenfunction
expansion of the heave radiation problem of a truncated vertical cylinder in finite depth
(matching of the region under the body, r < a, with the exterior region, r > a). It is
independent of the BEM: different method, no mesh.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import special
from scipy.optimize import brentq

pytest.importorskip("capytaine")

from wec_gym.physics import bem
from wec_gym.physics.hydro import HydroData, read_hydro_netcdf, write_hydro_netcdf
from wec_gym.physics.waves import group_velocity, wavenumber

pytestmark = pytest.mark.slow

DATA_DIR = Path(__file__).resolve().parents[1] / "wec_gym" / "data"
DATASET = DATA_DIR / "cylinder_d4m_draft0.5m_depth20m.nc"
RHO, G = 1025.0, 9.81
DIAMETER, DRAFT, DEPTH = 4.0, 0.5, 20.0
K_H = RHO * G * math.pi * DIAMETER**2 / 4.0

# Frequencies of the quick coarse-mesh computation [rad/s] (all on the shipped grid).
QUICK_OMEGA = np.array([0.05, 0.8, 2.0])


@pytest.fixture(scope="module")
def shipped():
    return read_hydro_netcdf(DATASET)


@pytest.fixture(scope="module")
def coarse():
    """Coarse mesh (1,000 hull panels), three frequencies: a few seconds on one core."""
    return bem.compute_cylinder_hydrodynamics(
        omega=QUICK_OMEGA, resolution="coarse", progress=False
    )


# --------------------------------------------------------------------------------------
# Semi-analytical reference
# --------------------------------------------------------------------------------------


def _eigenfunction_heave(omega: float, a: float, d: float, h: float, n: int = 200):
    """Heave added mass [kg] and damping [N s/m] of a truncated cylinder (radius a, draft d).

    Unit heave velocity, time factor exp(-i omega t). Region 1 (r < a, -h < z < -d):
    particular solution ((z+h)^2 - r^2/2) / (2 (h-d)) plus sum C_n I0(l_n r) cos(l_n (z+h)),
    l_n = n pi / (h-d). Region 2 (r > a): outgoing H0(k r) cosh(k (z+h)) plus evanescent
    K0(k_m r) cos(k_m (z+h)). Potential continuity is projected on the region-1 modes and
    radial velocity continuity (zero on the wall) on the region-2 modes.
    """
    nu = omega**2 / G
    length = h - d
    k0 = brentq(lambda k: k * np.tanh(k * h) - nu, 1e-12, nu + np.sqrt(nu / h) + 1.0)
    km = np.array(
        [
            brentq(
                lambda k: nu + k * np.tan(k * h),
                (m - 0.5) * np.pi / h + 1e-12,
                m * np.pi / h - 1e-12,
            )
            for m in range(1, n)
        ]
    )
    kz = np.concatenate([[-1j * k0], km.astype(complex)])  # cos(-i k s) = cosh(k s)
    kappa = np.concatenate(
        [
            [-k0 * special.hankel1(1, k0 * a) / special.hankel1(0, k0 * a)],
            -km * special.kve(1, km * a) / special.kve(0, km * a),
        ]
    )
    lam = np.arange(n) * np.pi / length
    mu = np.zeros(n)
    mu[1:] = lam[1:] * special.ive(1, lam[1:] * a) / special.ive(0, lam[1:] * a)
    norm2 = h / 2.0 * (1.0 + np.sin(2.0 * kz * h) / (2.0 * kz * h))
    p, q = kz[:, None], lam[None, :]
    coupling = 0.5 * (np.sin((p - q) * length) / (p - q) + np.sin((p + q) * length) / (p + q))
    norm1 = np.full(n, length / 2.0)
    norm1[0] = length
    s2 = np.empty(n)
    s2[0] = length**3 / 3.0
    s2[1:] = 2.0 * length * (-1.0) ** np.arange(1, n) / lam[1:] ** 2
    proj_p = (s2 - (a**2 / 2.0) * length * (np.arange(n) == 0)) / (2.0 * length)
    proj_z = np.sin(kz * length) / kz
    mat = np.zeros((2 * n, 2 * n), complex)
    rhs = np.zeros(2 * n, complex)
    mat[:n, :n] = np.diag(norm1)
    mat[:n, n:] = -coupling.T
    rhs[:n] = -proj_p
    mat[n:, n:] = np.diag(kappa * norm2)
    mat[n:, :n] = -coupling * mu[None, :]
    rhs[n:] = -a / (2.0 * length) * proj_z
    c = np.linalg.solve(mat, rhs)[:n]
    # integral of the potential over the bottom disk
    integral = math.pi / length * (length**2 * a**2 / 2.0 - a**4 / 8.0) + math.pi * a**2 * c[0]
    ratio = special.ive(1, lam[1:] * a) / (lam[1:] * special.ive(0, lam[1:] * a))
    integral += 2.0 * math.pi * a * np.sum(c[1:] * (-1.0) ** np.arange(1, n) * ratio)
    return RHO * integral.real, RHO * omega * integral.imag


def test_eigenfunction_reference_low_frequency_haskind():
    """Self-check of the reference: its Haskind excitation tends to K_h as omega -> 0."""
    w = 0.05
    _, b = _eigenfunction_heave(w, DIAMETER / 2.0, DRAFT, DEPTH)
    k = wavenumber(w, DEPTH, G)
    fe = np.sqrt(4.0 * RHO * G * group_velocity(w, DEPTH, G) * b / k)
    assert fe == pytest.approx(K_H, rel=2e-3)


# --------------------------------------------------------------------------------------
# Shipped dataset
# --------------------------------------------------------------------------------------


def test_shipped_dataset_layout(shipped):
    assert np.all(np.diff(shipped["omega"].values) > 0)
    assert shipped["omega"].values[0] == pytest.approx(0.05)
    assert shipped["omega"].values[-1] == pytest.approx(8.0)
    for name in ("added_mass", "radiation_damping"):
        assert shipped[name].dims == ("omega",)
        assert shipped[name].dtype == np.float64
    assert shipped["excitation"].dtype == np.complex128
    for name in ("added_mass_inf", "hydrostatic_stiffness", "displaced_mass"):
        assert shipped[name].dims == ()
    units = {
        "added_mass": "kg",
        "radiation_damping": "N s/m",
        "excitation": "N/m",
        "added_mass_inf": "kg",
        "hydrostatic_stiffness": "N/m",
        "displaced_mass": "kg",
    }
    for name, unit in units.items():
        assert shipped[name].attrs["units"] == unit
    attrs = shipped.attrs
    assert attrs["time_convention"] == "exp(+i omega t)"
    assert (attrs["rho"], attrs["g"], attrs["water_depth"]) == (RHO, G, DEPTH)
    assert (attrs["diameter"], attrs["draft"]) == (DIAMETER, DRAFT)
    for key in ("capytaine_version", "mesh", "created", "mesh_convergence"):
        assert isinstance(attrs[key], str) and attrs[key]
    assert DATASET.stat().st_size < 1_000_000


def test_shipped_dataset_physics(shipped):
    assert float(shipped["hydrostatic_stiffness"]) == pytest.approx(K_H, rel=1e-12)
    mass = RHO * math.pi * DIAMETER**2 / 4.0 * DRAFT
    assert float(shipped["displaced_mass"]) == pytest.approx(mass, rel=1e-12)
    assert np.all(shipped["radiation_damping"].values >= 0.0)
    # the buoy follows the surface in long waves: X -> K_h, with Im X ~ omega B > 0
    x0 = complex(shipped["excitation"].values[0])
    assert x0.real == pytest.approx(K_H, rel=5e-3)
    w0, b0 = float(shipped["omega"][0]), float(shipped["radiation_damping"][0])
    assert x0.imag == pytest.approx(w0 * b0, rel=0.05)
    # Haskind relation B = k |X|^2 / (4 rho g c_g), where the mesh resolves the waves well
    dev = bem.haskind_damping(shipped) / shipped["radiation_damping"] - 1.0
    assert float(np.max(np.abs(dev.sel(omega=slice(0.0, 4.0))))) < 0.01


@pytest.mark.parametrize("omega", [0.3, 0.8, 1.5, 3.0])
def test_shipped_dataset_matches_eigenfunction_solution(shipped, omega):
    """The fine mesh is within 0.3 % of the reference for omega <= 3 rad/s; allow 1 %."""
    a_ref, b_ref = _eigenfunction_heave(omega, DIAMETER / 2.0, DRAFT, DEPTH)
    row = shipped.sel(omega=omega, method="nearest")
    assert float(row["omega"]) == pytest.approx(omega)
    assert float(row["added_mass"]) == pytest.approx(a_ref, rel=0.01)
    assert float(row["radiation_damping"]) == pytest.approx(b_ref, rel=0.01)


# --------------------------------------------------------------------------------------
# BEM computation
# --------------------------------------------------------------------------------------


def test_coarse_computation_matches_shipped_dataset(coarse, shipped):
    """Coarse vs fine mesh.

    At omega <= 3 rad/s the coarse mesh differs from the fine one by at most 0.5 % (A),
    1.5 % (B) and 1 % (|X|) (the convergence table of the dataset); a 3 % tolerance
    leaves a margin for other platforms and Capytaine versions, and still catches a wrong
    unit, sign or time convention (the complex excitation is compared, not only |X|).
    """
    ref = shipped.interp(omega=QUICK_OMEGA, method="cubic")
    np.testing.assert_allclose(coarse["added_mass"], ref["added_mass"], rtol=0.03)
    np.testing.assert_allclose(coarse["radiation_damping"], ref["radiation_damping"], rtol=0.03)
    exc, exc_ref = coarse["excitation"].values, ref["excitation"].values
    assert np.all(np.abs(exc - exc_ref) <= 0.03 * np.abs(exc_ref))
    assert float(coarse["added_mass_inf"]) == pytest.approx(
        float(shipped["added_mass_inf"]), rel=0.03
    )


def test_low_frequency_excitation_tends_to_hydrostatic_stiffness(coarse):
    x0 = complex(coarse["excitation"].sel(omega=0.05))
    assert x0.real == pytest.approx(K_H, rel=0.02)
    assert abs(x0.imag) < 1e-3 * K_H
    assert x0.imag > 0.0  # exp(+i omega t): the force leads the elevation by ~ omega B / K_h
    assert float(coarse["hydrostatic_stiffness"]) == pytest.approx(K_H, rel=1e-12)


def test_result_format(coarse):
    assert list(coarse["omega"].values) == list(QUICK_OMEGA)
    assert coarse["excitation"].dtype == np.complex128
    assert coarse["added_mass"].dtype == np.float64
    assert coarse.attrs["time_convention"] == "exp(+i omega t)"
    assert np.all(coarse["radiation_damping"].values > 0.0)


def test_netcdf_round_trip(coarse, tmp_path):
    import xarray as xr

    path = tmp_path / "hydro.nc"
    write_hydro_netcdf(coarse, path)
    with xr.open_dataset(path, engine="scipy") as raw:
        assert raw["excitation"].dims == ("omega", "complex")
        assert raw["excitation"].dtype == np.float64
        assert list(raw["complex"].values) == ["re", "im"]
    back = read_hydro_netcdf(path)
    np.testing.assert_array_equal(back["excitation"].values, coarse["excitation"].values)
    np.testing.assert_array_equal(back["added_mass"].values, coarse["added_mass"].values)
    assert back.attrs == coarse.attrs


def test_result_has_the_layout_of_hydro_data(coarse, shipped):
    """The BEM dataset and HydroData.to_xarray share one layout (names, dims, attributes)."""
    assert set(coarse.variables) == set(shipped.variables)
    for name in coarse.variables:
        assert coarse[name].dims == shipped[name].dims, name
        assert coarse[name].attrs == HydroData.default().to_xarray()[name].attrs, name
    assert "deep water" in coarse.attrs["added_mass_inf_method"]


def test_cylinder_hydro_data_wraps_the_computation(shipped, monkeypatch):
    """cylinder_hydro_data (which replaces HydroData.cylinder) passes its options on."""
    four = shipped.isel(omega=[0, 15, 39, 59])
    seen = {}

    def compute(**kwargs):
        seen.update(kwargs)
        return four

    monkeypatch.setattr(bem, "compute_cylinder_hydrodynamics", compute)
    data = bem.cylinder_hydro_data(3.0, 0.4, 15.0, rho=1000.0, resolution="coarse")
    assert isinstance(data, HydroData)
    assert seen == {
        "diameter": 3.0, "draft": 0.4, "water_depth": 15.0, "rho": 1000.0, "resolution": "coarse"
    }  # fmt: skip
    np.testing.assert_array_equal(data.excitation, four["excitation"].values)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"diameter": 0.0}, "diameter"),
        ({"diameter": -4.0}, "diameter"),
        ({"diameter": float("nan")}, "diameter"),
        ({"draft": 0.0}, "draft"),
        ({"draft": 25.0}, "draft"),
        ({"water_depth": -1.0}, "water_depth"),
        ({"omega": [0.5, -1.0]}, "omega"),
        ({"omega": [0.0]}, "omega"),
        ({"omega": [np.inf]}, "omega"),
        ({"omega": [np.nan]}, "omega"),
        ({"rho": 0.0}, "rho"),
        ({"resolution": "ultra"}, "resolution"),
        ({"resolution": {"n_theta": 2}}, "n_theta"),
    ],
)
def test_invalid_inputs_raise(kwargs, name):
    with pytest.raises(ValueError, match=name):
        bem.compute_cylinder_hydrodynamics(**kwargs, progress=False)


def test_haskind_damping_takes_hydro_data_or_a_dataset(shipped):
    from_dataset = bem.haskind_damping(shipped)
    from_data = bem.haskind_damping(HydroData.from_xarray(shipped))
    np.testing.assert_array_equal(from_dataset.values, from_data.values)
    assert from_dataset.attrs["units"] == "N s/m"


def test_capytaine_is_imported_lazily(monkeypatch):
    code = "import sys, wec_gym.physics.bem; assert 'capytaine' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True, cwd=DATA_DIR.parents[1])
    monkeypatch.setitem(sys.modules, "capytaine", None)  # makes `import capytaine` fail
    with pytest.raises(ImportError, match=r"pip install wec-gym\[bem\]"):
        bem.compute_cylinder_hydrodynamics(omega=[1.0], resolution="coarse", progress=False)
