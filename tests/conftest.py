"""Shared fixtures: the shipped hydrodynamic data and the seed-study configuration."""

import pytest

import wec_gym as wg


@pytest.fixture(scope="session")
def hydro():
    return wg.HydroData.default()


@pytest.fixture(scope="session")
def paper_config():
    return wg.WECConfig.paper()
