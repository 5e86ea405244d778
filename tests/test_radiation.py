"""State-space realisation of the radiation memory."""

import numpy as np
import pytest

from wec_gym.physics.radiation import (
    _real_modal_form,
    default_radiation_state_space,
    fit_radiation_state_space,
    impulse_response,
)


def test_fit_meets_its_stated_tolerance(hydro):
    """The default fit is within 1 % of B and of A - A_inf over the BEM grid, recomputed here."""
    ss = fit_radiation_state_space(hydro, tolerance=0.01)
    k_hat = ss.transfer(hydro.omega)
    b_err = np.max(np.abs(k_hat.real - hydro.radiation_damping)) / hydro.radiation_damping.max()
    a_ref = hydro.added_mass - hydro.added_mass_inf
    a_err = np.max(np.abs(k_hat.imag / hydro.omega - a_ref)) / np.max(np.abs(a_ref))
    assert b_err <= 0.01
    assert a_err <= 0.01
    assert ss.damping_fit_error == pytest.approx(b_err, rel=1e-9)
    assert ss.added_mass_fit_error == pytest.approx(a_err, rel=1e-9)
    assert np.all(np.linalg.eigvals(ss.A).real < 0)


def test_tighter_tolerance_needs_no_lower_order(hydro):
    loose = fit_radiation_state_space(hydro, tolerance=0.05)
    tight = fit_radiation_state_space(hydro, tolerance=0.01)
    assert tight.order >= loose.order
    assert tight.fit_error <= 0.01 < 0.05


def test_state_space_impulse_response_matches_k(hydro):
    """C exp(A t) B follows K(t) within 2 % of K(0) over 0-30 s."""
    ss = default_radiation_state_space(hydro)
    t = np.linspace(0.0, 30.0, 601)
    k = impulse_response(hydro, t)
    assert np.max(np.abs(ss.impulse_response(t) - k)) < 0.02 * abs(k[0])


def test_modal_form_keeps_the_transfer_function():
    rng = np.random.default_rng(0)
    n = 7
    q = rng.normal(size=(n, n))
    a = q @ np.diag(-rng.uniform(0.1, 2.0, n)) @ np.linalg.inv(q) + 0.0
    a = a + np.triu(rng.normal(size=(n, n)), 1) * 0.5  # complex modes too
    a -= np.eye(n) * (np.max(np.linalg.eigvals(a).real) + 0.1)
    b, c = rng.normal(size=n), rng.normal(size=n)
    am, bm, cm = _real_modal_form(a, b, c)
    for w in (0.1, 1.0, 5.0):
        ref = c @ np.linalg.solve(1j * w * np.eye(n) - a, b)
        got = cm @ np.linalg.solve(1j * w * np.eye(n) - am, bm)
        assert got == pytest.approx(ref, rel=1e-9)
    off_band = am[np.abs(np.subtract.outer(np.arange(n), np.arange(n))) > 1]
    assert np.all(off_band == 0.0)


def test_unreachable_tolerance_warns(hydro):
    with pytest.warns(RuntimeWarning, match="exceeds tolerance"):
        ss = fit_radiation_state_space(hydro, tolerance=1e-6, max_order=4)
    assert ss.order <= 4


def test_bad_fit_arguments(hydro):
    with pytest.raises(ValueError, match="tolerance"):
        fit_radiation_state_space(hydro, tolerance=0.0)
    with pytest.raises(ValueError, match="dt"):
        fit_radiation_state_space(hydro, dt=1.0)
