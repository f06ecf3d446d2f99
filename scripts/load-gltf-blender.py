# Imports a GLB into Blender (headless) and prints what Blender built: objects, vertex, edge and
# face counts, shape keys (our morph targets), actions and the ball's path. A manual check (CI
# does not install Blender):
#
#   blender -b --factory-startup --python scripts/load-gltf-blender.py -- out/goal/scene.glb
#
# Blender is Z-up: a glTF point (x, y, z) shows as (x, -z, y).
import sys

try:
    import numpy

    # Debian pairs Blender 3.4 with a numpy that dropped this alias, which its glTF importer uses.
    if "bool" not in numpy.__dict__:
        numpy.bool = bool
except ImportError:
    pass

import bpy

path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
scene = bpy.context.scene
for o in bpy.data.objects:
    line = f"{o.name}: {o.type}"
    if o.type == "MESH":
        keys = o.data.shape_keys.key_blocks if o.data.shape_keys else []
        line += (
            f", {len(o.data.vertices)} vertices, {len(o.data.edges)} edges,"
            f" {len(o.data.polygons)} faces, {len(keys)} shape keys"
        )
    print(line)
for a in bpy.data.actions:
    print(f"action {a.name}: frames {a.frame_range[0]:.0f}..{a.frame_range[1]:.0f} at {scene.render.fps} fps")
ball = bpy.data.objects.get("ball")
if ball and ball.animation_data and ball.animation_data.action:
    end = int(ball.animation_data.action.frame_range[1])
    for f in (0, end // 2, end):
        scene.frame_set(f)
        p = ball.matrix_world.translation
        print(f"ball at frame {f}: ({p.x:.2f}, {p.y:.2f}, {p.z:.2f})")
