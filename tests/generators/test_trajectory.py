"""Layouts and the moving point's schedule."""

import json

import numpy as np
import pytest

from generators.layouts import LayoutError, resolve_layout
from generators.trajectory import (
    PHASE_BACK,
    PHASE_HOLD,
    PHASE_OUT,
    PHASE_PAUSE,
    UnreachableLayoutError,
    build_schedule,
    check_reachable,
    minimum_jerk_fraction,
    reachable_desk_heights,
)
from schemas.layout import ArmGeometry, Timing


def test_circle8_geometry_and_numbering():
    layout = resolve_layout("circle8")
    offsets = {t.id: np.array(t.offset_m) for t in layout.targets}
    assert sorted(offsets) == list(range(1, 9))
    for offset in offsets.values():
        assert np.linalg.norm(offset) == pytest.approx(0.25)  # 0.5 m diameter
        assert offset[2] == 0.0  # horizontal plane
    np.testing.assert_allclose(offsets[1], [0.25, 0, 0], atol=1e-9)  # 1 straight ahead
    np.testing.assert_allclose(offsets[3], [0, 0.25, 0], atol=1e-9)  # counter-clockwise: 3 to the left
    np.testing.assert_allclose(offsets[5], [-0.25, 0, 0], atol=1e-9)


def test_any_n_and_diameter():
    layout = resolve_layout("circle6-d0.4")
    assert len(layout.targets) == 6
    assert np.linalg.norm(layout.targets[2].offset_m) == pytest.approx(0.2)


def test_custom_layout_from_json(tmp_path):
    path = tmp_path / "mine.json"
    path.write_text(json.dumps({"name": "mine", "targets": [{"id": 1, "offset_m": [0.1, 0.0, 0.05]}]}))
    assert resolve_layout(path).targets[0].offset_m == (0.1, 0.0, 0.05)


def test_unknown_layout_says_what_is_allowed(tmp_path):
    with pytest.raises(LayoutError, match="circle8"):
        resolve_layout("triangle")
    bad = tmp_path / "bad.json"
    bad.write_text(
        json.dumps(
            {"name": "bad", "targets": [{"id": 1, "offset_m": [0, 0, 0]}, {"id": 1, "offset_m": [1, 0, 0]}]}
        )
    )
    with pytest.raises(LayoutError, match="unique"):
        resolve_layout(bad)


def test_minimum_jerk_profile():
    s = np.linspace(0, 1, 101)
    x = minimum_jerk_fraction(s)
    assert x[0] == 0 and x[-1] == pytest.approx(1) and x[50] == pytest.approx(0.5)
    speed = np.gradient(x, s)
    assert speed.argmax() == 50  # bell-shaped, peak at mid-movement
    assert speed.max() == pytest.approx(1.875, rel=1e-3)  # 15/8, the known peak of the normalised profile


def test_schedule_is_centre_out_centre_with_phases():
    layout = resolve_layout("circle8")
    arm = ArmGeometry()
    timing = Timing(pause_s=0.5, out_s=1.0, hold_s=0.2, back_s=1.0)
    s = build_schedule(layout, 0.9, arm, timing, target_order=[1, 2])
    assert len(s) == 2 * 270 + 50
    centre = np.array([0.32, 0.0, 0.9 - arm.shoulder_height_m])
    np.testing.assert_allclose(s.point_pos_m[0], centre)
    np.testing.assert_allclose(s.point_pos_m[-1], centre)
    out_end = 50 + 100 - 1
    np.testing.assert_allclose(s.point_pos_m[out_end], centre + np.array([0.25, 0, 0]), atol=1e-12)
    assert list(np.unique(s.phase[:270])) == sorted([PHASE_PAUSE, PHASE_OUT, PHASE_HOLD, PHASE_BACK])
    assert set(s.target_id[s.phase == PHASE_PAUSE]) == {0}
    # straight path: every point lies on the centre-target segment
    out = s.point_pos_m[s.phase == PHASE_OUT][:100] - centre
    assert np.allclose(out[:, 1:], 0)


def test_constant_speed_profile():
    s = build_schedule(resolve_layout("circle8"), 0.9, ArmGeometry(), Timing(profile="constant"), [1])
    speeds = np.linalg.norm(s.point_vel_m_s[s.phase == PHASE_OUT][5:-5], axis=1)
    assert np.allclose(speeds, 0.25, rtol=1e-6)


def test_unreachable_height_is_refused_with_the_allowed_range():
    layout = resolve_layout("circle8")
    with pytest.raises(UnreachableLayoutError, match="beyond the reach"):
        check_reachable(layout, 0.3, ArmGeometry())
    low, high = reachable_desk_heights(layout, ArmGeometry())
    assert low <= 0.75 and high >= 1.05
