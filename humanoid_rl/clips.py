"""Reference clips from the command line.

python -m humanoid_rl.clips generate --out clips/walk.txt [--speed 0.4 --period 1.0 ...]
python -m humanoid_rl.clips stand --out clips/stand.txt
python -m humanoid_rl.clips check clips/walk.txt
python -m humanoid_rl.clips show clips/walk.txt [--out walk.png]
python -m humanoid_rl.clips import-deepmimic humanoid3d_walk.txt --out clips/dm_walk.txt
python -m humanoid_rl.clips import-bvh walk.bvh --cycle auto --out clips/mocap_walk.txt [--robot g1]
python -m humanoid_rl.clips import-bvh DATASET_DIR [more files, folders or globs] --out OUTDIR --jobs 4 [--robot g1]
python -m humanoid_rl.clips family OUTDIR --speeds 0.4 0.7 1.0 --out conf/clip/NAME.yaml [--stand clips/stand.txt]
python -m humanoid_rl.clips export-bvh clips/walk.txt --out walk.bvh
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
from pathlib import Path

import yaml

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.errors import InputError, reported
from humanoid_rl.motion import (
    GaitParams,
    clip_report,
    generate_stand,
    generate_walk,
    import_report,
    load_clip,
    plausibility_problems,
    save_clip,
)
from humanoid_rl.robot import RobotSpec, load_robot_spec

__all__ = ["main"]


def _spec(robot: str) -> RobotSpec:
    return load_robot_spec(robot)


def _print_report(report: dict[str, float]) -> None:
    width = max(map(len, report))
    for key, value in report.items():
        print(f"  {key:<{width}}  {value:10.4f}")


def _write_imported(clip, info: dict[str, float], spec: RobotSpec, out: str, *, walking: bool = True) -> int:
    """Save an imported clip with its measured numbers, print them, and exit 1 if it is implausible."""
    report = import_report(clip, spec, info)
    save_clip(clip, out, comments=["measured:", *(f"  {k} = {v:.4f}" for k, v in report.items())])
    print(f"wrote {out} ({clip.num_frames} rows; {int(info['clamped'])} angles clamped to the joint limits)")
    if "root_lowered_m" in info:
        print(
            f"  feet planted: stance frames {int(info['left_stance_frames'])} left, {int(info['right_stance_frames'])} "
            f"right; root lowered up to {info['root_lowered_m'] * 100:.1f} cm (mean "
            f"{info['root_lowered_mean_m'] * 100:.1f}); largest stance-foot error "
            f"{info['max_stance_error_m'] * 1e3:.1f} mm"
        )
    _print_report(report)
    problems = plausibility_problems(report, walking=walking)
    for problem in problems:
        print(f"  implausible: {problem}")
    print("  plausible" if not problems else f"  {len(problems)} problem(s)")
    return 1 if problems else 0


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m humanoid_rl.clips", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = p.add_subparsers(dest="command", required=True)
    gen = sub.add_parser("generate", help="write a walking cycle made by inverse kinematics")
    gen.add_argument("--out", required=True)
    gen.add_argument("--robot", default="humanoid16", help="robot yaml name in conf/robot or a path")
    for f in dataclasses.fields(GaitParams):
        gen.add_argument(f"--{f.name.replace('_', '-')}", type=float, default=f.default, help=f"default {f.default}")
    stand = sub.add_parser("stand", help="write a standing clip at the default pose")
    stand.add_argument("--out", required=True)
    stand.add_argument("--robot", default="humanoid16")
    stand.add_argument("--seconds", type=float, default=1.0)
    check = sub.add_parser("check", help="validate a clip and print its plausibility numbers (exit 1 if implausible)")
    check.add_argument("clip")
    check.add_argument("--standing", action="store_true", help="skip the checks only a walk must pass")
    check.add_argument("--robot", default="humanoid16")
    show = sub.add_parser("show", help="PNG of keyframes (side view) and joint angles over the cycle")
    show.add_argument("clip")
    show.add_argument("--out", help="PNG path (default: next to the clip)")
    show.add_argument("--robot", default="humanoid16")
    show.add_argument("--source", help="the BVH file an imported clip came from: drawn above it")
    imp = sub.add_parser("import-deepmimic", help="retarget a DeepMimic humanoid3d motion onto the robot")
    imp.add_argument("motion", help="DeepMimic JSON motion file (Loop, Frames)")
    imp.add_argument("--out", required=True)
    imp.add_argument("--robot", default="humanoid16")
    imp.add_argument("--fps", type=float, default=60.0)
    imp.add_argument("--scale", type=float, default=None, help="root path scale (default: leg-length ratio)")
    imp.add_argument("--no-contact", action="store_true", help="copy the angles only: no stance detection or foot lock")
    bvh = sub.add_parser("import-bvh", help="retarget a BVH motion (CMU, LAFAN1, Bandai Namco, Mixamo, ...)")
    bvh.add_argument(
        "motion",
        nargs="+",
        help="BVH file; or several, folders or globs: a batch (the cleanest cycle of each, one clip per file "
        "that passes, and a table import.csv / import.md of every file in --out)",
    )
    bvh.add_argument("--out", required=True, help="the clip; for a batch, the folder")
    bvh.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="a batch's files imported at once")
    bvh.add_argument("--skeleton", help="skeleton map naming joints the names don't tell: a name in conf/bvh or a path")
    bvh.add_argument("--robot", default="humanoid16")
    bvh.add_argument("--fps", type=float, default=60.0)
    bvh.add_argument("--frames", type=int, nargs=2, metavar=("FIRST", "END"), help="take file frames FIRST..END-1")
    bvh.add_argument("--cycle", choices=("auto",), help="auto: keep the cleanest gait cycle, as a loop")
    bvh.add_argument("--loop", choices=("none", "wrap"), default="none", help="wrap: the frames are one cycle")
    bvh.add_argument("--up", help="the file's up axis (x, y, z, -x, ...; default: detected)")
    bvh.add_argument("--forward", help="the file axis the subject faces at the start (default: detected)")
    bvh.add_argument("--units", help="m, cm, mm, inch or cmu (default: detected from the leg length)")
    bvh.add_argument(
        "--kind", choices=("walk", "other"), default="walk", help="other: a run or a turn, no walking speed bounds"
    )
    bvh.add_argument("--scale", type=float, default=None, help="root path scale (default: leg-length ratio)")
    bvh.add_argument("--no-contact", action="store_true", help="limb directions only: no stance detection or foot lock")
    bvh.add_argument("--force", action="store_true", help="write the clip even if it fails the check")
    fam = sub.add_parser("family", help="a clip family config from a batch import: the clip nearest each speed")
    fam.add_argument("folder", help="a batch import's --out folder (its import.csv and clips)")
    fam.add_argument("--speeds", type=float, nargs="+", required=True, help="m/s: one clip for each")
    fam.add_argument("--out", required=True, help="the config to write, e.g. conf/clip/bandai_family.yaml")
    fam.add_argument("--stand", help="a standing clip to add at speed 0 (then a tenth of the commands stand)")
    fam.add_argument("--robot", default="humanoid16", help="the robot the clips are for (each is checked again)")
    exp = sub.add_parser("export-bvh", help="write a clip as BVH on a skeleton made from the robot's URDF")
    exp.add_argument("clip")
    exp.add_argument("--out", required=True)
    exp.add_argument("--robot", default="humanoid16")
    exp.add_argument("--up", choices=("y", "z"), default="y")
    return p


def _generate(args, spec: RobotSpec) -> int:
    params = GaitParams(**{f.name: getattr(args, f.name) for f in dataclasses.fields(GaitParams)})
    clip = generate_walk(spec, params)
    report = clip_report(clip, spec)
    save_clip(clip, args.out, comments=["measured:", *(f"  {k} = {v:.4f}" for k, v in report.items())])
    print(f"wrote {args.out} ({clip.num_frames} rows)")
    _print_report(report)
    for problem in plausibility_problems(report):
        print(f"  implausible: {problem}")
    return 0


def _stand(args, spec: RobotSpec) -> int:
    clip = generate_stand(spec, seconds=args.seconds)
    save_clip(clip, args.out)
    print(f"wrote {args.out} ({clip.num_frames} rows)")
    return 0


def _check(args, spec: RobotSpec) -> int:
    clip = load_clip(args.clip)
    print(f"{args.clip}: {clip.num_frames} rows, {clip.fps:g} fps, loop {clip.loop}")
    report = clip_report(clip, spec)
    _print_report(report)
    problems = plausibility_problems(report, walking=not args.standing)
    for problem in problems:
        print(f"  implausible: {problem}")
    print("  plausible" if not problems else f"  {len(problems)} problem(s)")
    return 1 if problems else 0


def _import_deepmimic(args, spec: RobotSpec) -> int:
    from humanoid_rl.motion.deepmimic import import_deepmimic

    clip, info = import_deepmimic(args.motion, spec, fps=args.fps, scale=args.scale, contact=not args.no_contact)
    return _write_imported(clip, info, spec, args.out)


def _import_bvh(args, spec: RobotSpec) -> int:
    if len(args.motion) > 1 or Path(args.motion[0]).is_dir() or not Path(args.motion[0]).exists():
        return _import_bvh_batch(args)
    args.motion = args.motion[0]
    return _import_bvh_file(args, spec)


def _import_bvh_batch(args) -> int:
    """A folder (or several files) at once: cycle auto, the robot's defaults, the table at the end."""
    from humanoid_rl.motion.batch import import_folder, summary

    for flag in ("skeleton", "frames", "up", "forward", "units", "scale"):
        if getattr(args, flag) is not None:
            raise InputError(f"--{flag} names one file's conventions or joints: import that file alone to give it")
    if args.no_contact or args.force or args.loop != "none":
        raise InputError("a batch imports each file's cleanest cycle, feet planted: no --no-contact, --force or --loop")
    if Path(args.out).suffix == ".txt":
        raise InputError(f"--out {args.out}: a batch writes one clip per file and a table: give a folder")
    rows = import_folder(args.motion, args.robot, args.out, jobs=args.jobs, kind=args.kind)
    counts = summary(rows)["verdicts"]
    print(
        f"{len(rows)} files onto {args.robot}: {counts['plausible']} plausible, {counts['refused']} refused, "
        f"{counts['failed']} failed; the table: {Path(args.out) / 'import.md'} (and import.csv)"
    )
    for row in rows:
        if row.verdict != "plausible":
            print(f"  {row.verdict}: {Path(row.source).name}: {row.reason}")
    return 0 if counts["plausible"] else 1


def _import_bvh_file(args, spec: RobotSpec) -> int:
    from humanoid_rl.motion.bvh import import_bvh, load_skeleton_map

    skeleton = None
    if args.skeleton:
        skel = Path(args.skeleton)
        skeleton = load_skeleton_map(skel if skel.suffix else PROJECT_ROOT / "conf" / "bvh" / f"{args.skeleton}.yaml")
    clip, info = import_bvh(
        args.motion,
        spec,
        skeleton,
        fps=args.fps,
        loop=args.loop,
        cycle=args.cycle,
        scale=args.scale,
        contact=not args.no_contact,
        frames=tuple(args.frames) if args.frames else None,
        up=args.up,
        forward=args.forward,
        units=args.units,
    )
    print(
        f"{args.motion}: {info['frames_in_file']} frames at {info['file_fps']:.0f} fps; detected up {info['up']}, "
        f"forward {info['forward']}, units {info['units']} (leg {info['source_leg_length_m']:.2f} m)"
        f"{', mirrored (left-handed)' if info['mirrored'] else ''}; position channels {info['position_channels']}"
    )
    if "cycle_frames" in info:
        first, last = info["cycle_frames"]
        print(
            f"  cycle: frames {first}-{last} at {args.fps:g} fps of {info['foot_strikes']} foot-strikes "
            f"(pose gap {info['cycle_pose_gap_m'] * 100:.1f} cm, turn {info['cycle_turn_deg']:.1f} deg)"
        )
    walking = args.kind == "walk" and (args.loop == "wrap" or args.cycle == "auto")
    print(f"  bounds: {'walk' if walking else 'any motion (no speed, period, clearance or arm-swing bounds)'}")
    report = import_report(clip, spec, info)
    problems = plausibility_problems(report, walking=walking)
    if problems and not args.force:
        print(f"{args.motion}: not written: the imported clip fails the check:", file=sys.stderr)
        _print_report(report)
        for problem in problems:
            print(f"  implausible: {problem}", file=sys.stderr)
        print(
            "  if a detected convention above is wrong, give it (--up, --forward, --units); name joints with "
            "--skeleton; --force writes it anyway",
            file=sys.stderr,
        )
        return 1
    return _write_imported(clip, info, spec, args.out, walking=walking)


def _family(args, spec: RobotSpec) -> int:
    from humanoid_rl.motion.batch import family_from_table

    members = family_from_table(args.folder, args.speeds)
    for m in members:  # each member passes the check again, as it is on disk now
        problems = plausibility_problems(clip_report(load_clip(m["path"]), spec))
        if problems:
            raise InputError(f"{m['path']}: {problems[0]} (is --robot {args.robot} the robot it was imported for?)")
    entries = [{"path": m["path"], "speed": m["speed"]} for m in members]
    if args.stand:
        entries.insert(0, {"path": args.stand, "speed": 0.0})
    speeds = [m["speed"] for m in members]
    config = {
        "family": entries,
        "command_speed": [round(max(0.1, speeds[0] - 0.1), 2), round(speeds[-1] + 0.2, 2)],
        "stand_fraction": 0.1 if args.stand else 0.0,
    }
    lines = [
        f"# A clip family made from a batch import ({args.folder}) by `python -m humanoid_rl.clips family`:",
        "# for each asked speed, the plausible clip nearest it. Sources:",
        *(f"#   {m['speed']:.3f} m/s: {m['source']}" for m in members),
        "# Use as clip=NAME (this file's name) with env.command.direction_frame=heading for steering.",
    ]
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines) + "\n" + yaml.safe_dump(config, sort_keys=False))
    print(f"wrote {out}: " + ", ".join(f"{m['speed']:.2f} m/s {Path(m['path']).name}" for m in members))
    return 0


def _export_bvh(args, spec: RobotSpec) -> int:
    from humanoid_rl.motion.bvh import export_bvh

    skeleton = export_bvh(load_clip(args.clip), spec, args.out, up=args.up)
    map_path = Path(args.out).with_suffix(".yaml")
    map_path.write_text(yaml.safe_dump(skeleton, sort_keys=False))
    print(f"wrote {args.out} and its skeleton map {map_path}")
    return 0


def _show(args, spec: RobotSpec) -> int:
    from humanoid_rl.motion.plot import plot_clip

    out = args.out or str(Path(args.clip).with_suffix(".png"))
    clip = load_clip(args.clip)
    source = None
    if args.source:
        from humanoid_rl.motion.bvh import source_keypoints

        source = source_keypoints(args.source, clip)
    plot_clip(clip, spec, out, source=source)
    print(f"wrote {out}")
    return 0


_COMMANDS = {
    "generate": _generate,
    "stand": _stand,
    "check": _check,
    "show": _show,
    "import-deepmimic": _import_deepmimic,
    "import-bvh": _import_bvh,
    "export-bvh": _export_bvh,
    "family": _family,
}


@reported
def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    return _COMMANDS[args.command](args, _spec(args.robot))


if __name__ == "__main__":
    sys.exit(main())
