"""Normalised reach paths: the chord frame, a path's shape and the path laid along a shape, by hand."""

import numpy as np
import pytest

from motionsets.reach_paths import chord_frame, minimum_jerk_shape, path_along_shape, path_shape


def test_chord_frame_of_a_forward_reach_is_forward_left_up():
    length, frame = chord_frame(np.array([0.4, 0.0, -0.3]), np.array([0.6, 0.0, -0.3]))
    assert length == pytest.approx(0.2)
    assert np.allclose(frame, np.eye(3))  # along = +x, left = +y, up = +z


def test_chord_frame_of_a_reach_across_turns_with_it_and_stays_orthonormal():
    length, frame = chord_frame(np.zeros(3), np.array([0.3, 0.3, 0.0]))
    assert length == pytest.approx(np.sqrt(0.18))
    assert np.allclose(frame @ frame.T, np.eye(3))
    assert np.allclose(frame[0], [np.sqrt(0.5), np.sqrt(0.5), 0])
    assert np.allclose(frame[1], [-np.sqrt(0.5), np.sqrt(0.5), 0])  # to the left of the direction of travel
    assert np.allclose(frame[2], [0, 0, 1])
    _, vertical = chord_frame(np.zeros(3), np.array([0, 0, 0.2]))  # no 'up' off a vertical chord: forward
    assert np.allclose(vertical[2], [1, 0, 0]) and np.allclose(vertical @ vertical.T, np.eye(3))
    with pytest.raises(ValueError, match="coincide"):
        chord_frame(np.ones(3), np.ones(3))


def test_shape_of_a_lifted_path_by_hand():
    # 0.2 m forward, lifted 5 cm at mid-time: along 0 -> 1, up 0 -> 0.25 (of the chord) -> 0
    t = np.linspace(0, 1, 201)
    path = np.column_stack([0.4 + 0.2 * t, np.full_like(t, -0.05), -0.3 + 0.05 * np.sin(np.pi * t)])
    shape = path_shape(path, n_points=5)
    assert shape[:, 0] == pytest.approx([0, 0.25, 0.5, 0.75, 1])
    assert shape[:, 1] == pytest.approx(np.zeros(5), abs=1e-12)
    assert shape[:, 2] == pytest.approx(0.25 * np.sin(np.pi * np.linspace(0, 1, 5)), abs=1e-12)


def test_path_along_its_own_shape_is_the_path_and_scales_to_another_chord():
    rng = np.random.default_rng(0)
    t = np.linspace(0, 1, 51)
    path = np.column_stack([0.4 + 0.25 * t**2, 0.02 * np.sin(np.pi * t), -0.3 + 0.06 * t * (1 - t)])
    path += np.r_[[np.zeros(3)], rng.normal(0, 1e-3, (49, 3)), [np.zeros(3)]]
    shape = path_shape(path, n_points=51)
    assert np.allclose(path_along_shape(path[0], path[-1], shape, t), path, atol=1e-12)
    # the same shape between twice as long a chord: every deviation twice as large
    doubled = path_along_shape(path[0], path[0] + 2 * (path[-1] - path[0]), shape, t)
    assert np.allclose(doubled - path[0], 2 * (path - path[0]), atol=1e-12)


def test_minimum_jerk_shape_is_flash_and_hogan():
    shape = minimum_jerk_shape(3)
    assert shape.tolist() == [[0, 0, 0], [0.5, 0, 0], [1, 0, 0]]
    assert path_shape(np.array([[0, 0, 0], [1.0, 0, 0]]), n_points=3)[:, 0] == pytest.approx([0, 0.5, 1])


def test_a_path_must_be_positions_of_two_frames_or_more():
    with pytest.raises(ValueError, match=r"\(T >= 2, 3\)"):
        path_shape(np.zeros((1, 3)))
