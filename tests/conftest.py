"""Shared fixtures: the shipped hydrodynamic data and the seed-study configuration."""

import pytest

import wec_gym as wg


@pytest.fixture(scope="session")
def hydro():
    return wg.HydroData.default()


@pytest.fixture(scope="session")
def paper_config():
    return wg.WECConfig.paper()


@pytest.fixture(scope="session")
def damper_config(paper_config):
    """The seed study's buoy with a linear damper PTO of 40 kN s/m."""
    return paper_config.with_pto(wg.LinearDamperPTO(c=4.0e4))
