"""A BVH skeleton's limbs, found by their names: per side the knee and the elbow (``LeftLeg``,
``LeftKnee``, ``LowerLeg_L``, ``l_shin`` ...; ``LeftForeArm``, ``LeftElbow``, ``LowerArm_L`` ...); the
thigh's and upper arm's tops are their parents, the ankle and the wrist their children, the toe the
ankle's child or End Site. A skeleton map (``conf/bvh/*.yaml``, :func:`load_skeleton_map`) may name
any of them instead. :func:`keypoint_positions` gives where they are in every frame.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import yaml

from .bvh_format import Bvh
from .clip import ClipError
from .limbs import KEYPOINTS, SIDES

__all__ = [
    "MAP_KEYS",
    "Keypoint",
    "check_skeleton",
    "find_limbs",
    "joint_side",
    "keypoint_positions",
    "load_skeleton_map",
]

_KNEE = {"knee", "leg", "lowerleg", "lowleg", "shin", "calf", "crus"}

_ELBOW = {"elbow", "forearm", "lowerarm", "lowarm"}

MAP_KEYS = tuple(f"{side}_{k}" for side in SIDES for k in KEYPOINTS)


def joint_side(name: str) -> tuple[str, str] | None:
    """(side, body part in lowercase letters) of a joint name, or None when it names no side: ``LeftLeg``,
    ``LowerLeg_L``, ``l_knee``, ``LHipJoint``, ``mixamorig:LeftForeArm``, ``Bip01 L Calf``."""
    n = re.split(r"[:|]", name)[-1]
    n = re.sub(r"^(bip0?1|model|character|skel)[ _]", "", n, flags=re.IGNORECASE)
    low = n.lower()
    side = rest = None
    for word, s in (("left", "left"), ("right", "right")):
        if low.startswith(word):
            side, rest = s, n[len(word) :]
        elif low.endswith(word) and len(low) > len(word):
            side, rest = s, n[: -len(word)]
    if side is None:
        m = re.match(r"^(.*?)[_. ]([LlRr])$", n) or None
        if m:
            side, rest = ("left" if m.group(2) in "Ll" else "right"), m.group(1)
        elif len(n) > 1 and n[0] in "LlRr" and (n[1] in "_. " or (n[0].isupper() and n[1].isupper())):
            side, rest = ("left" if n[0] in "Ll" else "right"), n[1:]
    if side is None:
        return None
    return side, re.sub(r"[^a-z]", "", rest.lower())


# a keypoint: (joint index, whether it is that joint's End Site rather than the joint itself)
Keypoint = tuple[int, bool]


def find_limbs(bvh: Bvh, hint: dict[str, str] | None = None) -> dict[str, Keypoint]:
    """``{side}_{keypoint}`` (:data:`humanoid_rl.motion.limbs.KEYPOINTS`) -> where it is in the file (module
    docstring, step 2). ``hint`` maps any of those keys to a joint name and wins over the names."""
    hint = dict(hint or {})
    unknown = sorted(set(hint) - set(MAP_KEYS))
    if unknown:
        raise ClipError(f"{bvh.source}: skeleton map keys {unknown} are not keypoints; known: {list(MAP_KEYS)}")
    out: dict[str, Keypoint] = {key: (bvh.index(name), False) for key, name in hint.items()}
    sides = [joint_side(j.name) for j in bvh.joints]

    def by_part(side: str, parts: set[str]) -> int | None:
        for i, s in enumerate(sides):
            if s is not None and s[0] == side and s[1] in parts:
                return i
        return None

    def above(i: int) -> int:
        """The nearest ancestor some distance away (skipping zero-length joints)."""
        p = bvh.joints[i].parent
        while (
            p >= 0 and np.linalg.norm(bvh.joints[_child_towards(bvh, p, i)].offset) < 1e-6 and bvh.joints[p].parent >= 0
        ):
            p = bvh.joints[p].parent
        return p

    def below(i: int) -> Keypoint | None:
        """The first child some distance away, else the End Site."""
        for c in bvh.children(i):
            if np.linalg.norm(bvh.joints[c].offset) > 1e-6:
                return c, False
            deeper = below(c)
            if deeper is not None:
                return deeper
        end = bvh.joints[i].end
        return (i, True) if end is not None and np.linalg.norm(end) > 1e-6 else None

    for side in SIDES:
        for middle, top, bottom, parts, what in (
            ("knee", "hip", "ankle", _KNEE, "knee (LeftLeg, LeftKnee, LowerLeg_L, ...)"),
            ("elbow", "shoulder", "wrist", _ELBOW, "elbow (LeftForeArm, LeftElbow, LowerArm_L, ...)"),
        ):
            key = f"{side}_{middle}"
            if key not in out:
                i = by_part(side, parts)
                if i is None:
                    raise ClipError(
                        f"{bvh.source}: no {side} {what} among the joints {[j.name for j in bvh.joints]}; name it "
                        f"in a skeleton map ({key}: JointName, --skeleton map.yaml)"
                    )
                out[key] = (i, False)
            j = out[key][0]
            out.setdefault(f"{side}_{top}", (above(j), False))
            end = below(j)
            if end is None and middle == "knee":
                raise ClipError(f"{bvh.source}: the {side} knee '{bvh.joints[j].name}' has no ankle below it")
            if end is not None:
                out.setdefault(f"{side}_{bottom}", end)
        ankle = out[f"{side}_ankle"]
        if f"{side}_toe" not in out and not ankle[1]:
            toe = below(ankle[0])
            if toe is not None:
                out[f"{side}_toe"] = toe
    return out


def _child_towards(bvh: Bvh, parent: int, i: int) -> int:
    while bvh.joints[i].parent != parent:
        i = bvh.joints[i].parent
    return i


def keypoint_positions(bvh: Bvh, limbs: dict[str, Keypoint]) -> dict[str, np.ndarray]:
    """(F, 3) positions of each keypoint, in the file's axes and units."""
    rot, pos = bvh.global_transforms()
    out = {}
    for key, (i, end) in limbs.items():
        out[key] = pos[:, i] + (rot[:, i] @ bvh.joints[i].end if end else 0.0)
    return out


def load_skeleton_map(path: str | Path) -> dict:
    """A skeleton map: ``{"up": "y", "joints": {"left_knee": "LeftLeg", ...}}``, every entry optional: the
    keys are :data:`MAP_KEYS`, plus the older ``root``, ``{side}_hip``, ``_knee``, ``_ankle``, ``_shoulder``
    (the upper arm) and ``_elbow`` (the root is no longer needed and is ignored)."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise ClipError(f"{path}: cannot read the skeleton map: {e}") from e
    if not isinstance(data, dict) or not isinstance(data.get("joints", {}), dict):
        raise ClipError(f"{path}: expected a mapping with 'up' and 'joints' (keypoint: joint name); got {data!r}")
    joints = {str(k): str(v) for k, v in (data.get("joints") or {}).items() if k != "root"}
    unknown = sorted(set(joints) - set(MAP_KEYS))
    if unknown:
        raise ClipError(f"{path}: 'joints' keys {unknown} are not keypoints; known: {list(MAP_KEYS)}")
    up = data.get("up")
    if up is not None and not re.fullmatch(r"[+-]?[xyz]", str(up).lower()):
        raise ClipError(f"{path}: 'up: {up}' must be x, y or z (or -x, -y, -z)")
    return {"up": None if up is None else str(up).lower(), "joints": joints}


def check_skeleton(points: dict[str, np.ndarray], path: Path) -> None:
    """Keypoints that a pose can be read from: finite, the hips apart, every leg bone of some length."""
    for key, p in points.items():
        if not np.isfinite(p).all():
            raise ClipError(f"{path}: {key} is not finite at frame {int(np.argwhere(~np.isfinite(p))[0, 0])}")
    apart = np.linalg.norm(points["left_hip"] - points["right_hip"], axis=-1)
    if not (apart > 1e-6).all():
        raise ClipError(f"{path}: the hips coincide at frame {int(np.argmax(apart <= 1e-6))}: no left from right")
    for side in SIDES:
        for a, b in (("hip", "knee"), ("knee", "ankle")):
            length = np.linalg.norm(points[f"{side}_{b}"] - points[f"{side}_{a}"], axis=-1)
            if not (length > 1e-6).all():
                raise ClipError(
                    f"{path}: the {side} {a}-{b} bone has no length at frame {int(np.argmax(length <= 1e-6))}"
                )
