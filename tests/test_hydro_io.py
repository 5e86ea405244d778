"""The one reader and writer of hydrodynamic datasets, and the layout they share."""

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import wec_gym as wg
from wec_gym.physics import hydro as hydro_module
from wec_gym.physics.hydro import hydro_dataset, read_hydro_netcdf, write_hydro_netcdf

SHIPPED = Path(hydro_module.__file__).parents[1] / "data" / hydro_module.DEFAULT_DATASET
ARRAYS = ("omega", "added_mass", "radiation_damping", "excitation")
SCALARS = ("added_mass_inf", "hydrostatic_stiffness", "displaced_mass")


def assert_same_data(a: wg.HydroData, b: wg.HydroData) -> None:
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    for name in SCALARS:
        assert getattr(a, name) == getattr(b, name), name
    assert a.attrs.keys() == b.attrs.keys()
    for key, value in a.attrs.items():
        assert b.attrs[key] == value, key


def test_round_trip_is_exact(hydro, tmp_path):
    path = write_hydro_netcdf(hydro, tmp_path / "hydro.nc")
    assert path == tmp_path / "hydro.nc"
    back = wg.HydroData.from_netcdf(path)
    assert_same_data(hydro, back)
    # and the method forms are the same reader and writer
    hydro.to_netcdf(tmp_path / "again.nc")
    assert (tmp_path / "again.nc").read_bytes() == path.read_bytes()


def test_file_layout(hydro, tmp_path):
    """netCDF3 64-bit, excitation split along ("omega", "complex"), units on every variable."""
    path = write_hydro_netcdf(hydro, tmp_path / "hydro.nc")
    assert path.read_bytes()[:4] == b"CDF\x02"
    with xr.open_dataset(path, engine="scipy") as raw:
        assert raw["excitation"].dims == ("omega", "complex")
        assert raw["excitation"].dtype == np.float64
        assert [str(c) for c in raw["complex"].values] == ["re", "im"]
        np.testing.assert_array_equal(raw["excitation"].sel(complex="im"), hydro.excitation.imag)
        for name in ("omega", *ARRAYS[1:], *SCALARS):
            assert raw[name].attrs["units"], name
            assert raw[name].attrs["long_name"], name


def test_the_shipped_file_is_in_the_writers_layout(hydro, tmp_path):
    """Rewriting the shipped data gives the shipped file's variables, dims and attributes."""
    path = write_hydro_netcdf(hydro, tmp_path / "hydro.nc")
    with (
        xr.open_dataset(SHIPPED, engine="scipy") as shipped,
        xr.open_dataset(path, engine="scipy") as ours,
    ):
        assert set(shipped.variables) == set(ours.variables)
        for name in shipped.variables:
            assert shipped[name].dims == ours[name].dims, name
            np.testing.assert_array_equal(shipped[name].values, ours[name].values)
            for key in ("units", "long_name"):
                assert shipped[name].attrs.get(key) == ours[name].attrs.get(key), (name, key)
        assert shipped.attrs.keys() <= ours.attrs.keys()


def test_in_memory_layout_is_shared(hydro):
    """HydroData.to_xarray and hydro_dataset (used by the BEM code) give one layout."""
    ds = hydro.to_xarray()
    built = hydro_dataset(
        hydro.omega[:3], hydro.added_mass[:3], hydro.radiation_damping[:3],
        hydro.excitation[:3], 1.0, 2.0, 3.0, {"rho": 1025.0},
    )  # fmt: skip
    assert ds["excitation"].dtype == np.complex128
    for name in ds.variables:
        assert ds[name].attrs == built[name].attrs, name
        assert ds[name].dims == built[name].dims, name
    back = wg.HydroData.from_xarray(ds)
    assert_same_data(hydro, back)


def test_a_dataset_with_few_frequencies_round_trips(hydro, tmp_path):
    """The writer takes a dataset of any size (a quick BEM run); the reader gives it back."""
    ds = hydro.to_xarray().isel(omega=[0, 5])
    back = read_hydro_netcdf(write_hydro_netcdf(ds, tmp_path / "two.nc"))
    for name in ARRAYS:
        np.testing.assert_array_equal(back[name].values, ds[name].values)
    assert back["excitation"].dtype == np.complex128


@pytest.mark.parametrize(
    "damage",
    [
        pytest.param(lambda data: data[: len(data) // 2], id="truncated-half"),
        pytest.param(lambda data: data[:-8], id="truncated-tail"),
        pytest.param(lambda data: data[:100], id="header-only"),
        pytest.param(lambda data: b"", id="empty"),
        pytest.param(lambda data: b"not a netCDF file " * 40, id="garbage"),
    ],
)
def test_damaged_file_raises_an_error_naming_it(tmp_path, damage):
    path = tmp_path / "damaged_hydro.nc"
    path.write_bytes(damage(SHIPPED.read_bytes()))
    with pytest.raises(ValueError, match=r"damaged_hydro\.nc"):
        wg.HydroData.from_netcdf(path)


def test_file_without_a_variable_raises_naming_it_and_the_variable(hydro, tmp_path):
    path = tmp_path / "partial.nc"
    hydro.to_xarray().drop_vars("excitation").to_netcdf(path, engine="scipy")
    with pytest.raises(ValueError, match=r"partial\.nc.*excitation"):
        wg.HydroData.from_netcdf(path)


def test_inconsistent_data_in_a_file_raises_naming_it(hydro, tmp_path):
    ds = hydro.to_xarray()
    ds["radiation_damping"] = -ds["radiation_damping"]
    path = write_hydro_netcdf(ds, tmp_path / "negative.nc")
    with pytest.raises(ValueError, match=r"negative\.nc.*radiation_damping"):
        wg.HydroData.from_netcdf(path)


def test_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"nowhere\.nc"):
        wg.HydroData.from_netcdf(tmp_path / "nowhere.nc")


def test_attributes_netcdf3_cannot_hold_are_rejected(hydro, tmp_path):
    ds = hydro.to_xarray()
    ds.attrs["solver_options"] = {"tolerance": 1e-6}
    with pytest.raises(ValueError, match="solver_options"):
        write_hydro_netcdf(ds, tmp_path / "hydro.nc")
    assert not list(tmp_path.iterdir())


def test_an_interrupted_write_leaves_the_old_file(hydro, tmp_path, monkeypatch):
    path = write_hydro_netcdf(hydro, tmp_path / "hydro.nc")
    before = path.read_bytes()

    def fail_halfway(self, target, *args, **kwargs):
        Path(target).write_bytes(before[:100])
        raise OSError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", fail_halfway)
    with pytest.raises(OSError, match="disk full"):
        write_hydro_netcdf(hydro, path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["hydro.nc"]
