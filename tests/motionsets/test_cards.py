"""Dataset cards: rendered from the data, reviewed against it (numbers, sections, front matter, figures)."""

from __future__ import annotations

from datetime import UTC, datetime

import numpy as np
import pytest
import yaml

import motionsets
from motionsets import cards
from motionsets.cards.stats import compute_stats, count_runs, tracking_error_m
from motionsets.channels import COMMON_CHANNELS, SYNTHETIC_CHANNELS, specs
from motionsets.episode import Episode
from motionsets.publish import publish_dataset
from schemas import CardFrontMatter, EpisodeMeta, Provenance, SourceInfo


def synthetic_episode(i: int, T: int = 240) -> Episode:
    """A centre-out-centre-like episode: pause (target 0), reach to target 1 + i % 2, pause, reach to 3."""
    rng = np.random.default_rng(i)
    t = np.arange(T) / 100.0
    ch: dict[str, np.ndarray] = {"time_s": t}
    for k, name in enumerate(SYNTHETIC_CHANNELS[1:8]):
        ch[name] = 20.0 * np.sin(2 * np.pi * t / 2.4 + k) + 10.0 * k + rng.normal(0, 0.3, T)
    target = np.zeros(T, np.int64)
    target[40:120] = 1 + i % 2
    target[150:230] = 3
    ch["target_id"] = target
    ch["phase"] = np.where(target > 0, 1, 0).astype(np.int64)
    point = np.stack([0.3 + 0.1 * np.cos(t), 0.1 * np.sin(t), np.full(T, -0.2)], axis=1)
    ch["point_pos_m"] = point
    ch["fingertip_pos_m"] = point + rng.normal(0, 0.01, (T, 3))
    ch["action"] = rng.uniform(-1, 1, (T, 7)).astype(np.float32)
    meta = EpisodeMeta(episode_id=f"ep{i:03d}", task="circle8", source="synthetic", side="right")
    return Episode(meta=meta, channels=ch)


def real_episode(i: int, subject: str, task: str, T: int = 150) -> Episode:
    rng = np.random.default_rng(100 + i)
    t = np.arange(T) / 100.0
    ch = {"time_s": t}
    for k, name in enumerate(COMMON_CHANNELS[1:]):
        ch[name] = 15.0 * np.cos(2 * np.pi * t / 1.5 + k) + 5.0 * k + rng.normal(0, 0.2, T)
    meta = EpisodeMeta(
        episode_id=f"{subject}_{task}_{i}", task=task, subject=subject, side="right", trial=i, source="real"
    )
    return Episode(meta=meta, channels=ch)


def provenance(**kw) -> Provenance:
    return Provenance(
        command="python -m generators.reaching --height 0.9 --seed 0",
        seeds=[0, 1, 2],
        created_utc=datetime(2026, 1, 1, tzinfo=UTC),
        code_revision="0123abc",
        package_versions={"numpy": np.__version__},
        **kw,
    )


@pytest.fixture(scope="module")
def synthetic_ds(tmp_path_factory):
    eps = [synthetic_episode(i) for i in range(3)]
    path = publish_dataset(
        "reaching-circle8-h0.90",
        "1.0.0",
        eps,
        specs(SYNTHETIC_CHANNELS),
        provenance(),
        variation={"desk_height_m": 0.9, "layout": "circle8"},
        description="Tiny synthetic test data.",
        splits={"train": ["ep000", "ep001"], "test": ["ep002"]},
        root=tmp_path_factory.mktemp("data"),
    )
    return motionsets.load(path)


@pytest.fixture(scope="module")
def real_ds(tmp_path_factory):
    eps = [real_episode(0, "S01", "drink"), real_episode(1, "S01", "comb"), real_episode(2, "S02", "drink")]
    prov = provenance(
        source=SourceInfo(
            name="UE_ADLdatabase",
            url="https://example.org/ue_adl",
            license="CC-BY-4.0",
            citation="Some et al. 2020",
        )
    )
    path = publish_dataset(
        "ue-adl-test",
        "1.0.0",
        eps,
        specs(COMMON_CHANNELS),
        prov,
        description="Tiny real test data.",
        root=tmp_path_factory.mktemp("data"),
    )
    return motionsets.load(path)


# ------------------------------------------------------------------------------------------ statistics


def test_count_runs_and_tracking_error_by_hand():
    assert count_runs(np.array([0, 1, 1, 0, 1], bool)) == 2
    assert count_runs(np.array([1, 1, 1], bool)) == 1
    assert count_runs(np.array([], bool)) == 0
    err = tracking_error_m(np.array([[0.0, 0, 0], [1, 1, 1]]), np.array([[3.0, 4, 0], [1, 1, 1]]))
    np.testing.assert_allclose(err, [5.0, 0.0])


def test_stats_group_frames_by_target_channel():
    t = np.arange(6) / 10.0
    angle = np.array([0.0, 1, 2, 3, 4, 5])
    ch = {
        "time_s": t,
        "target_id": np.array([0, 1, 1, 0, 2, 2]),
        "fingertip_pos_m": np.zeros((6, 3)),
        "point_pos_m": np.tile([0.0, 0.03, 0.04], (6, 1)),
    }
    for name in SYNTHETIC_CHANNELS[1:8]:
        ch[name] = angle
    ep = Episode(meta=EpisodeMeta(episode_id="e", task="circle8", source="synthetic"), channels=ch)
    s = compute_stats([ep])
    assert s.group_by == "target"
    assert s.sample_rate_hz == pytest.approx(10.0)
    by = {g.key: g for g in s.groups}
    assert by["target-1"].n_frames == 2 and by["target-1"].duration_s == pytest.approx(0.2)
    assert by["target-1"].angles["elbow_flexion_deg"].mean == pytest.approx(1.5)
    assert (
        by["target-2"].angles["elbow_flexion_deg"].min,
        by["target-2"].angles["elbow_flexion_deg"].max,
    ) == (4, 5)
    assert by["target-0"].n_movements == 2  # the pauses at frames 0 and 3
    assert s.overall.n_movements == 2  # the reaches to targets 1 and 2
    assert by["target-2"].tracking_error_cm.mean == pytest.approx(5.0)  # |(0, 3, 4)| cm


# ------------------------------------------------------------------------------------------ render


def test_rendered_card_has_schema_front_matter_sections_numbers_and_figures(synthetic_ds):
    path = synthetic_ds.path / "card.md"  # publish_dataset rendered it
    text = path.read_text()
    fm, _, _ = cards.split_front_matter(text)
    fm = CardFrontMatter.model_validate(fm)
    assert (fm.dataset_id, fm.version, fm.license, fm.size_categories) == (
        "reaching-circle8-h0.90",
        "1.0.0",
        "mit",
        ["n<1K"],
    )
    for name in cards.REQUIRED_SECTIONS:
        assert f"\n## {name}\n" in text
    assert "python -m generators.reaching --height 0.9 --seed 0" in text  # how to remake it
    assert "Biomimetics 2023" in text and "Limitations" in text and "Synthetic" in text
    stats = compute_stats(synthetic_ds.episodes)
    t1 = next(g for g in stats.groups if g.key == "target-1")
    assert t1.n_frames == 2 * 80  # episodes 0 and 2 reach target 1 for 80 frames each
    row = f"| target 1 | 2 | 2 | 160 | 1.60 | {t1.tracking_error_cm.mean:.2f} | {t1.tracking_error_cm.max:.2f} |"
    assert row in text
    mean = t1.angles["elbow_flexion_deg"].mean
    assert f"| target 1 | `elbow_flexion_deg` | {mean:.2f} |" in text
    for key in ("target-1", "target-2", "target-3"):
        png = synthetic_ds.path / "figures" / f"joint_angles_{key}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"](figures/joint_angles_{key}.png)" in text
    assert not (synthetic_ds.path / "figures" / "joint_angles_target-0.png").exists()  # the pauses get none
    # the card and its figures are in the manifest's checksums
    assert {"card.md", "figures/joint_angles_target-1.png"} <= set(synthetic_ds.manifest.files)


def test_render_is_byte_reproducible(synthetic_ds, tmp_path):
    a = cards.render(synthetic_ds, tmp_path / "a")
    b = cards.render(synthetic_ds, tmp_path / "b")
    assert a.read_bytes() == b.read_bytes()
    for png in (tmp_path / "a" / "figures").iterdir():
        assert png.read_bytes() == (tmp_path / "b" / "figures" / png.name).read_bytes()


def test_real_card_groups_by_task_lists_subjects_and_cites_the_source(real_ds):
    text = (real_ds.path / "card.md").read_text()
    assert "grouped by the episodes' `task`" in text
    assert "| comb | 1 | 150 | 1.50 |" in text and "| drink | 2 | 300 | 3.00 |" in text
    assert "### Per subject" in text and "| S01 | 2 | 300 | 3.00 |" in text
    assert "tracking error" not in text.lower()  # no positions in real data
    assert "Data source: UE_ADLdatabase" in text and "Some et al. 2020" in text
    assert "real human motion capture from UE_ADLdatabase" in text
    assert (real_ds.path / "figures" / "joint_angles_task-drink.png").exists()
    assert cards.review(real_ds.path / "card.md") == []


# ------------------------------------------------------------------------------------------ review


def test_fresh_card_reviews_clean(synthetic_ds):
    assert cards.review(synthetic_ds.path / "card.md") == []


def _edited_copy(ds, tmp_path, edit):
    """A copy of the dataset's card, edited, with the figures beside it; reviewed against ``ds``."""
    out = tmp_path / "edited"
    card = cards.render(ds, out)
    card.write_text(edit(card.read_text()))
    return card


def test_hand_edited_number_is_flagged(synthetic_ds, tmp_path):
    stats = compute_stats(synthetic_ds.episodes)
    t1 = next(g for g in stats.groups if g.key == "target-1")
    true = f"{t1.angles['elbow_flexion_deg'].mean:.2f}"
    old = f"| target 1 | `elbow_flexion_deg` | {true} |"
    card = _edited_copy(
        synthetic_ds, tmp_path, lambda s: s.replace(old, "| target 1 | `elbow_flexion_deg` | 99.99 |")
    )
    problems = cards.review(card, dataset=synthetic_ds)
    assert len(problems) == 1, problems
    assert "99.99 (data: " + true + ")" in problems[0] and "Statistics" in problems[0]


def test_edited_count_in_prose_is_flagged_but_reworded_prose_is_not(synthetic_ds, tmp_path):
    def edit(s):
        s = s.replace("3 episodes, 720 frames", "4 episodes, 720 frames")
        return s.replace("Remake it, byte for byte, with:", "To rebuild it exactly, run:")

    card = _edited_copy(synthetic_ds, tmp_path, edit)
    problems = cards.review(card, dataset=synthetic_ds)
    assert len(problems) == 1, problems
    assert "4 (data: 3)" in problems[0] and "What it is" in problems[0]


def test_removed_section_is_flagged(synthetic_ds, tmp_path):
    def drop_limitations(s):
        head, rest = s.split("## Limitations\n", 1)
        return head + "## License\n" + rest.split("## License\n", 1)[1]

    card = _edited_copy(synthetic_ds, tmp_path, drop_limitations)
    problems = cards.review(card, dataset=synthetic_ds)
    assert problems == [f"{card}: missing section '## Limitations'"]


def test_bad_front_matter_and_missing_figure_are_flagged(synthetic_ds, tmp_path):
    def edit(s):
        s = s.replace("license: mit\n", "").replace("- n<1K\n", "- 1K<n<10K\n")
        return s

    card = _edited_copy(synthetic_ds, tmp_path, edit)
    (card.parent / "figures" / "joint_angles_target-2.png").unlink()
    problems = cards.review(card, dataset=synthetic_ds)
    text = "\n".join(problems)
    assert "front matter: license: Field required" in text
    assert "size_categories is ['1K<n<10K'], the dataset gives ['n<1K']" in text
    assert "figure figures/joint_angles_target-2.png does not exist" in text


def test_card_without_front_matter_is_one_problem(tmp_path):
    card = tmp_path / "card.md"
    card.write_text("# no front matter\n")
    assert cards.review(card) == [f"{card}: no YAML front matter (the card must start with a line '---')"]
    # a MotionsetsError: the CLI prints it without a traceback
    with pytest.raises(motionsets.MotionsetsError, match="no YAML front matter"):
        cards.split_front_matter(card.read_text(), str(card))


def test_review_finds_the_dataset_from_the_front_matter(synthetic_ds, tmp_path, monkeypatch):
    monkeypatch.setenv("MOTIONSETS_DATA_ROOT", str(synthetic_ds.path.parent.parent))
    card = cards.render(synthetic_ds, tmp_path / "elsewhere")
    assert cards.review(card) == []
    fm = yaml.safe_load(card.read_text().split("---\n")[1])
    assert fm["dataset_id"] == "reaching-circle8-h0.90"


def test_number_tokens_agree_to_the_precision_the_card_shows():
    assert cards.same_number("65.4341", "65.43411600299002") and cards.same_number("75", "75.0")
    assert cards.same_number("1.2e+06", "1200000") and cards.same_number("-0.00", "0.00")
    assert not cards.same_number("1.60", "1.61") and not cards.same_number("3", "4")


def test_reformatted_and_reordered_numbers_of_the_data_review_clean(synthetic_ds, tmp_path):
    """A card of an older template (other precision, other row order) is fine while its numbers are right."""

    def edit(s):
        s = s.replace("720 frames (7.20 s)", "720 frames (7.2 s)")
        a, b = "| train | 2 |\n", "| test | 1 |\n"
        return s.replace(a + b, b + a)

    card = _edited_copy(synthetic_ds, tmp_path, edit)
    assert "(7.2 s)" in card.read_text() and "| test | 1 |\n| train | 2 |" in card.read_text()
    assert cards.review(card, dataset=synthetic_ds) == []


def test_card_hdf5_layout_names_the_attributes_the_file_has(synthetic_ds):
    import h5py

    text = (synthetic_ds.path / "card.md").read_text()
    section = text.split("## HDF5 layout\n", 1)[1].split("\n## ", 1)[0]
    with h5py.File(synthetic_ds.path / "data.h5", "r") as f:
        group = f["episodes"]["ep000"]
        names = [*f.attrs, *group.attrs, *group["elbow_flexion_deg"].attrs]
    assert names and all(name in section for name in names), (names, section)
    assert synthetic_ds.manifest.files["data.h5"].sha256 in section


def test_hash_digits_read_as_huge_exponents_do_not_crash_the_comparison():
    from motionsets.cards import same_number

    assert same_number("5e409", "5e409")
    assert not same_number("5e409", "6e409")


def test_a_dataset_without_angle_channels_gets_a_card_without_figures(tmp_path):
    from schemas import ChannelSpec

    t = np.arange(50) / 100.0
    episodes = [
        Episode(
            meta=EpisodeMeta(episode_id=f"ep{i}", task="reach", source="real", subject="S1"),
            channels={"time_s": t, "hand_speed_m_s": np.abs(np.sin(t + i))},
        )
        for i in range(2)
    ]
    channels = [*specs(["time_s"]), ChannelSpec(name="hand_speed_m_s", unit="m/s", description="hand speed")]
    path = publish_dataset("speeds", "1.0.0", episodes, channels, provenance(), root=tmp_path)
    assert (path / "card.md").is_file() and not list((path / "figures").glob("*.png"))
    assert cards.review(path / "card.md") == []
