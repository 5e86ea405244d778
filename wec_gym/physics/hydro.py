"""Linear heave hydrodynamics of the buoy: BEM coefficients and their conventions.

Conventions, written down once for the whole package:

- Complex amplitudes multiply ``exp(+i omega t)`` (the seed study's and WAMIT's
  convention). Capytaine uses ``exp(-i omega t)``; :mod:`wec_gym.physics.bem` takes the
  complex conjugate of its results once, when a dataset is computed.
- ``excitation[k]`` is the heave force per metre of incident-wave amplitude for a wave
  whose crest passes the buoy axis at ``t = 0``: ``F_e(t) = Re(X a e^{i omega t})``.
  As ``omega -> 0`` it tends to ``+hydrostatic_stiffness`` (the buoy follows the surface).
- The radiation force is ``-A(omega) z'' - B(omega) z'`` in the frequency domain, and in
  the time domain (Cummins) ``-A_inf z'' - int_0^t K(t - tau) z'(tau) d tau`` with the
  impulse response ``K(t) = 2/pi int_0^inf B(omega) cos(omega t) d omega``.
- Heave ``z`` is positive upwards, from the equilibrium draft.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import CubicSpline

if TYPE_CHECKING:
    from .radiation import RadiationStateSpace

__all__ = ["DEFAULT_DATASET", "HydroData", "wavenumber"]

FloatArray = NDArray[np.float64]

#: File name of the shipped dataset for the seed study's buoy (D 4 m, draft 0.5 m, h 20 m).
DEFAULT_DATASET = "cylinder_d4m_draft0.5m_depth20m.nc"

_UNITS = {
    "omega": ("rad/s", "angular frequency"),
    "added_mass": ("kg", "heave added mass"),
    "radiation_damping": ("N s/m", "heave radiation damping"),
    "excitation": ("N/m", "heave excitation force per metre of wave amplitude"),
    "added_mass_inf": ("kg", "heave added mass at infinite frequency"),
    "hydrostatic_stiffness": ("N/m", "heave hydrostatic stiffness"),
    "displaced_mass": ("kg", "displaced water mass"),
}


def wavenumber(omega: ArrayLike, water_depth: float, g: float = 9.81) -> np.ndarray:
    """Wavenumber from the linear dispersion relation ``omega^2 = g k tanh(k h)``.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], > 0.
    water_depth : float
        Water depth [m], ``np.inf`` for deep water.
    g : float
        Gravitational acceleration [m/s^2].

    Returns
    -------
    numpy.ndarray
        Wavenumber [rad/m].
    """
    om = np.asarray(omega, dtype=float)
    k_deep = om**2 / g
    if np.isinf(water_depth):
        return k_deep
    # Newton iteration on f(k) = k tanh(kh) - k_deep, started above the root (f convex)
    k = np.maximum(k_deep, om / np.sqrt(g * water_depth))
    for _ in range(100):
        th = np.tanh(k * water_depth)
        f = k * th - k_deep
        df = th + k * water_depth * (1.0 - th**2)
        step = f / df
        k = k - step
        if np.all(np.abs(step) <= 1e-14 * k):
            break
    return k


@dataclass(frozen=True, eq=False)
class HydroData:
    """Heave hydrodynamic coefficients of a floating body on a frequency grid.

    Parameters
    ----------
    omega : ndarray
        Increasing angular frequencies [rad/s].
    added_mass : ndarray
        Heave added mass ``A(omega)`` [kg].
    radiation_damping : ndarray
        Heave radiation damping ``B(omega)`` [N s/m].
    excitation : ndarray of complex
        Heave excitation force per metre of wave amplitude ``X(omega)`` [N/m], in the
        ``exp(+i omega t)`` convention.
    added_mass_inf : float
        Infinite-frequency added mass ``A_inf`` [kg].
    hydrostatic_stiffness : float
        Heave hydrostatic stiffness ``K_h = rho g A_wp`` [N/m].
    displaced_mass : float
        Mass of the displaced water [kg].
    attrs : dict
        Provenance: rho [kg/m^3], g [m/s^2], water_depth [m], diameter [m], draft [m],
        solver version, mesh, convergence notes.
    """

    omega: FloatArray
    added_mass: FloatArray
    radiation_damping: FloatArray
    excitation: NDArray[np.complex128]
    added_mass_inf: float
    hydrostatic_stiffness: float
    displaced_mass: float
    attrs: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        w = np.asarray(self.omega, dtype=float)
        if w.ndim != 1 or w.size < 4 or np.any(np.diff(w) <= 0) or w[0] <= 0:
            raise ValueError("omega must be an increasing 1-D grid of >= 4 frequencies > 0 rad/s")
        for name in ("added_mass", "radiation_damping", "excitation"):
            arr = np.asarray(getattr(self, name))
            if arr.shape != w.shape:
                raise ValueError(f"{name} must have the shape of omega {w.shape}; got {arr.shape}")
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"{name} contains non-finite values")
        if np.any(np.asarray(self.radiation_damping) < 0.0):
            raise ValueError("radiation_damping must be >= 0 N s/m at every frequency")
        for name in ("added_mass_inf", "hydrostatic_stiffness", "displaced_mass"):
            value = float(getattr(self, name))
            if not (np.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} must be finite and > 0; got {value!r}")
        for name in ("omega", "added_mass", "radiation_damping", "excitation"):
            # own read-only copies: cached fits and the shared default stay consistent
            array = np.array(getattr(self, name), dtype=complex if name == "excitation" else float)
            array.setflags(write=False)
            object.__setattr__(self, name, array)

    # ----------------------------------------------------------------- construction
    @classmethod
    def default(cls) -> HydroData:
        """The shipped dataset of the seed study's buoy (D 4 m, draft 0.5 m, depth 20 m)."""
        return _load_default()

    @classmethod
    def from_xarray(cls, ds: xr.Dataset) -> HydroData:
        """Build from a dataset in the layout of :meth:`to_xarray` (or its netCDF form)."""
        exc = ds["excitation"]
        if "complex" in exc.dims:
            excitation = exc.sel(complex="re").values + 1j * exc.sel(complex="im").values
        else:
            excitation = exc.values.astype(complex)
        return cls(
            omega=ds["omega"].values.astype(float),
            added_mass=ds["added_mass"].values.astype(float),
            radiation_damping=ds["radiation_damping"].values.astype(float),
            excitation=np.asarray(excitation, dtype=complex),
            added_mass_inf=float(ds["added_mass_inf"]),
            hydrostatic_stiffness=float(ds["hydrostatic_stiffness"]),
            displaced_mass=float(ds["displaced_mass"]),
            attrs=dict(ds.attrs),
        )

    @classmethod
    def from_netcdf(cls, path: str | Path) -> HydroData:
        """Read a dataset written by :meth:`to_netcdf` or :mod:`wec_gym.physics.bem`."""
        with xr.open_dataset(path) as ds:
            return cls.from_xarray(ds.load())

    @classmethod
    def cylinder(
        cls,
        diameter: float,
        draft: float,
        water_depth: float,
        rho: float = 1025.0,
        g: float = 9.81,
        **bem_options: Any,
    ) -> HydroData:
        """Compute the coefficients of a floating vertical cylinder with Capytaine.

        Needs the ``bem`` extra. See
        :func:`wec_gym.physics.bem.compute_cylinder_hydrodynamics` for ``bem_options``.

        Parameters
        ----------
        diameter : float
            Cylinder diameter [m].
        draft : float
            Draft [m].
        water_depth : float
            Water depth [m].
        rho : float
            Water density [kg/m^3].
        g : float
            Gravitational acceleration [m/s^2].
        """
        from .bem import compute_cylinder_hydrodynamics

        ds = compute_cylinder_hydrodynamics(
            diameter=diameter, draft=draft, water_depth=water_depth, rho=rho, g=g, **bem_options
        )
        return cls.from_xarray(ds)

    def to_xarray(self) -> xr.Dataset:
        """Dataset with units and long names as attributes; ``excitation`` is complex."""
        coords = {"omega": ("omega", self.omega)}
        data = {
            "added_mass": ("omega", self.added_mass),
            "radiation_damping": ("omega", self.radiation_damping),
            "excitation": ("omega", self.excitation),
            "added_mass_inf": ((), self.added_mass_inf),
            "hydrostatic_stiffness": ((), self.hydrostatic_stiffness),
            "displaced_mass": ((), self.displaced_mass),
        }
        ds = xr.Dataset(data, coords=coords, attrs=dict(self.attrs))
        for name, (units, long_name) in _UNITS.items():
            ds[name].attrs.update(units=units, long_name=long_name)
        return ds

    def to_netcdf(self, path: str | Path) -> None:
        """Write as netCDF3 (complex excitation split along a ``complex`` dimension)."""
        ds = self.to_xarray()
        exc = ds["excitation"]
        split = xr.concat([exc.real, exc.imag], dim="complex").transpose("omega", "complex")
        split = split.assign_coords(complex=["re", "im"])
        split.attrs = exc.attrs
        ds["excitation"] = split
        ds.to_netcdf(path, engine="scipy")

    # ----------------------------------------------------------------- properties
    def _attr(self, name: str) -> float:
        try:
            return float(self.attrs[name])
        except KeyError:
            raise KeyError(f"this HydroData carries no {name!r} attribute") from None

    @property
    def rho(self) -> float:
        """Water density [kg/m^3]."""
        return self._attr("rho")

    @property
    def g(self) -> float:
        """Gravitational acceleration [m/s^2]."""
        return self._attr("g")

    @property
    def water_depth(self) -> float:
        """Water depth [m] (``inf`` for deep water)."""
        return self._attr("water_depth")

    @property
    def omega_range(self) -> tuple[float, float]:
        """Lowest and highest frequency of the grid [rad/s]."""
        return float(self.omega[0]), float(self.omega[-1])

    @cached_property
    def _splines(self) -> dict[str, CubicSpline]:
        w = self.omega
        return {
            "added_mass": CubicSpline(w, self.added_mass),
            "radiation_damping": CubicSpline(w, self.radiation_damping),
            "excitation_re": CubicSpline(w, self.excitation.real),
            "excitation_im": CubicSpline(w, self.excitation.imag),
        }

    def _check_in_range(self, omega: FloatArray) -> None:
        lo, hi = self.omega_range
        if omega.size and (np.min(omega) < lo * (1 - 1e-12) or np.max(omega) > hi * (1 + 1e-12)):
            raise ValueError(
                f"omega must lie in the hydrodynamic data range [{lo:g}, {hi:g}] rad/s; got "
                f"[{np.min(omega):g}, {np.max(omega):g}] rad/s (narrow the wave's omega_range "
                "or compute a wider dataset with HydroData.cylinder)"
            )

    def added_mass_at(self, omega: ArrayLike) -> FloatArray:
        """``A(omega)`` [kg] by cubic-spline interpolation inside the grid."""
        w = np.asarray(omega, dtype=float)
        self._check_in_range(np.atleast_1d(w))
        return np.asarray(self._splines["added_mass"](w))

    def radiation_damping_at(self, omega: ArrayLike) -> FloatArray:
        """``B(omega)`` [N s/m] by cubic-spline interpolation inside the grid."""
        w = np.asarray(omega, dtype=float)
        self._check_in_range(np.atleast_1d(w))
        return np.asarray(self._splines["radiation_damping"](w))

    def excitation_at(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """``X(omega)`` [N/m] by cubic-spline interpolation of real and imaginary parts."""
        w = np.asarray(omega, dtype=float)
        self._check_in_range(np.atleast_1d(w))
        s = self._splines
        return np.asarray(s["excitation_re"](w) + 1j * s["excitation_im"](w))

    @cached_property
    def radiation_state_space(self) -> RadiationStateSpace:
        """State-space radiation model fitted with the default tolerance (cached)."""
        from .radiation import fit_radiation_state_space

        return fit_radiation_state_space(self)


def _load_default() -> HydroData:
    global _DEFAULT
    if _DEFAULT is None:
        path = resources.files("wec_gym") / "data" / DEFAULT_DATASET
        with resources.as_file(path) as p:
            _DEFAULT = HydroData.from_netcdf(p)
    return _DEFAULT


_DEFAULT: HydroData | None = None
