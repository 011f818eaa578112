import dataclasses

import numpy as np
import pytest

import pilsencube as pc
from pilsencube import evaluate, likelihood
from pilsencube.electronics import THESIS_ELECTRONICS, electronics_for
from conftest import random_unit_vectors


def test_fisher_covariance_of_a_single_cosine_face():
    # y = A cos(theta) + white noise sigma: var(theta) >= sigma^2 / (A sin theta)^2.
    amplitude, sigma = 2.0e-3, 1.0e-6
    theta = np.radians(np.array([10.0, 45.0, 80.0]))
    jac = (-amplitude * np.sin(theta))[:, None, None]  # (3 scenes, 1 reading, 1 unknown)
    cov = likelihood.fisher_covariance(jac, np.full((3, 1), sigma))
    np.testing.assert_allclose(cov[:, 0, 0], sigma**2 / (amplitude * np.sin(theta)) ** 2, rtol=1e-12)


def test_fisher_covariance_of_two_faces_and_a_blind_unknown():
    # Two faces see angle a with slopes 3 and 4 (sigma 1 and 2); a third unknown no reading depends on.
    jac = np.array([[[3.0, 0.0, 1.0], [4.0, 0.0, 0.0], [0.0, 0.0, 5.0]]])
    cov = likelihood.fisher_covariance(jac, np.array([[1.0, 2.0, 1.0]]))
    fisher = np.array([[9 + 4, 3], [3, 1 + 25]])  # over the two unknowns the readings see
    np.testing.assert_allclose(cov[0][np.ix_([0, 2], [0, 2])], np.linalg.inv(fisher), rtol=1e-12)
    assert np.all(np.isnan(cov[0, 1])) and np.all(np.isnan(cov[0, :, 1]))


def _central(scene, model, electronics, k, step):
    delta = np.full(scene.shape + (1,), step)
    up = likelihood.predicted(likelihood.moved(scene, delta, [k]), model, electronics)
    down = likelihood.predicted(likelihood.moved(scene, -delta, [k]), model, electronics)
    return (up - down) / (2 * step)


@pytest.mark.parametrize("model", ["thesis", "physical"])
def test_jacobian_is_the_central_differences_of_each_unknown(model, rng):
    scene = pc.Scene(sun=random_unit_vectors(rng, 8), nadir=random_unit_vectors(rng, 8), albedo=0.27)
    electronics = electronics_for(pc.simulate(evaluate.uniform_scenes(200, rng)))
    jac = likelihood.jacobian(scene, model, electronics, free=range(6))
    assert jac.shape == (8, 18, 6)
    for k, step in enumerate(likelihood.STEPS):
        np.testing.assert_allclose(jac[..., k], _central(scene, model, electronics, k, step), rtol=1e-9, atol=1e-20)
    partial = likelihood.jacobian(scene, model, electronics, free=[2, 5])
    np.testing.assert_allclose(partial, jac[..., [2, 5]], rtol=1e-9, atol=1e-20)


def test_jacobian_steps_are_converged_on_the_smooth_model(rng):
    # The thesis model is smooth (pchip): halving the steps changes no derivative by more than 1 % of its
    # detector's largest.
    scene = pc.Scene(sun=random_unit_vectors(rng, 20), nadir=random_unit_vectors(rng, 20))
    jac = likelihood.jacobian(scene, "thesis", None, free=range(4))
    for k in range(4):
        half = _central(scene, "thesis", None, k, likelihood.STEPS[k] / 2)
        for block in (slice(0, 6), slice(6, 12), slice(12, 18)):
            scale = np.abs(jac[:, block, k]).max()
            assert np.max(np.abs(half[:, block] - jac[:, block, k])) < 0.01 * scale, (k, block)


def test_crlb_behaves(rng):
    scene = evaluate.uniform_scenes(300, rng)
    electronics = electronics_for(pc.simulate(scene))
    unknown = evaluate.crlb(scene, electronics=electronics)
    known = evaluate.crlb(scene, electronics=electronics, albedo=0.30, earth_temperature_K=288.0)
    lit = ~scene.eclipsed
    assert np.all(np.isnan(unknown.sun_deg[~lit])) and np.all(np.isfinite(unknown.sun_deg[lit]))
    assert np.all(np.isfinite(unknown.earth_deg))
    # A nuisance parameter can only widen the bound.
    assert np.all(unknown.sun_deg[lit] >= known.sun_deg[lit] * (1 - 1e-6))
    assert np.all(unknown.earth_deg >= known.earth_deg * (1 - 1e-6))
    assert unknown.parameters == likelihood.PARAMETERS and known.parameters == likelihood.PARAMETERS[:4]
    # Fewer conversions per reading: more noise, a wider bound.
    single = dataclasses.replace(electronics, adc=dataclasses.replace(electronics.adc, samples=1))
    assert np.median(evaluate.crlb(scene, electronics=single).earth_deg) > np.median(unknown.earth_deg)
    with pytest.raises(ValueError, match="scene"):
        evaluate.crlb("not a scene")


@pytest.mark.parametrize("model", ["physical", "thesis"])
def test_predicted_measured_skips_the_round_trips_and_changes_nothing(model, rng):
    scene = pc.Scene(sun=random_unit_vectors(rng, 300), nadir=random_unit_vectors(rng, 300))
    electronics = electronics_for(pc.simulate(scene))
    for circuit in (electronics, None):
        slow = likelihood.measured(likelihood.predicted(scene, model, circuit), circuit)
        fast = likelihood.predicted_measured(scene, model, circuit)
        np.testing.assert_allclose(fast, slow, rtol=1e-12, atol=1e-24)
    # The thermopile in volts behind a circuit, in deg C without one.
    assert np.all(np.abs(likelihood.predicted_measured(scene, model, electronics)[..., 12:]) < 1.0)
    assert np.any(likelihood.predicted_measured(scene, model)[..., 12:] < -50.0)


def test_crlb_reports_bounds_wider_than_a_hemisphere_as_undetermined(rng):
    b = evaluate.crlb(evaluate.uniform_scenes(300, rng), electronics=THESIS_ELECTRONICS)
    raw = np.degrees(np.sqrt(b.covariance[..., 2, 2] + b.covariance[..., 3, 3]))
    assert np.nanmax(b.earth_deg) <= evaluate.UNDETERMINED_DEG
    wide = raw > evaluate.UNDETERMINED_DEG
    assert wide.any() and np.all(np.isnan(b.earth_deg[wide]))  # the thesis circuit's blind thermopiles
    assert np.all(b.earth_deg[~wide & np.isfinite(raw)] == raw[~wide & np.isfinite(raw)])
