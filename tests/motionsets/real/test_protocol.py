"""UE_ADL protocol geometry: points on the table, at the arm's reach, start posture reproduced by FK."""

import numpy as np
import pytest
from ue_adl_files import real_ue_adl_dir

from motionsets import conventions as cv
from motionsets.real import protocol as pr
from motionsets.real import ue_adl


def test_targets_lie_on_the_table_at_the_reach():
    t = pr.protocol_targets(0.30, 0.25, 0.18, 0.30)
    for p in (t.start_m, t.forward_m, t.across_m):
        assert p[2] == pytest.approx(-0.30)
    # forward: elbow at 4 deg -> reach = sqrt(l1^2 + l2^2 + 2 l1 l2 cos 4deg); horizontal = sqrt(R^2 - h^2)
    r = np.sqrt(0.30**2 + 0.43**2 + 2 * 0.30 * 0.43 * np.cos(np.radians(4.0)))
    assert t.forward_m == pytest.approx((np.sqrt(r**2 - 0.09), 0.0, -0.30))
    az = np.degrees(np.arctan2(t.across_m[1], t.across_m[0]))
    assert az == pytest.approx(22.0)  # medial (+y for the right arm)
    assert np.linalg.norm(t.forward_m) > np.linalg.norm(t.start_m)


@pytest.mark.parametrize("azimuth", [0.0, -55.0, 30.0])
def test_start_posture_puts_the_fingertip_on_the_start_point(azimuth):
    t = pr.protocol_targets(0.31, 0.25, 0.19, 0.28, start_azimuth_deg=azimuth)
    angles = {c: np.array([v]) for c, v in t.start_angles_deg.items()}
    tip = cv.fingertip_position(angles, 0.31, 0.25, 0.19)[0]
    np.testing.assert_allclose(tip, t.start_m, atol=1e-12)
    assert np.degrees(np.arctan2(t.start_m[1], t.start_m[0])) == pytest.approx(azimuth)
    assert t.start_angles_deg["elbow_flexion_deg"] == 70.0


def test_out_of_reach_table_is_refused():
    with pytest.raises(ValueError, match="beyond the reach"):
        pr.protocol_targets(0.30, 0.25, 0.18, 0.80)


def test_subject_targets_use_the_measured_arm(fake_db):
    root, _, _ = fake_db
    info = ue_adl.read_subjects(root)["XYZ901"]
    t = pr.targets_for_subject(info, side="left")
    assert (t.upper_arm_m, t.forearm_m) == (pytest.approx(0.300), pytest.approx(0.240))
    assert t.table_below_shoulder_m == pytest.approx(0.34 * 1.70 + 0.45 - 0.74)
    assert t.subject == "XYZ901"


@pytest.mark.skipif(real_ue_adl_dir() is None, reason="UE_ADLdatabase not present")
def test_constants_match_the_real_database():
    est = pr.estimate_from_real(ue_adl.import_ue_adl(real_ue_adl_dir()).episodes)
    assert est.n_subjects == 12
    assert est.start_elbow_deg == pytest.approx(pr.START_ELBOW_DEG, abs=0.5)
    assert est.forward_elbow_deg == pytest.approx(pr.FORWARD_ELBOW_DEG, abs=0.5)
    assert est.across_elbow_deg == pytest.approx(pr.ACROSS_ELBOW_DEG, abs=0.5)
    assert est.across_azimuth_deg == pytest.approx(pr.ACROSS_AZIMUTH_DEG, abs=0.5)


@pytest.mark.skipif(real_ue_adl_dir() is None, reason="UE_ADLdatabase not present")
def test_start_azimuth_constant_is_the_median_fit_of_the_real_database():
    result = ue_adl.import_ue_adl(real_ue_adl_dir())
    fits = pr.fit_start_azimuth(result.episodes, result.subjects)
    assert len(fits) == 12
    assert np.median([az for az, _ in fits.values()]) == pytest.approx(pr.START_AZIMUTH_DEG, abs=1.5)


@pytest.mark.skipif(real_ue_adl_dir() is None, reason="UE_ADLdatabase not present")
def test_start_posture_is_the_real_onset_posture_leaving_subjects_out():
    episodes = ue_adl.import_ue_adl(real_ue_adl_dir()).episodes
    posture, subjects = pr.estimate_start_posture(episodes)
    assert tuple(posture) == pr.START_POSTURE_CHANNELS
    if subjects == tuple(f"ADL{i:03d}" for i in range(1, 13)):  # the 12 of the module doc: its numbers
        assert posture == pytest.approx(
            {
                "shoulder_flexion_deg": 43.7,
                "shoulder_abduction_deg": 17.0,
                "shoulder_rotation_deg": -0.9,
                "elbow_flexion_deg": 69.7,
                "forearm_pronation_deg": 27.5,
            },
            abs=0.15,
        )
    left_out = subjects[0]
    without, others = pr.estimate_start_posture(episodes, exclude=(left_out,))
    assert others == subjects[1:]
    mine = [e for e in episodes if e.meta.subject != left_out]
    assert (without, others) == pr.estimate_start_posture(mine)
    with pytest.raises(ValueError, match="outside"):
        pr.estimate_start_posture(episodes, exclude=subjects)
