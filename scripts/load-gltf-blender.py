# Imports a deforma GLB into Blender (headless) the way a person should in the GUI, and prints
# what Blender built: objects, vertex, edge and face counts, shape keys (our morph targets),
# actions and the ball's path. With --render PNG it also renders one frame with Workbench from
# the file's camera, and with --json it prints one JSON object instead of the text.
#
#   blender -b --factory-startup --python scripts/load-gltf-blender.py -- out/goal/scene.glb
#   blender -b --factory-startup --python scripts/load-gltf-blender.py -- out/goal/scene.glb \
#       --render out/goal/blender.png --frame 20 --json
#
# What it sets, and a GUI user sets by hand (File > Import > glTF 2.0):
# - the scene's frame rate to the file's (asset.extras.fps) before importing, so one glTF frame
#   is one Blender frame (Blender's importer converts seconds with the scene's rate, 24 by
#   default); the frame range to the animation's;
# - Shading: "Smooth Shading", so Blender computes each frame's normals from its shape (the
#   importer would keep the first frame's normals for every shape key: dark dimples on the sea);
# - Lighting Mode: "Non-Standard" (COMPAT), so the file's sun keeps its strength (3);
# - the imported camera `view` as the scene's camera (the importer does not make it active:
#   select it and press Ctrl+Numpad 0).
#
# Blender is Z-up: a glTF point (x, y, z) shows as (x, -z, y). Debian's Blender needs Debian's
# python3-numpy for its glTF importer.
import json
import struct
import sys

try:
    import numpy

    # Debian 12 pairs Blender 3.4 with numpy 1.24, which dropped the alias `numpy.bool` that
    # Blender 3.4's glTF importer uses.
    if "bool" not in numpy.__dict__:
        numpy.bool = bool
except ImportError:
    sys.exit(
        "Blender's glTF importer needs numpy: on Debian or Ubuntu, `apt-get install python3-numpy`"
    )

import bpy

args = sys.argv[sys.argv.index("--") + 1 :]
path = args[0]
render = args[args.index("--render") + 1] if "--render" in args else None
frame = int(args[args.index("--frame") + 1]) if "--frame" in args else None
as_json = "--json" in args

with open(path, "rb") as f:
    head = f.read(20)
    magic, _, _, json_len, kind = struct.unpack("<4sIII4s", head)
    if magic != b"glTF" or kind != b"JSON":
        sys.exit(f"{path} is not a binary glTF file")
    gltf = json.loads(f.read(json_len))
fps = gltf.get("asset", {}).get("extras", {}).get("fps", 24)

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
# Blender keeps an integer rate and a divisor: 60 = 60 / 1, 29.97 = 30 / 1.001.
scene.render.fps = max(1, round(fps))
scene.render.fps_base = scene.render.fps / fps
bpy.ops.import_scene.gltf(
    filepath=path, import_shading="SMOOTH", convert_lighting_mode="COMPAT"
)
camera = bpy.data.objects.get("view")
if camera is not None:
    scene.camera = camera
ends = [a.frame_range[1] for a in bpy.data.actions]
if ends:
    scene.frame_start = 0
    scene.frame_end = int(max(ends))

report = {"objects": [], "actions": [], "fps": fps, "scene_camera": scene.camera.name if scene.camera else None}
for o in bpy.data.objects:
    entry = {"name": o.name, "type": o.type}
    if o.type == "MESH":
        keys = o.data.shape_keys.key_blocks if o.data.shape_keys else []
        entry.update(
            vertices=len(o.data.vertices),
            edges=len(o.data.edges),
            faces=len(o.data.polygons),
            shape_keys=len(keys),
            colour_attributes=len(o.data.color_attributes),
        )
    if o.type == "LIGHT":
        entry.update(light=o.data.type, energy=o.data.energy)
    report["objects"].append(entry)
for a in bpy.data.actions:
    report["actions"].append(
        {"name": a.name, "first": a.frame_range[0], "last": a.frame_range[1]}
    )
ball = bpy.data.objects.get("ball")
if ball and ball.animation_data and ball.animation_data.action:
    end = int(ball.animation_data.action.frame_range[1])
    path_ = []
    for f in (0, end // 2, end):
        scene.frame_set(f)
        p = ball.matrix_world.translation
        # Back to glTF axes: Blender (x, y, z) is glTF (x, z, -y).
        path_.append({"frame": f, "gltf": [p.x, p.z, -p.y], "blender": [p.x, p.y, p.z]})
    report["ball"] = path_

if render:
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "VERTEX"
    scene.render.resolution_x, scene.render.resolution_y = 640, 360
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = True
    scene.frame_set(frame if frame is not None else scene.frame_start)
    scene.render.filepath = render
    bpy.ops.render.render(write_still=True)
    # Which pixels each object covers: render again with the others hidden, and count the
    # pixels that are not transparent.
    counts = {}
    meshes = [o for o in bpy.data.objects if o.type == "MESH"]
    for o in meshes:
        for other in meshes:
            other.hide_render = other is not o
        scene.render.filepath = render + f".{o.name}.png"
        bpy.ops.render.render(write_still=True)
        img = bpy.data.images.load(scene.render.filepath)
        alpha = numpy.array(img.pixels[:]).reshape(-1, 4)[:, 3]
        counts[o.name] = int((alpha > 0.5).sum())
        bpy.data.images.remove(img)
    for o in meshes:
        o.hide_render = False
    report["render"] = {"file": render, "frame": scene.frame_current, "pixels": counts}

if as_json:
    print("DEFORMA-BLENDER " + json.dumps(report))
else:
    for o in report["objects"]:
        line = f"{o['name']}: {o['type']}"
        if o["type"] == "MESH":
            line += (
                f", {o['vertices']} vertices, {o['edges']} edges, {o['faces']} faces,"
                f" {o['shape_keys']} shape keys"
            )
        if o["type"] == "LIGHT":
            line += f", {o['light']} of strength {o['energy']:g}"
        print(line)
    for a in report["actions"]:
        print(f"action {a['name']}: frames {a['first']:.0f}..{a['last']:.0f} at {fps:g} fps")
    print(f"scene camera: {report['scene_camera']}")
    for p in report.get("ball", []):
        x, y, z = p["blender"]
        print(f"ball at frame {p['frame']}: ({x:.2f}, {y:.2f}, {z:.2f})")
    if render:
        print(f"rendered frame {report['render']['frame']} to {render}: pixels {report['render']['pixels']}")
