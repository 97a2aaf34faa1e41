"""OpenSim's own kinematics of a model, for tests/import_opensim.rs.

Usage: python judge.py MODEL.osim OUT.trc OUT.json POSES SEED

Loads MODEL with the `opensim` package, poses it in its default pose
(frame 1) and in POSES random poses (each unlocked coordinate drawn
uniformly within its range, from a generator seeded with SEED), writes the
markers OpenSim computes in ground to OUT.trc (millimetres, ten decimals)
and writes to OUT.json every joint's centre in ground per frame: the
origin of the joint's child frame, in millimetres.
"""

import json
import math
import random
import sys

import opensim


def main():
    model_path, trc_path, json_path = sys.argv[1:4]
    poses, seed = int(sys.argv[4]), int(sys.argv[5])
    # Nothing written beside the model or in the working folder.
    opensim.Logger.removeFileSink()
    opensim.Logger.setLevelString("error")
    model = opensim.Model(model_path)
    state = model.initSystem()
    rng = random.Random(seed)
    markers = [model.getMarkerSet().get(i) for i in range(model.getMarkerSet().getSize())]
    joints = [model.getJointSet().get(i) for i in range(model.getJointSet().getSize())]
    coordinates = [model.getCoordinateSet().get(i) for i in range(model.getCoordinateSet().getSize())]
    defaults = [c.getDefaultValue() for c in coordinates]

    rows = []
    centres = {j.getName(): [] for j in joints}
    for frame in range(poses + 1):
        for coordinate, default in zip(coordinates, defaults):
            value = default
            if frame > 0 and not coordinate.getDefaultLocked():
                low, high = coordinate.getRangeMin(), coordinate.getRangeMax()
                if not (math.isfinite(low) and math.isfinite(high)) or high - low > 4:
                    # A free translation or an unbounded angle: a modest move.
                    low, high = default - 0.5, default + 0.5
                value = rng.uniform(low, high)
            coordinate.setValue(state, value, False)
        if model.getConstraintSet().getSize() > 0:
            model.assemble(state)
        model.realizePosition(state)
        row = []
        for marker in markers:
            p = marker.getLocationInGround(state)
            row.extend(1000.0 * p.get(k) for k in range(3))
        rows.append(row)
        for joint in joints:
            p = joint.getChildFrame().getPositionInGround(state)
            centres[joint.getName()].append([1000.0 * p.get(k) for k in range(3)])

    rate = 60
    with open(trc_path, "w", newline="\n") as out:
        name = trc_path.replace("\\", "/").rsplit("/", 1)[-1]
        out.write(f"PathFileType\t4\t(X/Y/Z)\t{name}\n")
        out.write("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n")
        out.write(f"{rate}\t{rate}\t{len(rows)}\t{len(markers)}\tmm\t{rate}\t1\t{len(rows)}\n")
        out.write("Frame#\tTime\t" + "\t\t\t".join(m.getName() for m in markers) + "\n")
        out.write("\t\t" + "\t".join(f"X{i}\tY{i}\tZ{i}" for i in range(1, len(markers) + 1)) + "\n")
        out.write("\n")
        for i, row in enumerate(rows):
            cells = "\t".join(f"{v:.10f}" for v in row)
            out.write(f"{i + 1}\t{i / rate:.6f}\t{cells}\n")
    with open(json_path, "w") as out:
        json.dump({"opensim": opensim.__version__, "centres": centres}, out)


if __name__ == "__main__":
    main()
