"""Ground for the simulated worlds: a flat plane or a rough heightfield shared by all worlds.

Worlds never collide with each other, so every robot stands on the same ground; a random x, y
offset at reset (paper §4.1.2) puts each one on a different patch of it.
"""

from __future__ import annotations

import newton
import numpy as np
import torch

from .config import TerrainConfig

__all__ = ["GroundHeight", "add_terrain", "rough_heights"]


def rough_heights(cfg: TerrainConfig) -> np.ndarray:
    """(n, n) heights [m] in [-height_range, +height_range]: uniform noise on a ``bump_size`` grid,
    bilinearly interpolated to ``resolution``. Row index is y, column index is x."""
    rng = np.random.default_rng(cfg.seed)
    coarse_n = int(round(cfg.size / cfg.bump_size)) + 1
    coarse = rng.uniform(-cfg.height_range, cfg.height_range, size=(coarse_n, coarse_n))
    n = int(round(cfg.size / cfg.resolution)) + 1
    t = np.linspace(0.0, coarse_n - 1, n)
    i0 = np.minimum(np.floor(t).astype(int), coarse_n - 2)
    w = t - i0
    rows = coarse[i0] * (1 - w)[:, None] + coarse[i0 + 1] * w[:, None]  # interpolate along y
    return rows[:, i0] * (1 - w)[None, :] + rows[:, i0 + 1] * w[None, :]  # then along x


def add_terrain(builder: newton.ModelBuilder, cfg: TerrainConfig) -> list[int]:
    """Add the ground to ``builder`` and return its shape indices (all global, world -1)."""
    shape_cfg = newton.ModelBuilder.ShapeConfig(mu=cfg.friction)
    if cfg.kind == "flat":
        return [builder.add_ground_plane(cfg=shape_cfg, label="ground")]
    heights = rough_heights(cfg)
    n = heights.shape[0]
    field = newton.Heightfield(
        data=heights.astype(np.float32),
        nrow=n,
        ncol=n,
        hx=cfg.size / 2,
        hy=cfg.size / 2,
        min_z=float(heights.min()),
        max_z=float(heights.max()),
    )
    hfield = builder.add_shape_heightfield(heightfield=field, cfg=shape_cfg, label="terrain")
    # A plane just below the lowest point catches a robot that walks off the heightfield's edge.
    plane = builder.add_ground_plane(height=-cfg.height_range - 1e-3, cfg=shape_cfg, label="ground")
    return [hfield, plane]


class GroundHeight:
    """Ground height [m] under world-frame x, y points, on the triangles MuJoCo collides with.

    Heightfield element ``[row, col]`` sits at ``x = -size/2 + col * resolution`` and
    ``y = -size/2 + row * resolution``. MuJoCo splits each cell into two triangles along the
    diagonal from its (row, col) corner to its (row + 1, col + 1) corner (``mjc_ConvexHField``;
    MuJoCo-Warp's ``ccd_hfield_kernel``), and the height here is that plane's, so it is exact at any
    resolution: on a field sampled at its bump grid a bilinear lookup would be up to
    ``height_range`` off at a cell's centre. Off the heightfield, the catch plane's height.
    """

    def __init__(self, cfg: TerrainConfig, device: torch.device) -> None:
        self.flat = cfg.kind == "flat"
        self.half = cfg.size / 2
        self.outside = -cfg.height_range - 1e-3
        heights = np.zeros((2, 2)) if self.flat else rough_heights(cfg)
        self.heights = torch.as_tensor(heights, dtype=torch.float32, device=device)
        self.cell = cfg.size / (heights.shape[0] - 1)
        # each grid cell's four corner heights in one row, so a lookup is one gather
        h = self.heights
        self._corners = torch.stack([h[:-1, :-1], h[:-1, 1:], h[1:, :-1], h[1:, 1:]], -1).reshape(-1, 4)

    def __call__(self, xy: torch.Tensor) -> torch.Tensor:
        """xy: (..., 2) [m] -> (...,) [m]."""
        if self.flat:
            return torch.zeros(xy.shape[:-1], device=xy.device)
        n = self.heights.shape[0]
        u = (xy + self.half) / self.cell  # (..., 2): column (x), row (y) in cells
        inside = ((u >= 0) & (u <= n - 1)).all(-1)
        u = u.clamp(0, n - 1 - 1e-4)
        i0 = u.floor()
        w = u - i0
        c = self._corners[(i0[..., 1] * (n - 1) + i0[..., 0]).long()]  # (..., 4): [r0 c0, r0 c1, r1 c0, r1 c1]
        wx, wy = w[..., 0], w[..., 1]
        h00, h10, h01, h11 = c.unbind(-1)  # h10: one cell along x (column), h01: along y (row)
        below = h00 + wx * (h10 - h00) + wy * (h11 - h10)  # wx >= wy: triangle (0,0) (1,0) (1,1)
        above = h00 + wy * (h01 - h00) + wx * (h11 - h01)  # wy > wx: triangle (0,0) (0,1) (1,1)
        z = torch.where(wx >= wy, below, above)
        return torch.where(inside, z, torch.full_like(z, self.outside))
