"""Blender imports a glTF (or GLB) and reports every bone's head for some
times.

Run by tests/gltf.rs as

    blender -b --factory-startup --python-exit-code 1 \
        --python tests/blender/import_gltf.py -- FILE.gltf TIMES

TIMES is a comma-separated list of times in seconds from the animation's
start (`0` alone for a file without animation). The script imports the file
with Blender's own glTF importer (default options: its bone heuristic
turns the bones, but the heads stay at the joints), which keys time t at
scene frame t * fps, then for each time prints one line

    SKELC_HEADS {"frame": T, "heads": {"BONE": [x, y, z], ...}}

(T the time) with each pose bone's head in world space, mapped back from
Blender's Z-up world to glTF's Y up ((x, y, z) in Blender is (x, z, -y) in
glTF), in metres.
"""

import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from heads import new_armature, report_heads  # noqa: E402


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    path, times = args[0], [float(t) for t in args[1].split(",")]
    before = set(bpy.data.objects)
    result = bpy.ops.import_scene.gltf(filepath=path)
    if result != {"FINISHED"}:
        raise SystemExit(f"import failed: {result}")
    armature = new_armature(before)
    fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base
    # Reported under the time asked for, not the frame it became.
    frames = [t * fps for t in times]
    report_heads(armature, frames, lambda v: (v[0], v[2], -v[1]), labels=times)


main()
