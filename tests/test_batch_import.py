"""Importing a dataset: a folder of BVH files in one command, a table of every file, and the checks that
keep a broken clip out (a joint that jumps, a stance foot that misses the ground). Public datasets are
used when present in the datasets cache folder (docs/results.md says where each comes from)."""

from __future__ import annotations

import csv
import dataclasses
import os
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import heavy_imports_of

from humanoid_rl.clips import main
from humanoid_rl.motion import (
    MAX_JOINT_SPEED,
    GaitParams,
    clip_report,
    generate_walk,
    load_clip,
    plausibility_problems,
    save_clip,
)
from humanoid_rl.motion.batch import import_folder, import_one
from humanoid_rl.motion.bvh import export_bvh
from humanoid_rl.motion.limbs import _level
from humanoid_rl.robot import load_robot_spec

DATASETS = Path(os.environ.get("HUMANOID_RL_DATASETS", Path.home() / ".cache" / "humanoid_rl" / "datasets"))


def _walk_file(spec, path: Path, cycles: int = 3) -> Path:
    """Our walk as a long take written as BVH: several cycles, starting and ending mid-stride."""
    one = generate_walk(spec, GaitParams())
    n = one.num_frames - 1
    step = one.root_pos[-1] - one.root_pos[0]
    q = np.concatenate([one.joint_pos[:n]] * cycles)
    root = np.concatenate([one.root_pos[:n] + k * step for k in range(cycles)])
    quat = np.tile(one.root_quat[:n], (cycles, 1))
    cut = slice(n // 3, len(root) - n // 5)
    take = dataclasses.replace(one, loop="none", root_pos=root[cut], root_quat=quat[cut], joint_pos=q[cut])
    export_bvh(take, spec, path)
    return path


def test_a_foot_pointing_straight_down_keeps_its_heading():
    """At toe-off a source's ankle-to-toe line can pass the vertical. Levelled about the pelvis's lateral
    axis, the foot's forward axis turns smoothly through it; about its own horizontal normal it turned
    half a turn in one frame (the ankle then jumped to its limit: 40 rad/s on real walks)."""
    elevation = np.radians(np.linspace(-60, -120, 61))  # down and forward, through straight down, to down and back
    d = np.stack([np.cos(elevation), np.full_like(elevation, 0.02), np.sin(elevation)], -1)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    left = np.tile([0.0, 1.0, 0.0], (len(d), 1))
    foot = _level(d, np.radians(40.0), left)
    step = np.degrees(np.arccos(np.clip((foot[1:] * foot[:-1]).sum(-1), -1, 1)))
    assert step.max() < 1.5  # one degree of source per frame: about one degree of foot
    turned = np.degrees(np.arcsin(np.clip(foot[:, 2], -1, 1))) - np.degrees(elevation)
    assert np.allclose(turned[:20], 40.0, atol=1.0)  # well away from the vertical: up by the stance pitch


def test_a_joint_that_jumps_is_refused(spec):
    clip = generate_walk(spec, GaitParams())
    assert plausibility_problems(clip_report(clip, spec)) == []
    q = clip.joint_pos.copy()
    k = clip.joint_names.index(spec.joint("right_hip_pitch"))
    q[20:26, k] -= 0.6  # the leg swings up for six frames and back: 36 rad/s at 60 fps
    problems = plausibility_problems(clip_report(dataclasses.replace(clip, joint_pos=q), spec))
    assert any(f"between two frames (<= {MAX_JOINT_SPEED['walk']:g})" in p for p in problems), problems
    report = clip_report(clip, spec) | {"max_stance_error_mm": 85.0}  # an import whose planted foot missed
    assert any("misses the ground by 85.0 mm" in p for p in plausibility_problems(report))


def test_an_interrupted_write_leaves_no_clip(tmp_path, spec, monkeypatch):
    clip = generate_walk(spec, GaitParams())
    out = tmp_path / "walk.txt"

    def broken(self, text):
        Path.write_bytes(self, text[: len(text) // 2].encode())
        raise KeyboardInterrupt

    monkeypatch.setattr(Path, "write_text", broken)
    with pytest.raises(KeyboardInterrupt):
        save_clip(clip, out)
    monkeypatch.undo()
    assert list(tmp_path.iterdir()) == []  # neither the clip nor its half-written temporary


def test_a_folder_imports_in_one_command_with_a_row_for_every_file(tmp_path, spec, capsys):
    data = tmp_path / "dataset"
    (data / "sub").mkdir(parents=True)
    _walk_file(spec, data / "walk_a.bvh")
    _walk_file(spec, data / "sub" / "walk_b.bvh", cycles=4)
    (data / "truncated.bvh").write_text((data / "walk_a.bvh").read_text()[:3000])  # cut mid-hierarchy
    (data / "notes.txt").write_text("not motion")  # not a .bvh: not a row
    out = tmp_path / "clips"
    assert main(["import-bvh", str(data), "--out", str(out), "--jobs", "2"]) == 0
    said = capsys.readouterr().out
    assert "3 files onto humanoid16: 2 plausible, 1 refused, 0 failed" in said
    rows = {Path(r["source"]).name: r for r in csv.DictReader(open(out / "import.csv"))}
    assert set(rows) == {"walk_a.bvh", "walk_b.bvh", "truncated.bvh"}
    assert rows["truncated.bvh"]["verdict"] == "refused" and "truncated.bvh" not in rows["truncated.bvh"]["reason"]
    for name in ("walk_a", "walk_b"):
        row = rows[f"{name}.bvh"]
        assert row["verdict"] == "plausible" and row["clip"] == f"{name}.txt", row
        assert (row["up"], row["units"]) == ("+y", "cm")
        assert float(row["speed_m_s"]) == pytest.approx(GaitParams().speed, rel=0.15)
        assert float(row["max_joint_speed_rad_s"]) <= MAX_JOINT_SPEED["walk"]
        assert plausibility_problems(clip_report(load_clip(out / row["clip"]), spec)) == []
    written = ["best.png", "import.csv", "import.md", "import.png", "walk_a.txt", "walk_b.txt", "worst.png"]
    assert sorted(p.name for p in out.iterdir()) == written  # the clips, the table and its pictures
    table = (out / "import.md").read_text()
    assert "2 plausible, 1 refused" in table
    assert table.count("\n| ") == 2 + 3  # the header, its rule and a row per file

    # a family config from the batch: the clip nearest each speed, each once, with the stand
    config = tmp_path / "conf" / "mine.yaml"
    argv = ["family", str(out), "--speeds", "0.3", "0.5", "--stand", "clips/stand.txt", "--out", str(config)]
    assert main(argv) == 0
    family = yaml.safe_load(config.read_text())
    assert [m["speed"] for m in family["family"]][0] == 0.0 and family["stand_fraction"] == 0.1
    members = family["family"][1:]
    assert sorted(Path(m["path"]).name for m in members) == ["walk_a.txt", "walk_b.txt"]
    for m in members:
        assert m["speed"] == pytest.approx(float(rows[Path(m["path"]).stem + ".bvh"]["speed_m_s"]), abs=1e-3)
    with pytest.raises(SystemExit):  # three speeds from two clips
        main(["family", str(out), "--speeds", "0.3", "0.5", "0.7", "--out", str(config)])
    assert "fewer than the 3 speeds" in capsys.readouterr().err


def test_a_file_that_breaks_the_importer_is_a_row(tmp_path, spec, monkeypatch):
    path = _walk_file(spec, tmp_path / "walk.bvh")

    def broken(*args, **kwargs):
        raise IndexError("index 7 is out of bounds")

    monkeypatch.setattr("humanoid_rl.motion.bvh.import_bvh", broken)
    row = import_one(path, spec, tmp_path, "walk.txt")
    assert (row.verdict, row.reason) == ("failed", "IndexError: index 7 is out of bounds")
    assert not (tmp_path / "walk.txt").exists()


PUBLIC = {  # folder in the datasets cache: where its walks come from (docs/results.md)
    "bandai1": "Bandai-Namco-Research-Motiondataset, dataset-1, every dataset-1_walk_*.bvh",
    "xia": "Xia et al. 2015 style walks, as DeepMotionEditing/deep-motion-editing style_transfer/data/xia_test",
}


@pytest.mark.parametrize("robot", ["humanoid16", "g1"])
@pytest.mark.parametrize("folder", list(PUBLIC))
def test_public_walks_import_without_a_broken_clip(tmp_path, folder, robot):
    files = sorted((DATASETS / folder).glob("*.bvh"))
    if not files:
        pytest.skip(f"{DATASETS / folder} has no .bvh files ({PUBLIC[folder]})")
    rows = import_folder([str(p) for p in files[:4]], robot, tmp_path, jobs=2, progress=False)
    assert not [r for r in rows if r.verdict == "failed"], rows  # the importer never breaks on them
    spec = load_robot_spec(robot)
    for r in rows:
        if r.verdict == "plausible":  # and nothing it lets through has a joint that jumps
            report = clip_report(load_clip(tmp_path / r.clip), spec)
            assert report["max_joint_speed_rad_s"] <= MAX_JOINT_SPEED["walk"] and report["lowest_sole_point_m"] >= -1e-6
    assert any(r.verdict == "plausible" for r in rows), [(r.source, r.reason) for r in rows]  # not all refused


def test_the_importers_workers_run_without_torch(tmp_path, spec):
    """Each of a batch import's workers is a fresh interpreter: the BVH importer and the clip checks run
    on numpy, and loading torch (or the simulator) would add seconds to every worker's start."""
    path = _walk_file(spec, tmp_path / "walk.bvh")
    code = (
        "from pathlib import Path; import humanoid_rl.clips; from humanoid_rl.motion.batch import import_one; "
        f"import_one(Path({str(path)!r}), 'humanoid16', Path({str(tmp_path)!r}), 'walk.txt')"
    )
    assert heavy_imports_of(code) == []
    assert (tmp_path / "walk.txt").is_file()  # the import ran to its end
