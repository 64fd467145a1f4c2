"""The steering test: a course of commands that change mid-episode, on the CPU."""

from __future__ import annotations

import json
import math

import pytest
from sims import COARSE_GROUND

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.evaluate import evaluate
from humanoid_rl.evaluation.course import load_course

SHIPPED = PROJECT_ROOT / "pretrained" / "ppo_walk.pt"
EVAL = {
    "episodes": 4,
    "seconds": 20.0,
    "command": [1.0, 0.0],
    "reset_mode": None,
    "seed": 0,
    "output": None,
    "course": "short",
}


@pytest.mark.duration(15)
def test_the_shipped_policy_turns_with_a_short_course(tmp_path):
    m = evaluate(str(SHIPPED), device="cpu", eval_cfg=dict(EVAL), output=tmp_path, changes=COARSE_GROUND)
    assert json.loads((tmp_path / "metrics.json").read_text()) == json.loads(json.dumps(m))
    for key in (
        "walking",
        "fall_rate",
        "mean_survival_s",
        "velocity_error",
        "heading_error_deg",
        "criteria",
        "episodes",
    ):
        assert key in m, key  # the walking test's shape
    assert m["course"] == "short" and m["seconds"] == 5.0 and len(m["segments"]) == 2
    straight, turn = m["segments"]
    assert straight["heading_deg"] == 0.0 and turn["heading_deg"] == 45.0
    assert turn["command"] == pytest.approx([math.cos(math.pi / 4), math.sin(math.pi / 4)])
    # the robot turns to the new command: after the settle time its heading error is small. The shipped
    # policy falls in 4 of 96 course episodes (docs/results.md), each in a turn; which of this
    # test's 4 episodes falls, if any, depends on the CPU's rounding, so one fall is allowed. On the
    # ground at its bump grid (2026-12-23) seed 0 had one fall, as on the 0.1 m ground, and seeds 1-3
    # none; the turn's heading error 5.8-9.0 degrees, settled in 0.66-0.80 s.
    assert m["fall_rate"] <= 0.25
    assert turn["heading_error_deg"] < 15.0 and turn["unsettled"] == 0.0
    assert 0.0 < turn["settle_s_mean"] < 3.0  # it takes a moment to turn 45 degrees
    assert m["mean_turn_settle_s"] == turn["settle_s_mean"]


def test_a_stop_counts_its_speed_and_no_heading(tmp_path):
    course = tmp_path / "stop.yaml"
    course.write_text("settle_s: 1.0\nsegments:\n  - {seconds: 2, speed: 1.0}\n  - {seconds: 2, speed: 0}\n")
    eval_cfg = {**EVAL, "episodes": 2, "course": str(course)}
    m = evaluate(str(SHIPPED), device="cpu", eval_cfg=eval_cfg, output=tmp_path / "out", changes=COARSE_GROUND)
    walk, stop = m["segments"]
    assert stop["command"] == [0.0, 0.0] and stop["heading_error_deg"] is None
    assert (
        stop["velocity_error"] is not None and stop["velocity_error"] > 0.1
    )  # this policy walks on at its clip's speed
    assert walk["heading_error_deg"] is not None
    assert m["heading_error_deg"] == pytest.approx(walk["heading_error_deg"])  # the walking segment's alone


def test_a_bad_course_is_named(tmp_path):
    with pytest.raises(ValueError, match=r"no course 'nowhere'.*courses in .*\['default', 'short', 'stop_and_go'\]"):
        load_course("nowhere")
    bad = tmp_path / "bad.yaml"
    bad.write_text("segments:\n  - {seconds: 2, speed: 1.0}\n  - {seconds: 2, speed: quick}\n")
    with pytest.raises(
        ValueError, match=r"bad.yaml: segments\[1\]: speed must be a number >= 0 \(m/s\), 'slow' or 'fast'"
    ):
        load_course(bad)
    bad.write_text("settle_s: 3.0\nsegments:\n  - {seconds: 2, speed: 1.0}\n")
    with pytest.raises(ValueError, match="settle_s=3.0 must be shorter than every segment"):
        load_course(bad)
    default = load_course("default")
    assert default.seconds == 27.0 and {s.speed for s in default.segments} >= {"slow", "fast"}
    assert sorted(s.turn_deg for s in default.segments if s.turn_deg) == [-90.0, -45.0, 45.0, 90.0]
