"""What the Blender import scripts share: finding the one armature an
import made, and printing its bones' heads frame by frame.

Imported by import_bvh.py and import_gltf.py (which put this folder on
sys.path). Each frame gives one line on stdout

    SKELC_HEADS {"frame": F, "heads": {"BONE": [x, y, z], ...}}

with each pose bone's head in world space, mapped by `back` (a function
of a world-space vector) to the axes and units the test compares in.
"""

import json

import bpy


def new_armature(before):
    """The one armature among the objects that are not in `before`."""
    armatures = [o for o in bpy.data.objects if o not in before and o.type == "ARMATURE"]
    if len(armatures) != 1:
        raise SystemExit(f"expected one new armature, got {armatures}")
    return armatures[0]


def report_heads(armature, frames, back, labels=None):
    """Prints the heads of `armature`'s pose bones at each scene frame of
    `frames` (a number may have a fraction: a subframe), each line's
    "frame" being the frame or its entry in `labels`."""
    scene = bpy.context.scene
    for frame, label in zip(frames, labels or frames):
        whole = int(frame // 1)
        scene.frame_set(whole, subframe=frame - whole)
        heads = {}
        for bone in armature.pose.bones:
            head = back(armature.matrix_world @ bone.head)
            heads[bone.name] = [head[0], head[1], head[2]]
        print("SKELC_HEADS " + json.dumps({"frame": label, "heads": heads}), flush=True)
