"""``python -m humanoid_rl.view [checkpoint=<path>]``: drive the walking robot live in a browser.

Without ``checkpoint`` it loads the robot's shipped policy (:mod:`humanoid_rl.cli`):
``pretrained/steer_walk.pt`` for humanoid16, ``pretrained/g1_walk.pt`` with ``robot=g1``. With
``robot=<name>`` of a robot that has none, it shows that robot (its meshes, if its description has
them) holding its default pose under its PD gains from rest, no policy and no pushes but the
button's: a look at a new robot before training it. It prints a URL
(``http://localhost:8080`` by default); open it and steer:

- **W / S** (or the speed slider): faster / slower; **A / D** (or the buttons): turn the command
  45 degrees left / right; **X**: stop (speed 0); **P**: push the robot; **R**: reset it.
- Green arrow: the command; blue arrow: the robot's actual planar velocity.
- The panel shows the commanded and actual speed, the heading error, the falls, each reward term
  and whether the simulation keeps real time.

    python -m humanoid_rl.view [checkpoint=runs/ppo/<date_time>] [port=8080] [host=127.0.0.1] [device=cpu]

The arguments are Hydra overrides of ``conf/view.yaml``, and of the training config, which change
the checkpoint's stored config first (``terrain=flat``, ``randomization.push.enabled=false``).

One world of the checkpoint's own training env (its physics, terrain and randomization) runs on
the CPU at the policy's 60 Hz; `viser <https://viser.studio>`_ serves the scene and the controls.
A robot that falls is put back on its feet after a second.
"""

from __future__ import annotations

import logging
import math
import sys
import threading
import time
from pathlib import Path

import numpy as np
import torch

from humanoid_rl.cli import checkpoint_or_shipped
from humanoid_rl.config import compose_command_line, compose_config, split_overrides
from humanoid_rl.errors import reported

log = logging.getLogger("humanoid_rl.view")

ROBOT_RGB, GROUND_RGB = (217, 140, 64), (115, 128, 140)
COMMAND_RGB, VELOCITY_RGB = (26, 204, 51), (51, 102, 255)
NO_SHADOWS = {"cast_shadow": False, "receive_shadow": False}  # a software-rendering browser keeps up without them


class LiveWalk:
    """One world of a checkpoint's training env walking under a command a person changes; without a
    checkpoint, one world of ``training_config``'s env holding the robot's default pose."""

    def __init__(
        self,
        checkpoint: str | Path | None,
        *,
        device: str = "cpu",
        config_changes: dict | None = None,
        training_config: dict | None = None,
    ) -> None:
        from torchrl.envs.utils import ExplorationType, set_exploration_type, step_mdp

        from humanoid_rl.evaluation import load_policy
        from humanoid_rl.evaluation.policy import build_env

        self._step_mdp = step_mdp
        changes = {"command": {"fixed": [1.0, 0.0], "resample_s": 0.0}, "episode_s": 1e9, "autoreset": False}
        if checkpoint is None:  # the robot alone: zero actions about its default pose, from rest, no pushes
            self.policy = None
            still = {**changes, "action_offset": "default"}
            self.env, _ = build_env(
                training_config,
                num_envs=1,
                device=device,
                env_changes=still,
                config_changes={"randomization": {"push": {"enabled": False}}},
            )
            zero = torch.zeros(self.env.action_spec.shape, device=self.env.device)
            self.actor = lambda td: td.set("action", zero)
        else:
            self.policy = load_policy(
                checkpoint, num_envs=1, device=device, env_changes=changes, config_changes=config_changes
            )
            self.env, self.actor = self.policy.env, self.policy.actor
        self.base, self.sim = self.env.base_env, self.env.base_env.sim
        self._deterministic = set_exploration_type(ExplorationType.DETERMINISTIC)
        c = self.base.cfg.command
        lo, hi = c.speed_range
        self.speed_range = (float(lo), float(hi))  # the speeds it was trained on: W/S and the slider stay in them
        self.can_stand = self.policy is None or c.stand_fraction > 0  # trained on "stand still" commands (X)
        self.speed, self.direction = 1.0 if lo <= 1.0 <= hi else float(hi), 0.0  # m/s; rad, world frame
        self.falls, self.steps, self._down_steps = 0, 0, 0
        self.reward_terms: dict[str, float] = {}
        self.lock = threading.Lock()
        self.reset()

    @property
    def command(self) -> np.ndarray:
        return np.array([self.speed * math.cos(self.direction), self.speed * math.sin(self.direction)])

    @property
    def heading(self) -> float:
        """The robot's facing angle [rad] about world z."""
        x, y, z, w = self.sim.root_quat[0].tolist()
        return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))

    @property
    def velocity(self) -> np.ndarray:
        return self.sim.root_lin_vel[0, :2].cpu().numpy()

    def trained_speed(self, speed: float) -> float:
        """``speed`` [m/s] brought into what the policy was trained on: its speed range, or 0 (stop) for
        a policy trained to stand; one that was not stops at its slowest speed."""
        lo, hi = self.speed_range
        if speed < lo - 1e-6:
            return 0.0 if self.can_stand and speed <= lo - 0.05 else lo
        return min(float(speed), hi)

    def set_command(self, *, speed: float | None = None, direction: float | None = None) -> None:
        with self.lock:
            self.speed = self.speed if speed is None else self.trained_speed(float(speed))
            self.direction = self.direction if direction is None else float(direction)
            self.base.set_command(torch.tensor(self.command, dtype=torch.float32, device=self.base.device).view(1, 2))

    def turn(self, degrees: float) -> None:
        self.set_command(direction=self.direction + math.radians(degrees))

    def push(self, speed: float = 0.5) -> None:
        """A horizontal push of the base: ``speed`` m/s sideways to its heading."""
        with self.lock:
            side = self.heading + math.pi / 2
            dv = torch.tensor([[speed * math.cos(side), speed * math.sin(side), 0.0]], device=self.base.device)
            self.sim.push(torch.ones(1, dtype=torch.bool, device=self.base.device), dv)

    def reset(self) -> None:
        with self.lock:
            self.td = self.env.reset()
            if self.policy is None:  # the robot alone starts at rest in its default pose, spawn height
                self.sim.reset(torch.ones(1, dtype=torch.bool, device=self.base.device))
            self.direction = self.heading
            self._down_steps = 0
        self.set_command()

    def step(self) -> None:
        """One policy step (1/60 s); a fall is counted and, a second later, reset."""
        with self.lock, torch.no_grad(), self._deterministic:
            out = self.env.step(self.actor(self.td))
            nxt = out["next"]
            self.reward_terms = (
                {k: float(v[0]) for k, v in nxt["reward_terms"].items()} if "reward_terms" in nxt.keys() else {}
            )
            self.reward_terms["total"] = float(nxt["reward"][0])
            fallen = bool(nxt["info", "fallen"][0] or nxt["info", "invalid"][0])
            self.td = self._step_mdp(out)
            self.steps += 1
        if fallen:
            self.falls += self._down_steps == 0
            self._down_steps += 1
            if self._down_steps >= round(1.0 / self.base.dt):  # a second on the ground
                self.reset()


def _shape_meshes(sim) -> list[tuple[int, str, dict]]:
    """(body index within a world, kind, parameters) of what world 0's robot looks like: its visual
    meshes where the description has them (an MJCF's STL meshes), else its collision shapes."""
    import newton

    m = sim.model
    body, world, flags = m.shape_body.numpy(), m.shape_world.numpy(), m.shape_flags.numpy()
    types, scale, xform = m.shape_type.numpy(), m.shape_scale.numpy(), m.shape_transform.numpy()
    ours = [s for s in range(m.shape_count) if body[s] >= 0 and world[s] == 0]
    visual = [s for s in ours if types[s] == newton.GeoType.MESH and not flags[s] & newton.ShapeFlags.COLLIDE_SHAPES]
    out = []
    for s in visual or [s for s in ours if flags[s] & newton.ShapeFlags.COLLIDE_SHAPES]:
        pos, quat = xform[s][:3], xform[s][3:7]  # x, y, z, w
        params = {"position": tuple(float(v) for v in pos), "wxyz": (float(quat[3]), *(float(v) for v in quat[:3]))}
        sx, sy, sz = (float(v) for v in scale[s])
        if types[s] == newton.GeoType.MESH:
            mesh = m.shape_source[s]
            vertices = (np.asarray(mesh.vertices, dtype=np.float32) * np.float32([sx, sy, sz])).astype(np.float32)
            faces = np.asarray(mesh.indices, dtype=np.uint32).reshape(-1, 3)
            out.append((int(body[s]), "mesh", {**params, "vertices": vertices, "faces": faces}))
        elif types[s] == newton.GeoType.BOX:
            out.append((int(body[s]), "box", {**params, "dimensions": (2 * sx, 2 * sy, 2 * sz)}))
        elif types[s] == newton.GeoType.SPHERE:
            out.append((int(body[s]), "sphere", {**params, "radius": sx}))
        elif types[s] in (newton.GeoType.CYLINDER, newton.GeoType.CAPSULE):
            out.append((int(body[s]), "cylinder", {**params, "radius": sx, "height": 2 * sy}))
    return out


class Viewer:
    """The viser scene and controls of a :class:`LiveWalk`, and the loop that runs it in real time."""

    def __init__(self, walk: LiveWalk, *, host: str = "127.0.0.1", port: int = 8080) -> None:
        import viser

        self.walk, self.server = walk, viser.ViserServer(host=host, port=port, verbose=False)
        self.url = f"http://{'localhost' if host in ('127.0.0.1', '0.0.0.0') else host}:{self.server.get_port()}"
        self.realtime = 1.0
        self.dropped_frames = 0  # frames viser refused (see _redraw)
        self._stop = threading.Event()
        self._build_scene()
        self._build_gui()

    # ------------------------------------------------------------------ scene
    def _build_scene(self) -> None:
        scene, sim = self.server.scene, self.walk.sim
        scene.set_up_direction("+z")
        # lit by viser's two directional lights and a hemisphere light: no shadow maps and no
        # image-based lighting, the costs a software-rendering browser cannot keep up with
        scene.configure_default_lights(enabled=True, cast_shadow=False)
        scene.configure_environment_map(None)
        scene.add_light_hemisphere("/light", intensity=1.2)
        g = sim.ground_height
        if g.flat:
            verts = np.array([[-30, -30, 0], [30, -30, 0], [30, 30, 0], [-30, 30, 0]], np.float32)
            faces = np.array([[0, 1, 2], [0, 2, 3]], np.uint32)
        else:  # the heightfield, drawn at its bump grid (or finer) with MuJoCo's triangles
            h = g.heights.cpu().numpy()
            stride = max(1, int(round(sim.terrain_cfg.bump_size / g.cell)))
            h = h[::stride, ::stride]
            n, cell = h.shape[0], g.cell * stride
            ys, xs = np.meshgrid(np.arange(n) * cell - g.half, np.arange(n) * cell - g.half, indexing="ij")
            verts = np.stack([xs, ys, h], -1).reshape(-1, 3).astype(np.float32)
            i = np.arange(n - 1)
            r, c = np.meshgrid(i, i, indexing="ij")
            a, b, d, e = r * n + c, r * n + c + 1, (r + 1) * n + c, (r + 1) * n + c + 1
            faces = np.concatenate([np.stack([a, b, e], -1), np.stack([a, e, d], -1)]).reshape(-1, 3).astype(np.uint32)
        scene.add_mesh_simple("/ground", vertices=verts, faces=faces, color=GROUND_RGB, flat_shading=True, **NO_SHADOWS)
        self.bodies = [scene.add_frame(f"/robot/{name}", show_axes=False) for name in sim.body_names]
        for k, (body, kind, p) in enumerate(_shape_meshes(sim)):
            name = f"/robot/{sim.body_names[body]}/shape{k}"
            if kind == "mesh":
                scene.add_mesh_simple(name, color=ROBOT_RGB, **p, **NO_SHADOWS)
            elif kind == "box":
                scene.add_box(name, color=ROBOT_RGB, **p, **NO_SHADOWS)
            elif kind == "sphere":
                scene.add_icosphere(name, color=ROBOT_RGB, **p, **NO_SHADOWS)
            else:
                scene.add_cylinder(name, color=ROBOT_RGB, **p, **NO_SHADOWS)
        self.arrows = scene.add_arrows(  # the command's and the actual velocity's, moved by update()
            "/arrows",
            points=np.zeros((2, 2, 3), np.float32),
            colors=np.array([COMMAND_RGB, VELOCITY_RGB], np.uint8),
            shaft_radius=0.015,
            head_radius=0.04,
            head_length=0.08,
        )

    def _build_gui(self) -> None:
        gui, w = self.server.gui, self.walk
        lo, hi = w.speed_range
        stand = "X stops it (trained to stand)" if w.can_stand else f"no stand trained: X slows it to {lo:.1f} m/s"
        gui.add_markdown(f"**humanoid_rl** — drive the robot. Trained speeds: {lo:.1f}-{hi:.1f} m/s; {stand}.")
        self.speed_slider = gui.add_slider(
            "Speed (m/s)", min=0.0 if w.can_stand else lo, max=hi, step=0.05, initial_value=w.speed
        )
        self.speed_slider.on_update(lambda _: w.set_command(speed=self.speed_slider.value))
        left, right = gui.add_button("Turn left 45°"), gui.add_button("Turn right 45°")
        left.on_click(lambda _: w.turn(45.0))
        right.on_click(lambda _: w.turn(-45.0))
        stop, push, reset = gui.add_button("Stop"), gui.add_button("Push"), gui.add_button("Reset")
        stop.on_click(lambda _: self._set_speed(0.0))
        push.on_click(lambda _: w.push())
        reset.on_click(lambda _: w.reset())
        self.follow = gui.add_checkbox("Camera follows", initial_value=True)
        self.panel = gui.add_markdown("")
        keys = {
            "W": lambda: self._set_speed(max(w.speed + 0.1, lo)),  # from a stop: the slowest trained speed
            "S": lambda: self._set_speed(w.speed - 0.1),
            "A": lambda: w.turn(45.0),
            "D": lambda: w.turn(-45.0),
            "X": lambda: self._set_speed(0.0),
            "P": w.push,
            "R": w.reset,
        }
        labels = {
            "W": "faster",
            "S": "slower",
            "A": "turn left",
            "D": "turn right",
            "X": "stop",
            "P": "push",
            "R": "reset",
        }
        for key, action in keys.items():
            cmd = gui.add_command(labels[key], hotkey=key)
            cmd.on_trigger(lambda _, action=action: action())

    def _set_speed(self, speed: float) -> None:
        self.walk.set_command(speed=speed)  # held to the trained speeds (LiveWalk.trained_speed)
        self.speed_slider.value = self.walk.speed

    # ------------------------------------------------------------------ frames
    def update(self) -> None:
        w, sim = self.walk, self.walk.sim
        with w.lock:
            pos, quat = sim.body_pos[0].cpu().numpy(), sim.body_quat[0].cpu().numpy()
            root = pos[w.sim.base_id].copy()
            vel, cmd, heading = w.velocity, w.command, w.heading
        with self.server.atomic():
            for frame, p, q in zip(self.bodies, pos, quat, strict=True):
                frame.position, frame.wxyz = tuple(p), (q[3], q[0], q[1], q[2])
            start = root + np.array([0.0, 0.0, 0.45])
            pts = np.array([[start, start + np.r_[cmd, 0.0]], [start, start + np.r_[vel, 0.0]]], np.float32)
            self.arrows.points = pts
        if self.follow.value:  # from behind and to the right of the commanded direction: the arrows side-on
            side = w.direction - math.radians(120)
            eye = root + np.array([2.8 * math.cos(side), 2.8 * math.sin(side), 0.9])
            for client in self.server.get_clients().values():
                client.camera.look_at = tuple(root)
                client.camera.position = tuple(eye)
        err = math.degrees((heading - w.direction + math.pi) % (2 * math.pi) - math.pi)
        terms = " · ".join(f"{k} {v:.2f}" for k, v in w.reward_terms.items())
        pace = "keeps real time" if self.realtime >= 0.97 else f"**slower than real time: {self.realtime:.2f}x**"
        self.panel.content = (
            f"command {w.speed:.2f} m/s at {math.degrees(w.direction):.0f}° "
            f"· actual {float(np.linalg.norm(vel)):.2f} m/s  \n"
            f"heading error {err:+.1f}° · falls {w.falls}  \nreward: "
            f"{terms}  \nsimulation {pace} ({self.realtime:.2f}x)"
        )

    def _redraw(self) -> None:
        """:meth:`update`, and the walk goes on when viser refuses a frame: its message buffer sets an
        asyncio event from this thread as well as from its event loop's, and the two can meet
        ("deque mutated during iteration"). The next frame sends every pose again."""
        try:
            self.update()
        except RuntimeError as err:
            if "mutated during iteration" not in str(err):
                raise
            self.dropped_frames += 1
            if self.dropped_frames == 1:
                log.warning("viser refused a frame (%s); the walk goes on and the next frame redraws it", err)

    def run(self, *, seconds: float | None = None) -> None:
        """Step the robot at the policy rate and redraw at a third of it, until :meth:`stop` (or ``seconds``)."""
        dt = self.walk.base.dt
        start = last = time.perf_counter()
        done_at_last = self.walk.steps
        next_t = start
        while not self._stop.is_set() and (seconds is None or time.perf_counter() - start < seconds):
            self.walk.step()
            if self.walk.steps % 3 == 0:  # 20 frames per second
                self._redraw()
            now = time.perf_counter()
            if now - last >= 1.0:
                self.realtime = (self.walk.steps - done_at_last) * dt / (now - last)
                last, done_at_last = now, self.walk.steps
            next_t += dt
            if next_t > now:
                time.sleep(next_t - now)
            else:
                next_t = now  # behind: don't try to catch up in a burst

    def stop(self) -> None:
        self._stop.set()

    def close(self) -> None:
        self.stop()
        self.server.stop()


@reported
def main(argv: list[str] | None = None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    cfg = compose_command_line(argv, config_name="view", doc=__doc__, prog="python -m humanoid_rl.view")
    training = None
    checkpoint = checkpoint_or_shipped(cfg, "view", required=False)
    if checkpoint is None:  # a robot with no shipped policy: look at it, no policy
        _, overrides = split_overrides(argv, own=cfg, prog="python -m humanoid_rl.view")
        training = compose_config([text for text, _ in overrides])
    import warp as wp

    wp.config.log_level = wp.LOG_WARNING
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    walk = LiveWalk(checkpoint, device=cfg["device"], config_changes=cfg["changes"], training_config=training)
    viewer = Viewer(walk, host=cfg["host"], port=int(cfg["port"]))
    log.info("humanoid_rl viewer: open %s (W/S speed, A/D turn, X stop, P push, R reset; Ctrl+C quits)", viewer.url)
    try:
        viewer.run()
    except KeyboardInterrupt:
        pass
    finally:
        viewer.close()


if __name__ == "__main__":
    main()
