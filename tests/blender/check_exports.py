"""Imports a hand-render glTF and BVH export into Blender headless and checks them.

Run (see the README's "Exports in Blender"):
    PYTHONPATH=DIR blender -b --python tests/blender/check_exports.py -- CLIP.glb CLIP.bvh FRAME OUT.png

DIR holds numpy < 1.24 (`pip install --target DIR numpy==1.23.5`), which Debian's Blender
3.4 glTF importer needs. FRAME is the clip frame to check (0-based). Checks, each printed:
- every body node's origin and orientation in Blender at FRAME equal the file's own node
  transforms (glTF's +Y up is Blender's +Z up) within 0.1 mm and 0.05 degrees;
- the skin's and the muscles' vertices, as Blender's armature deforms them at FRAME, equal
  the file's linear blend skinning within 0.1 mm;
- every BVH joint's head at FRAME lies on the glTF node's origin within 0.1 mm;
then renders FRAME to OUT.png. Exits 1 on the first failed check.
"""

import builtins
import json
import math
import struct
import sys

import bpy
import mathutils

glb_path, bvh_path, frame, out_png = sys.argv[sys.argv.index("--") + 1:][:4]
frame = int(frame)


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


def read_glb(path):
    data = open(path, "rb").read()
    json_len = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + json_len])
    bin_start = 20 + json_len + 8
    return doc, data[bin_start:]


doc, blob = read_glb(glb_path)
SIZES = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}
FORMATS = {5126: "f", 5123: "H", 5125: "I"}


def accessor(i):
    a = doc["accessors"][i]
    view = doc["bufferViews"][a["bufferView"]]
    n = SIZES[a["type"]]
    fmt = FORMATS[a["componentType"]]
    values = struct.unpack_from("<%d%s" % (a["count"] * n, fmt), blob, view["byteOffset"])
    return [values[k * n:(k + 1) * n] for k in range(a["count"])]


# The file's own node transforms at FRAME (glTF axes).
nodes = doc["nodes"]
local = []
for n in nodes:
    t = mathutils.Vector(n.get("translation", [0, 0, 0]))
    local.append([t, mathutils.Quaternion((1, 0, 0, 0))])
for channel in doc["animations"][0]["channels"]:
    sampler = doc["animations"][0]["samplers"][channel["sampler"]]
    value = accessor(sampler["output"])[frame]
    node = channel["target"]["node"]
    if channel["target"]["path"] == "rotation":
        x, y, z, w = value
        local[node][1] = mathutils.Quaternion((w, x, y, z))
    else:
        local[node][0] = mathutils.Vector(value)
parent = {c: i for i, n in enumerate(nodes) for c in n.get("children", [])}
Y_UP_TO_Z_UP = mathutils.Matrix(((1, 0, 0, 0), (0, 0, -1, 0), (0, 1, 0, 0), (0, 0, 0, 1)))


def world(i):
    t, q = local[i]
    m = mathutils.Matrix.Translation(t) @ q.to_matrix().to_4x4()
    return world(parent[i]) @ m if i in parent else m


# Blender turns each object's own axes up too: a node's world matrix W is C W C^-1 there.
expected = {
    n["name"]: Y_UP_TO_Z_UP @ world(i) @ Y_UP_TO_Z_UP.inverted()
    for i, n in enumerate(nodes)
    if "skin" not in n
}

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
# The importer turns key times into frames at the scene's rate.
scene.render.fps = round(doc["animations"][0]["extras"]["fps"])
bpy.ops.import_scene.gltf(filepath=glb_path)
first = round(min(fc.range()[0] for a in bpy.data.actions for fc in a.fcurves))
scene.frame_set(first + frame)

worst_mm, worst_deg = 0.0, 0.0
for name, m in expected.items():
    obj = bpy.data.objects.get(name)
    if obj is None:
        fail("no object %s" % name)
    got = obj.matrix_world
    worst_mm = max(worst_mm, (got.translation - m.translation).length * 1000)
    difference = got.to_quaternion().rotation_difference(m.to_quaternion())
    angle = math.degrees(difference.angle)
    worst_deg = max(worst_deg, min(angle, 360 - angle))
print("glTF nodes at frame %d: worst %.4f mm, %.4f degrees" % (frame, worst_mm, worst_deg))
if worst_mm > 0.1 or worst_deg > 0.05:
    fail("the glTF's nodes moved off the file's transforms")

# Skinned meshes: Blender's deformation against the file's linear blend.
skin = doc["skins"][0]
binds = [mathutils.Matrix([b[0:4], b[4:8], b[8:12], b[12:16]]).transposed()
         for b in accessor(skin["inverseBindMatrices"])]
joint_world = [Y_UP_TO_Z_UP @ world(j) @ binds[k] for k, j in enumerate(skin["joints"])]
for n in nodes:
    if "skin" not in n:
        continue
    primitive = doc["meshes"][n["mesh"]]["primitives"][0]
    attributes = primitive["attributes"]
    positions = accessor(attributes["POSITION"])
    joints = accessor(attributes["JOINTS_0"])
    weights = accessor(attributes["WEIGHTS_0"])
    obj = bpy.data.objects[n["name"]]
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).to_mesh()
    if len(evaluated.vertices) != len(positions):
        fail("%s has %d vertices in Blender, %d in the file" % (n["name"], len(evaluated.vertices), len(positions)))
    # Blender merges no vertices on import here, but its order may differ: compare as sets of
    # nearest points would be slow; the importer keeps glTF's order for one primitive.
    worst = 0.0
    for v, p, j, w in zip(evaluated.vertices, positions, joints, weights):
        blended = mathutils.Vector((0, 0, 0))
        for k in range(4):
            if w[k] > 0:
                blended += w[k] * (joint_world[j[k]] @ mathutils.Vector(p))
        worst = max(worst, ((obj.matrix_world @ v.co) - blended).length * 1000)
    print("%s: %d vertices, deformed within %.4f mm of the file's blend at frame %d"
          % (n["name"], len(positions), worst, frame))
    if worst > 0.1:
        fail("%s deforms off the file's skinning" % n["name"])

# The BVH, into the same scene: its joints' heads on the glTF's node origins.
real_open = builtins.open
builtins.open = lambda f, mode="r", *a, **k: real_open(f, mode.replace("U", ""), *a, **k)
bpy.ops.import_anim.bvh(filepath=bvh_path, frame_start=first, use_fps_scale=False)
builtins.open = real_open
armature = [o for o in bpy.data.objects if o.type == "ARMATURE" and o.name != "bodies"][0]
# Blender's BVH importer keys the file's first frame one after `frame_start`.
scene.frame_set(first + frame + 1)
worst = 0.0
for bone in armature.pose.bones:
    name = bone.name.replace("_", ".")
    head = armature.matrix_world @ bone.head
    worst = max(worst, (head - expected[name].translation).length * 1000)
print("BVH joints at frame %d: worst %.4f mm from the glTF's" % (frame, worst))
if worst > 0.1:
    fail("the BVH's joints are not where the glTF's nodes are")
armature.hide_render = True
scene.frame_set(first + frame)

# A picture: the workbench engine, a camera behind the back of the hand (+Y in Blender is
# glTF's -Z: the palm faces away), the hand upright.
scene.render.engine = "BLENDER_WORKBENCH"
scene.render.resolution_x, scene.render.resolution_y = 480, 270
camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
scene.collection.objects.link(camera)
camera.location = (0.0, 0.45, 0.09)
camera.rotation_euler = (math.radians(90), 0, math.radians(180))
scene.camera = camera
scene.render.filepath = out_png
bpy.ops.render.render(write_still=True)
print("OK: rendered", out_png)
