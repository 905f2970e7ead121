"""The UE_ADL importer: on files written here (new subjects), bad input, and the real database when present."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from ue_adl_files import HEADER, REPO, real_ue_adl_dir, trial_curves, write_table, write_trial

from motionsets import MotionsetsError
from motionsets.real import RealDataImportError, ue_adl


def test_subject_table_is_read_in_metres(fake_db):
    root, subjects, _ = fake_db
    table = ue_adl.read_subjects(root)
    assert sorted(table) == subjects  # the planned row without measurements is skipped
    s = table["XYZ901"]
    assert s.height_m == 1.70 and s.mass_kg == 60.0
    assert s.upper_arm_m("left") == pytest.approx(0.300) and s.forearm_m("left") == pytest.approx(0.240)
    assert s.upper_arm_m("right") == pytest.approx(0.305) and s.forearm_m("right") == pytest.approx(0.245)
    assert s.start_hand == "right" and table["XYZ902"].start_hand == "left"
    assert s.task_order == ["reach_forward", "reach_across", "drink", "comb_hair"]


def test_import_of_new_subjects_gives_episodes_with_metadata(fake_db):
    root, _, _ = fake_db
    result = ue_adl.import_ue_adl(root)
    assert result.problems == []
    assert len(result.episodes) == 6 * 2 * 2 * 3
    ep = next(e for e in result.episodes if e.meta.episode_id == "XYZ902_AL3")
    assert (ep.meta.subject, ep.meta.task, ep.meta.side, ep.meta.trial, ep.meta.source) == (
        "XYZ902",
        "reach_across",
        "left",
        3,
        "real",
    )
    raw = np.loadtxt(root / "XYZ902" / "XYZ902AL3angles.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(ep["elbow_flexion_deg"], raw[:, 7])
    np.testing.assert_array_equal(ep["shoulder_abduction_deg"], raw[:, 4])
    np.testing.assert_allclose(ep["time_s"][:3], [0.0, 0.01, 0.02])
    assert result.counts()["XYZ903"] == {"AL": 3, "AR": 3, "FL": 3, "FR": 3}


def test_opposite_sign_subject_is_found_from_the_data_and_corrected(fake_db):
    root, _, flipped = fake_db
    result = ue_adl.import_ue_adl(root, anomalies="correct")
    found = {(a.subject, a.channel, None if a.tasks is None else tuple(a.tasks)) for a in result.anomalies}
    assert found == {
        (flipped, "shoulder_flexion_deg", None),
        (flipped, "forearm_pronation_deg", None),
        ("XYZ905", "shoulder_rotation_deg", ("reach_across",)),  # flipped in one task only
    }
    ep = next(e for e in result.episodes if e.meta.episode_id == f"{flipped}_FR1")
    raw = np.loadtxt(root / flipped / f"{flipped}FR1angles.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(ep["shoulder_flexion_deg"], -raw[:, 5])  # corrected to the majority's sign
    assert ep.meta.extra["sign_corrected"] == "forearm_pronation_deg,shoulder_flexion_deg"
    across = next(e for e in result.episodes if e.meta.episode_id == "XYZ905_AL2")
    forward = next(e for e in result.episodes if e.meta.episode_id == "XYZ905_FL2")
    raw_a = np.loadtxt(root / "XYZ905" / "XYZ905AL2angles.csv", delimiter=",", skiprows=1)
    raw_f = np.loadtxt(root / "XYZ905" / "XYZ905FL2angles.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(across["shoulder_rotation_deg"], -raw_a[:, 6])
    np.testing.assert_array_equal(forward["shoulder_rotation_deg"], raw_f[:, 6])
    assert "sign_corrected" not in forward.meta.extra
    kept = ue_adl.import_ue_adl(root, anomalies="keep")
    ep = next(e for e in kept.episodes if e.meta.episode_id == f"{flipped}_FR1")
    np.testing.assert_array_equal(ep["shoulder_flexion_deg"], raw[:, 5])
    assert "sign_anomaly" in ep.meta.extra
    dropped = ue_adl.import_ue_adl(root, anomalies="drop")
    assert {flipped, "XYZ905"}.isdisjoint({e.meta.subject for e in dropped.episodes})


def test_bad_files_are_reported_with_file_and_line_and_the_rest_is_imported(fake_db):
    root, _, _ = fake_db
    rng = np.random.default_rng(0)
    # missing column
    write_trial(
        root / "XYZ901" / "XYZ901FR9angles.csv", trial_curves("F", 20, rng)[:, :10], header=HEADER[:10]
    )
    # subject missing from the table
    write_trial(root / "XYZ950" / "XYZ950FR1angles.csv", trial_curves("F", 20, rng))
    # non-numeric cell on data row 4 (file line 5)
    bad = root / "XYZ902" / "XYZ902FR9angles.csv"
    write_trial(bad, trial_curves("F", 20, rng))
    lines = bad.read_text().splitlines()
    cells = lines[4].split(",")
    cells[7] = "n/a"
    lines[4] = ",".join(cells)
    bad.write_text("\n".join(lines) + "\n")
    # empty trial: header only
    write_trial(root / "XYZ903" / "XYZ903AR9angles.csv", np.zeros((0, 11)))
    result = ue_adl.import_ue_adl(root)
    messages = [str(p) for p in result.problems]
    assert len(result.episodes) == 72  # every good file still imported
    assert any(
        "XYZ901FR9angles.csv:1: missing column(s) ['wrist radial-ulnar deviation']" in m for m in messages
    )
    assert any("XYZ950FR1angles.csv: subject XYZ950 is not in ADLinfo.xlsx" in m for m in messages)
    assert any(
        "XYZ902FR9angles.csv:5: column 'elbow flexion-extension': non-numeric value 'n/a'" in m
        for m in messages
    )
    assert any("XYZ903AR9angles.csv: empty trial" in m for m in messages)
    with pytest.raises(RealDataImportError, match=r"XYZ902FR9angles.csv:5"):
        ue_adl.read_trial(bad, ue_adl.read_subjects(root))


def test_bad_subject_row_names_the_excel_row(tmp_path):
    write_table(
        tmp_path / "ADLinfo.xlsx",
        ["XYZ901"],
        extra_rows=[["XYZ902", 30, "M", "tall", 70, "No", "No", 1, 300, 250, 300, 250, "R"]],
    )
    with pytest.raises(RealDataImportError, match=r"ADLinfo.xlsx:3: subject XYZ902: height_m: not a number"):
        ue_adl.read_subjects(tmp_path)
    problems = []
    assert list(ue_adl.read_subjects(tmp_path, problems)) == ["XYZ901"]
    assert len(problems) == 1


def test_run_publishes_the_dataset_with_licence_source_and_anomalies(fake_db, tmp_path):
    import motionsets

    root, _, flipped = fake_db
    path = ue_adl.run(ue_adl.UEADLConfig(real_dir=str(root), root=str(tmp_path / "data"), version="1.0.0"))
    ds = motionsets.load(path)
    m = ds.manifest
    assert (m.dataset_id, m.version, m.license, m.angle_convention) == ("ue-adl", "1.0.0", "MIT", "ue-adl-v1")
    assert m.provenance.source.license == "MIT"
    assert "github.com/MiaH-kin/UE_ADLdatabase" in m.provenance.source.url
    assert m.counts.n_episodes == 72
    assert [a["subject"] for a in m.variation["convention_anomalies"]] == [flipped, flipped, "XYZ905"]
    assert "negated" in m.description
    assert m.variation["subjects"]["XYZ901"]["right_upper_arm_m"] == pytest.approx(0.305)
    assert len(ds.filter(subject="XYZ901", task="reach_forward", side="right").episodes) == 3
    with pytest.raises(motionsets.DatasetExistsError):
        ue_adl.run(ue_adl.UEADLConfig(real_dir=str(root), root=str(tmp_path / "data"), version="1.0.0"))


def test_cli_writes_the_dataset(fake_db, tmp_path, capsys):
    root, _, _ = fake_db
    rc = ue_adl.main(["--real-dir", str(root), "--root", str(tmp_path / "d"), "--version", "1.0.0"])
    assert rc == 0
    out = capsys.readouterr().out
    assert "wrote" in out and "72 episodes" in out and "anomaly: XYZ904 shoulder_flexion_deg" in out


@pytest.mark.skipif(
    real_ue_adl_dir() is None, reason="UE_ADLdatabase not present (set MOTIONSETS_UE_ADL_DIR)"
)
def test_real_database_imports_completely_and_finds_the_opposite_sign_subject():
    result = ue_adl.import_ue_adl(real_ue_adl_dir())
    assert result.problems == []
    assert len(result.subjects) >= 12 and len(result.episodes) == 481
    assert len({e.meta.subject for e in result.episodes}) == 12
    flagged = {(a.subject, a.channel): a.tasks for a in result.anomalies}
    assert {a.subject for a in result.anomalies} == {"ADL009"}  # nobody else
    assert flagged[("ADL009", "shoulder_flexion_deg")] is None  # every task
    assert flagged[("ADL009", "forearm_pronation_deg")] is None
    assert flagged[("ADL009", "shoulder_rotation_deg")] == ["reach_across", "reach_forward"]
    right_reaches = [
        e
        for e in result.episodes
        if e.meta.side == "right" and e.meta.task in ("reach_forward", "reach_across")
    ]
    assert len(right_reaches) == 120
    # after correction every subject's forward reach raises the arm: flexion increases from onset to offset
    for e in right_reaches:
        if e.meta.task == "reach_forward":
            assert e["shoulder_flexion_deg"][-1] > e["shoulder_flexion_deg"][0], e.meta.episode_id


def _linked_copy(db: Path, where: Path) -> Path:
    """A database folder whose subject table and subject folders are symbolic links into ``db``."""
    where.mkdir()
    for item in sorted(db.iterdir()):
        if item.is_dir() or item.name == "ADLinfo.xlsx":
            (where / item.name).symlink_to(item.resolve(), target_is_directory=item.is_dir())
    return where


def test_subject_folders_that_are_symbolic_links_are_followed(fake_db, tmp_path):
    root, _, _ = fake_db
    direct = ue_adl.import_ue_adl(root)
    through_links = ue_adl.import_ue_adl(_linked_copy(root, tmp_path / "linked"))
    assert through_links.problems == [] and through_links.files_seen == 72
    assert [e.meta.episode_id for e in through_links.episodes] == [e.meta.episode_id for e in direct.episodes]
    assert through_links.input_sha256 == direct.input_sha256  # same files, same relative paths
    (root / "XYZ901" / "loop").symlink_to(root, target_is_directory=True)  # a link back up is not a way down
    looped = ue_adl.import_ue_adl(root)
    assert looped.problems == [] and looped.files_seen == 72


@pytest.mark.skipif(
    real_ue_adl_dir() is None, reason="UE_ADLdatabase not present (set MOTIONSETS_UE_ADL_DIR)"
)
def test_real_database_through_symbolic_links_imports_completely(tmp_path):
    result = ue_adl.import_ue_adl(_linked_copy(real_ue_adl_dir(), tmp_path / "linked"))
    assert result.problems == []
    assert len(result.episodes) == 481 and len({e.meta.subject for e in result.episodes}) == 12


def test_folder_without_trial_files_is_an_error_not_an_empty_import(tmp_path):
    write_table(tmp_path / "ADLinfo.xlsx", ["XYZ901"])  # the table alone is not a database
    with pytest.raises(ue_adl.NoTrialFilesError, match=r"no trial files .* point --real-dir") as err:
        ue_adl.import_ue_adl(tmp_path)
    assert isinstance(err.value, MotionsetsError)


@pytest.mark.parametrize("which", ["missing", "empty"])
def test_command_mistakes_exit_2_with_one_message(tmp_path, capsys, which):
    real_dir = tmp_path / "nowhere"
    if which == "empty":
        real_dir.mkdir()
    rc = ue_adl.main(["--real-dir", str(real_dir), "--root", str(tmp_path / "d")])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.startswith("python -m motionsets.real.ue_adl: error: ") and err.count("\n") == 1
    assert ("not found at" if which == "missing" else "no trial files") in err
    assert not (tmp_path / "d").exists()  # nothing published


def test_published_version_is_refused_before_the_import(fake_db, tmp_path, capsys):
    root, _, _ = fake_db
    args = ["--real-dir", str(root), "--root", str(tmp_path / "d")]
    assert ue_adl.main(args) == 0
    capsys.readouterr()
    assert ue_adl.main(args) == 2
    assert "is published and immutable" in capsys.readouterr().err


def test_module_runs_as_a_command_without_traceback(tmp_path):
    p = subprocess.run(
        [sys.executable, "-m", "motionsets.real.ue_adl", "--real-dir", str(tmp_path / "nowhere")],
        capture_output=True,
        text=True,
        check=False,
        cwd=REPO,
    )
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert p.stderr.startswith("python -m motionsets.real.ue_adl: error: UE_ADLdatabase not found")
