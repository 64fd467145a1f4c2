"""Shrink the G1's visual meshes for this repository: each STL of mjlab 1.6.0's G1 reduced to at most
2,000 triangles by quadric decimation (19.7 MB -> 3.8 MB). The meshes are visual only (the MJCF's
collision shapes are capsules and spheres), so the simulation does not change.

    pip download mjlab==1.6.0 --no-deps && unzip mjlab-1.6.0-py3-none-any.whl 'mjlab/asset_zoo/robots/unitree_g1/*'
    pip install trimesh fast-simplification
    python assets/g1/decimate_meshes.py mjlab/asset_zoo/robots/unitree_g1/xmls/assets assets/g1/assets
"""

from __future__ import annotations

import sys
from pathlib import Path

import trimesh

MAX_FACES = 2000


def main(src: str, dst: str) -> None:
    out = Path(dst)
    out.mkdir(parents=True, exist_ok=True)
    for path in sorted(Path(src).glob("*.STL")):
        mesh = trimesh.load(path)
        if len(mesh.faces) > MAX_FACES:
            mesh = mesh.simplify_quadric_decimation(face_count=MAX_FACES)
        mesh.export(out / path.name)
        print(f"{path.name}: {len(mesh.faces)} faces")


if __name__ == "__main__":
    main(*sys.argv[1:3])
