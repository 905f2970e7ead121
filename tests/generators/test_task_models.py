"""Validation of the task's models: one error listing every problem."""

import pytest
from pydantic import ValidationError

from schemas.layout import ArmGeometry, TargetLayout, Timing
from schemas.task import TaskVariation


def test_variation_lists_every_inverted_range():
    with pytest.raises(ValidationError) as info:
        TaskVariation(desk_height_m=(1.1, 0.7), arm_scale=(1.2, 0.8))
    text = str(info.value)
    assert "desk_height_m" in text and "arm_scale" in text


def test_layout_needs_targets_and_a_valid_name():
    with pytest.raises(ValidationError) as info:
        TargetLayout(name="Bad Name!", targets=())
    text = str(info.value)
    assert "name" in text and "targets" in text


def test_arm_rejects_implausible_lengths_and_unknown_fields():
    with pytest.raises(ValidationError) as info:
        ArmGeometry(upper_arm_m=2.0, wingspan_m=3)
    text = str(info.value)
    assert "upper_arm_m" in text and "wingspan_m" in text


def test_timing_total():
    assert Timing(pause_s=0.5, out_s=1.0, hold_s=0.2, back_s=1.0).per_target_s == pytest.approx(2.7)
