"""Blender imports a BVH and reports every bone's head for some frames.

Run by tests/blender_bvh.rs as

    blender -b --factory-startup --python-exit-code 1 \
        --python tests/blender/import_bvh.py -- FILE.bvh FRAMES

FRAMES is a comma-separated list of Blender scene frames (the importer
puts the BVH's first frame at scene frame 1). The script imports FILE.bvh
with Blender's own importer, as docs/animation.md tells riggers to
(Forward -Z, Up Y, scale 1), then for each frame prints one line

    SKELC_HEADS {"frame": F, "heads": {"BONE": [x, y, z], ...}}

with each pose bone's head in world space, mapped back from Blender's
Z-up world to the BVH's axes by the inverse of the importer's axis
conversion, in the BVH's units.
"""

import builtins
import os
import sys

import bpy
from bpy_extras.io_utils import axis_conversion

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from heads import new_armature, report_heads  # noqa: E402

# Debian's Blender 3.4 BVH importer opens the file with mode 'rU', which
# Python 3.11 refuses ("invalid mode"); universal newlines are the default
# in text mode, so dropping the 'U' reads the file the same way.
_open = builtins.open


def _open_without_u(file, mode="r", *args, **kwargs):
    if isinstance(mode, str) and "U" in mode:
        mode = mode.replace("U", "") or "r"
    return _open(file, mode, *args, **kwargs)


builtins.open = _open_without_u

AXIS_FORWARD = "-Z"
AXIS_UP = "Y"


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    path, frames = args[0], [int(f) for f in args[1].split(",")]
    before = set(bpy.data.objects)
    result = bpy.ops.import_anim.bvh(
        filepath=path,
        target="ARMATURE",
        global_scale=1.0,
        frame_start=1,
        use_fps_scale=False,
        update_scene_fps=False,
        update_scene_duration=True,
        rotate_mode="NATIVE",
        axis_forward=AXIS_FORWARD,
        axis_up=AXIS_UP,
    )
    if result != {"FINISHED"}:
        raise SystemExit(f"import failed: {result}")
    armature = new_armature(before)
    back = axis_conversion(from_forward=AXIS_FORWARD, from_up=AXIS_UP).to_4x4().inverted()
    report_heads(armature, frames, lambda v: back @ v)


main()
