"""Physical constants and shared defaults: defined once, used everywhere."""

import ast
from pathlib import Path

import pytest

import wec_gym
from wec_gym.physics import constants
from wec_gym.physics.config import BuoyConfig

ROOT = Path(wec_gym.__file__).parent


def test_values_and_units():
    assert constants.RHO == 1025.0  # sea water [kg/m^3]
    assert constants.G == 9.81  # [m/s^2]
    assert constants.DEFAULT_RESISTANCE_RANGE == (0.5, 50.0)  # [ohm]
    low, high = constants.DEFAULT_RESISTANCE_RANGE
    assert 0.0 < low < high
    doc = constants.__doc__
    for unit in ("[kg/m^3]", "[m/s^2]", "[ohm]"):
        assert unit in doc, unit


def test_buoy_defaults_use_the_constants():
    buoy = BuoyConfig()
    assert (buoy.rho, buoy.g) == (constants.RHO, constants.G)


def test_the_seed_study_dataset_was_computed_with_the_constants():
    hydro = wec_gym.HydroData.default()
    assert (hydro.rho, hydro.g) == (constants.RHO, constants.G)


@pytest.mark.parametrize(
    "module",
    sorted(
        str(path.relative_to(ROOT))
        for path in ROOT.rglob("*.py")
        if path.relative_to(ROOT) != Path("physics/constants.py")
    ),
)
def test_no_module_types_the_constants_again(module):
    """The numbers 1025, 9.81 and the pair (0.5, 50) appear only in constants.py."""
    tree = ast.parse((ROOT / module).read_text())
    numbers = {
        node.value
        for node in ast.walk(tree)
        if isinstance(node, ast.Constant) and isinstance(node.value, float)
    }
    assert not numbers & {1025.0, 9.81}, module
    for node in ast.walk(tree):
        if isinstance(node, ast.Tuple | ast.Call):
            items = node.elts if isinstance(node, ast.Tuple) else node.args
            values = [n.value for n in items if isinstance(n, ast.Constant)]
            assert values[:2] != [0.5, 50.0], f"{module}: line {node.lineno}"
