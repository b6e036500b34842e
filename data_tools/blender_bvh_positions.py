# Joint positions of BVH files as Blender's own importer places them, and optionally a BVH
# re-exported through Blender's exporter: the reference the BvhBlender tests compare with.
# Blender is not a build or test dependency; this is run by hand (Debian's blender 3.4):
#
#   blender -b --factory-startup --python data_tools/blender_bvh_positions.py -- \
#       --positions OUT.csv [--export IN.bvh=EXPORTED.bvh] IN.bvh [IN2.bvh ...]
#
# OUT.csv: file,frame,joint,x,y,z (file = the BVH's base name, frame 0-based as in the file,
# joint = the bone name, x y z = the bone's head in the file's axes, %.6f). The import uses no
# axis conversion (forward Y, up Z leaves the file's axes as they are), scale 1 and the file's
# own rotation orders, so the numbers are directly those of `reschunk fk`. --export writes the
# imported armature back with Blender's exporter (its default options) before the positions are
# read, and the exported file's positions are listed too (import it as a further IN).
import builtins
import os
import sys

import bpy
import io_anim_bvh.import_bvh as import_bvh


# Debian's Blender 3.4 importer opens the file with mode 'rU', which Python 3.11 refuses.
def _open_without_u(path, mode="r", *args, **kwargs):
    return builtins.open(path, mode.replace("U", ""), *args, **kwargs)


import_bvh.open = _open_without_u


def parse_args(argv):
    argv = argv[argv.index("--") + 1:] if "--" in argv else []
    positions, exports, inputs = None, {}, []
    i = 0
    while i < len(argv):
        if argv[i] == "--positions":
            positions = argv[i + 1]
            i += 2
        elif argv[i] == "--export":
            src, dst = argv[i + 1].split("=", 1)
            exports[src] = dst
            i += 2
        else:
            inputs.append(argv[i])
            i += 1
    if positions is None or not inputs:
        sys.exit("usage: ... -- --positions OUT.csv [--export IN.bvh=OUT.bvh] IN.bvh [...]")
    return positions, exports, inputs


def clear_scene():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)
    for arm in list(bpy.data.armatures):
        bpy.data.armatures.remove(arm)
    for act in list(bpy.data.actions):
        bpy.data.actions.remove(act)


def import_file(path):
    clear_scene()
    bpy.ops.import_anim.bvh(filepath=path, axis_forward="Y", axis_up="Z", global_scale=1.0, rotate_mode="NATIVE",
                            frame_start=1, use_fps_scale=False, update_scene_fps=True, update_scene_duration=True)
    arm = [o for o in bpy.context.scene.objects if o.type == "ARMATURE"]
    assert len(arm) == 1, path
    return arm[0]


def frame_count(path):
    with builtins.open(path) as f:
        for line in f:
            words = line.split()
            if len(words) == 2 and words[0].lower() == "frames:":
                return int(words[1])
    sys.exit(path + ": no Frames: line")


def main():
    positions, exports, inputs = parse_args(sys.argv)
    rows = ["file,frame,joint,x,y,z"]
    for path in inputs:
        obj = import_file(path)
        frames = frame_count(path)
        scene = bpy.context.scene
        if path in exports:
            bpy.ops.object.select_all(action="DESELECT")
            obj.select_set(True)
            bpy.context.view_layer.objects.active = obj
            bpy.ops.export_anim.bvh(filepath=exports[path], frame_start=1, frame_end=frames)
        name = os.path.basename(path)
        for f in range(frames):
            scene.frame_set(f + 1)
            bpy.context.view_layer.update()
            for pb in obj.pose.bones:
                head = obj.matrix_world @ pb.head
                rows.append("%s,%d,%s,%.6f,%.6f,%.6f" % (name, f, pb.name, head[0], head[1], head[2]))
    with builtins.open(positions, "w") as out:
        out.write("\n".join(rows) + "\n")


main()
