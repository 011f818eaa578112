import numpy as np
import pytest

import pilsencube as pc
from scipy.spatial.transform import Rotation

from pilsencube.geometry import (NADIR_REF, as_unit_vectors, body_vectors, cube_rotations, face_permutation,
                                 incidence_cosines)
from conftest import random_unit_vectors


def test_face_normals_follow_the_thesis_frame():
    # Face 1 at [az, el] = [0, 0], face 2 at az 90, 3 at 180, 4 at 270, 5 el +90, 6 el -90 (fig. 5.3).
    az, el = pc.vector_to_azel(pc.FACE_NORMALS)
    np.testing.assert_allclose(az[:4], [0, 90, 180, 270], atol=1e-12)
    np.testing.assert_allclose(el, [0, 0, 0, 0, 90, -90], atol=1e-12)
    assert not pc.FACE_NORMALS.flags.writeable


def test_azel_round_trip(rng):
    az = rng.uniform(0, 360, 1000)
    el = rng.uniform(-89.9, 89.9, 1000)
    az2, el2 = pc.vector_to_azel(pc.azel_to_vector(az, el))
    np.testing.assert_allclose(el2, el, atol=1e-9)
    np.testing.assert_allclose((az2 - az + 180) % 360 - 180, 0, atol=1e-9)
    assert np.all((az2 >= 0) & (az2 < 360))


def test_vector_round_trip(rng):
    v = random_unit_vectors(rng, 1000) * rng.uniform(0.1, 10, (1000, 1))
    np.testing.assert_allclose(pc.azel_to_vector(*pc.vector_to_azel(v)), as_unit_vectors(v), atol=1e-12)


def test_azel_broadcasts():
    assert pc.azel_to_vector(np.zeros((4, 1)), np.zeros(5)).shape == (4, 5, 3)


def test_incidence_angles_of_face_directions():
    np.testing.assert_allclose(np.diag(pc.incidence_angles_deg(pc.FACE_NORMALS)), 0, atol=1e-6)
    np.testing.assert_allclose(pc.incidence_angles_deg(pc.FACE_NORMALS[0])[[1, 2]], [90, 180])


def test_24_distinct_proper_rotations():
    rots = cube_rotations()
    assert rots.shape == (24, 3, 3)
    np.testing.assert_allclose(rots[0], np.eye(3))
    np.testing.assert_allclose(np.linalg.det(rots), 1)
    assert len({r.tobytes() for r in rots}) == 24
    perms = {tuple(face_permutation(r)) for r in rots}
    assert len(perms) == 24


def test_rotation_equivariance_of_incidence(rng):
    v = random_unit_vectors(rng, 200)
    for r in cube_rotations():
        perm = face_permutation(r)
        np.testing.assert_allclose(incidence_cosines(v @ r.T)[:, perm], incidence_cosines(v), atol=1e-12)


def test_yaw_90_moves_face_1_to_face_2():
    yaw = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1.0]])
    np.testing.assert_array_equal(face_permutation(yaw), [1, 2, 3, 0, 4, 5])


@pytest.mark.parametrize("bad", [[0, 0, 0], [np.nan, 0, 1], [1, 2], [[1, 0, np.inf]]])
def test_bad_vectors_raise(bad):
    with pytest.raises(ValueError, match=r"^v (must|contains)"):
        pc.vector_to_azel(bad)


def test_not_a_cube_symmetry_raises():
    with pytest.raises(ValueError, match="rotation"):
        face_permutation(np.diag([1.0, 1.0, -1.0])
                         @ np.array([[np.cos(0.3), -np.sin(0.3), 0], [np.sin(0.3), np.cos(0.3), 0], [0, 0, 1]]))


def test_body_vectors_follow_the_zyx_attitude(rng):
    angles = [rng.uniform(0, 360, 50), rng.uniform(-90, 90, 50), rng.uniform(-180, 180, 50),
              rng.uniform(-90, 90, 50), rng.uniform(-180, 180, 50)]
    sun, nadir, rotation = body_vectors(*angles)
    assert sun.shape == nadir.shape == (50, 3)
    # The rotation maps body vectors into the reference frame: nadir to -Z_ref, the Sun to its az/el.
    np.testing.assert_allclose(rotation.apply(nadir), np.broadcast_to(NADIR_REF, (50, 3)), atol=1e-12)
    np.testing.assert_allclose(rotation.apply(sun), pc.azel_to_vector(angles[0], angles[1]), atol=1e-12)
    one_sun, one_nadir, one = body_vectors(*(a[7] for a in angles))
    np.testing.assert_allclose(one_sun, sun[7], atol=1e-15)
    np.testing.assert_allclose(one.as_matrix(),
                               Rotation.from_euler("ZYX", [a[7] for a in angles[2:]], degrees=True).as_matrix())
    # Yaw alone turns about Z_ref: a Sun on the horizon at azimuth 0 is seen at azimuth -yaw.
    s, _, _ = body_vectors(0.0, 0.0, 30.0, 0.0, 0.0)
    assert pc.vector_to_azel(s)[0] == pytest.approx(330.0)
    grid = body_vectors(10.0, 20.0, np.zeros((2, 3)), 0.0, 5.0)[0]
    assert grid.shape == (2, 3, 3)
    with pytest.raises(ValueError, match="yaw_deg"):
        body_vectors(0.0, 0.0, np.nan, 0.0, 0.0)


@pytest.mark.parametrize("v", [[3e-162, 0, 0], [1e200, 0, 0], [1e154, 1e154, 0], [-1.7e308, 1e-300, 5e-324],
                               [5e-324, 0, 0]])
def test_unit_vectors_of_extreme_lengths(v):
    u = as_unit_vectors(v)
    assert np.linalg.norm(u) == pytest.approx(1.0, abs=1e-15)
    assert np.argmax(np.abs(u)) == np.argmax(np.abs(v)) and np.sign(u[0]) == np.sign(v[0])


def test_extreme_vectors_keep_their_direction():
    az, el = pc.vector_to_azel([1e154, 1e154, 0])
    assert az == pytest.approx(45.0) and el == 0
    assert np.allclose(pc.Scene(sun=[1e200, 0, 0], nadir=[0, 0, -1]).sun, [1, 0, 0])


def test_azimuth_stays_below_360():
    az, _ = pc.vector_to_azel([1, -1e-17, 0])
    assert az == 0.0
    ex = body_vectors(*np.meshgrid(np.arange(0.0, 360.0, 10.0), [0.0, 30.0], np.arange(-180.0, 180.0, 15.0),
                                   [0.0, 45.0], 0.0))[0]
    az, _ = pc.vector_to_azel(ex)
    assert np.all((az >= 0) & (az < 360))


@pytest.mark.parametrize("el", [90.0001, -91.0, 180.0])
def test_elevation_outside_90_is_rejected(el):
    with pytest.raises(ValueError, match="el_deg"):
        pc.azel_to_vector(0.0, el)


@pytest.mark.parametrize("bad, message", [([1 + 2j, 0, 0], "complex"), ("abc", "v must be a real number"),
                                          ([[1, 0, 0], [1, 0]], "v must be a real number")])
def test_bad_vector_input_names_the_argument(bad, message):
    with pytest.raises(ValueError, match=message):
        as_unit_vectors(bad, "v")


def test_angle_between_deg(rng):
    from pilsencube.geometry import angle_between_deg

    u = random_unit_vectors(rng, 500)
    w = as_unit_vectors(np.cross(u, random_unit_vectors(rng, 500)))  # perpendicular to u
    angle = rng.uniform(0.5, 179.5, 500)
    t = np.radians(angle)[:, None]
    v = (np.cos(t) * u + np.sin(t) * w) * rng.uniform(0.1, 10, (500, 1))  # the second need not be unit
    np.testing.assert_allclose(angle_between_deg(u, v), angle, atol=1e-9)
    np.testing.assert_allclose(angle_between_deg(u, u), 0.0, atol=1e-5)
    np.testing.assert_allclose(angle_between_deg(u, -u), 180.0, atol=1e-5)
    assert np.isnan(angle_between_deg([np.nan] * 3, [1.0, 0, 0]))
