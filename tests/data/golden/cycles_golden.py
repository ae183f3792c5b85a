"""Renders a Trillium JSON scene with Blender Cycles, the independent renderer of the goldens.

Run by Blender 3.4 (Debian 12's `blender` package), in the background:

    blender -b --factory-startup -noaudio --python-exit-code 1 \
        -P tests/data/golden/cycles_golden.py -- SCENE.json OUT.exr [--spp N] [--seed S] \
        [--masks MASKS.exr] [--min-floor-elevation DEG]

It writes OUT.exr: linear float32 RGBA, row 0 at the top, A the coverage, the settings of
tests/data/golden/README.md (direct lighting only, a box filter over each pixel's square,
nearest environment texels, no clamping, no denoising). With --masks it also writes the pixel
masks of the same README from one ray per pixel centre.

What it supports is what the goldens use, and it refuses the rest rather than render something
else: binary little-endian PLY meshes with per-vertex normals and identity rotation, Lambert
materials, and metallic-roughness materials with metallic 1 and base colour 1 (Fresnel is then 1,
so Cycles' GGX Glossy BSDF is the same lobe), optionally with a tangent-space normal texture at
scale 1. Conventions (docs/design.md section 1): Blender (X, Y, Z) = glTF (x, -z, y); the ground's
texture coordinates are (x, z) / uv_scale with tangent +x, so in Blender's coordinates they are
(X, -Y) / uv_scale, and Blender's image rows run bottom-up, which turns v into 1 - v: the UVs
(X, Y) / uv_scale sample the same texel (the map repeats), and their tangent +X and bitangent +Y
(glTF -z) are Trillium's.
"""
import json
import math
import os
import sys

import bpy
import numpy as np
from mathutils import Matrix, Vector


def fail(msg):
    raise SystemExit("cycles_golden.py: " + msg)


def to_blender(p):
    """glTF world coordinates to Blender's."""
    return (p[0], -p[2], p[1])


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) < 2:
        fail("usage: -- SCENE.json OUT.exr [--spp N] [--seed S] [--masks M.exr] "
             "[--min-floor-elevation DEG]")
    opts = {"scene": argv[0], "out": argv[1], "spp": 1024, "seed": 0, "masks": None,
            "min_floor_elevation": 0.0}
    i = 2
    while i < len(argv):
        key = argv[i].lstrip("-").replace("-", "_")
        if key not in opts or i + 1 >= len(argv):
            fail("unknown or incomplete option " + argv[i])
        opts[key] = type(opts[key] if opts[key] is not None else "")(argv[i + 1])
        i += 2
    return opts


def read_ply(path):
    """Positions and normals of a binary little-endian PLY of triangles."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header\n")
    if end < 0:
        fail(path + ": no PLY header")
    header = data[:end].decode("ascii").split("\n")
    if "format binary_little_endian 1.0" not in header:
        fail(path + ": only binary little-endian PLY is supported")
    props, counts = [], {}
    element = None
    for line in header:
        w = line.split()
        if w[:1] == ["element"]:
            element = w[1]
            counts[element] = int(w[2])
        elif w[:1] == ["property"] and element == "vertex":
            props.append(w[1])
    if props != ["float"] * 6 or "face" not in counts:
        fail(path + ": expected vertex x y z nx ny nz as float and a face list")
    nv, nf = counts["vertex"], counts["face"]
    body = data[end + len(b"end_header\n"):]
    verts = np.frombuffer(body, "<f4", nv * 6).reshape(nv, 6)
    faces = np.frombuffer(body[nv * 24:], np.dtype([("n", "u1"), ("i", "<i4", 3)]), nf)
    if np.any(faces["n"] != 3):
        fail(path + ": only triangles are supported")
    return verts[:, :3].astype(np.float64), verts[:, 3:].astype(np.float64), faces["i"]


def make_mesh(name, positions, triangles, normals=None, uvs=None):
    me = bpy.data.meshes.new(name)
    me.vertices.add(len(positions))
    me.vertices.foreach_set("co", np.asarray([to_blender(p) for p in positions]).ravel())
    nf = len(triangles)
    me.loops.add(3 * nf)
    me.loops.foreach_set("vertex_index", np.asarray(triangles, np.int32).ravel())
    me.polygons.add(nf)
    me.polygons.foreach_set("loop_start", np.arange(0, 3 * nf, 3, dtype=np.int32))
    me.polygons.foreach_set("loop_total", np.full(nf, 3, np.int32))
    me.update()
    if uvs is not None:
        layer = me.uv_layers.new(name="UVMap")
        per_loop = np.asarray(uvs)[np.asarray(triangles).ravel()]
        layer.data.foreach_set("uv", per_loop.ravel())
    me.polygons.foreach_set("use_smooth", np.ones(nf, bool))
    if normals is not None:
        me.use_auto_smooth = True
        me.normals_split_custom_set_from_vertices([to_blender(n) for n in normals])
    obj = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def make_material(name, desc, scene_dir):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nt = mat.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    kind = desc.get("type")
    if kind == "lambert":
        bsdf = nt.nodes.new("ShaderNodeBsdfDiffuse")
        bsdf.inputs["Color"].default_value = (*desc["albedo"], 1.0)
        bsdf.inputs["Roughness"].default_value = 0.0
    elif kind == "metallic-roughness":
        if desc.get("metallic") != 1.0 or list(desc.get("base_color")) != [1.0, 1.0, 1.0]:
            fail(name + ": only metallic 1 with base colour 1 (Fresnel 1) matches Cycles' Glossy")
        bsdf = nt.nodes.new("ShaderNodeBsdfGlossy")
        bsdf.distribution = "GGX"
        bsdf.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
        bsdf.inputs["Roughness"].default_value = float(desc["roughness"])  # Cycles squares it
    else:
        fail(name + ": material type %r is not supported" % kind)
    if "normal_texture" in desc:
        if desc.get("normal_scale", 1.0) != 1.0:
            fail(name + ": only normal_scale 1 is supported")
        tex = nt.nodes.new("ShaderNodeTexImage")
        tex.image = bpy.data.images.load(os.path.join(scene_dir, desc["normal_texture"]))
        tex.image.colorspace_settings.name = "Non-Color"
        tex.interpolation = "Linear"  # bilinear with REPEAT, as glTF's default sampler
        tex.extension = "REPEAT"
        nmap = nt.nodes.new("ShaderNodeNormalMap")
        nmap.space = "TANGENT"
        nmap.uv_map = "UVMap"
        nt.links.new(tex.outputs["Color"], nmap.inputs["Color"])
        nt.links.new(nmap.outputs["Normal"], bsdf.inputs["Normal"])
    nt.links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    return mat


def add_meshes(scene_json, scene_dir, materials):
    for k, m in enumerate(scene_json["meshes"]):
        t = m.get("transform", {})
        if any(a != 0 for a in t.get("rotate_deg", [0, 0, 0])):
            fail("mesh %d: only identity rotations are supported" % k)
        s = float(t.get("scale", 1.0))
        d = np.asarray(t.get("translate", [0, 0, 0]), np.float64)
        pos, nrm, tri = read_ply(os.path.join(scene_dir, m["file"]))
        obj = make_mesh("mesh%d" % k, pos * s + d, tri, normals=nrm)
        obj.data.materials.append(materials[m["material"]])
        obj["trillium_id"] = 1


def add_ground(g, materials):
    h, y, s = float(g["half_size"]), float(g.get("height", 0.0)), float(g.get("uv_scale", 1.0))
    corners = [(-h, y, -h), (-h, y, h), (h, y, h), (h, y, -h)]
    # Blender UV (X, Y) / s = (x, -z) / s: see the module's docstring.
    uvs = [(p[0] / s, -p[2] / s) for p in corners]
    obj = make_mesh("ground", corners, [(0, 1, 2), (0, 2, 3)], uvs=uvs)
    obj.data.materials.append(materials[g["material"]])
    obj["trillium_id"] = 2
    # The ground is a slab: a black underside 1 mm below blocks the light from below its plane.
    # Trillium's reference takes light only from above a surface's geometric plane; without the
    # underside, Cycles would light a normal-mapped floor's tilted lobes from under the floor.
    below = [(p[0], p[1] - 1e-3, p[2]) for p in corners]
    under = make_mesh("ground underside", below, [(0, 2, 1), (0, 3, 2)])
    black = bpy.data.materials.new("underside")
    black.use_nodes = True
    black.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0, 0, 0, 1)
    black.node_tree.nodes["Principled BSDF"].inputs["Specular"].default_value = 0.0
    under.data.materials.append(black)
    under["trillium_id"] = 2


def add_world(env, scene_dir):
    world = bpy.data.worlds.new("environment")
    bpy.context.scene.world = world
    world.use_nodes = True
    nt = world.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputWorld")
    bg = nt.nodes.new("ShaderNodeBackground")
    bg.inputs["Strength"].default_value = float(env.get("intensity", 1.0))
    tex = nt.nodes.new("ShaderNodeTexEnvironment")
    tex.image = bpy.data.images.load(os.path.join(scene_dir, env["file"]))
    tex.interpolation = "Closest"  # each texel a constant patch
    tex.projection = "EQUIRECTANGULAR"
    rot = float(env.get("rotation_deg", 0.0))
    if rot != 0.0:
        coords = nt.nodes.new("ShaderNodeTexCoord")
        mapping = nt.nodes.new("ShaderNodeMapping")
        mapping.inputs["Rotation"].default_value = (0.0, 0.0, math.radians(rot))
        nt.links.new(coords.outputs["Generated"], mapping.inputs["Vector"])
        nt.links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
    nt.links.new(tex.outputs["Color"], bg.inputs["Color"])
    nt.links.new(bg.outputs["Background"], out.inputs["Surface"])


def camera_basis(cam):
    """Position, view direction, right and up in glTF coordinates (docs/design.md section 1)."""
    p = np.asarray(cam["position"], np.float64)
    f = np.asarray(cam["target"], np.float64) - p
    f /= np.linalg.norm(f)
    r = np.cross(f, np.asarray(cam["up"], np.float64))
    r /= np.linalg.norm(r)
    return p, f, r, np.cross(r, f)


def add_camera(cam):
    p, f, r, u = camera_basis(cam)
    data = bpy.data.cameras.new("camera")
    data.sensor_fit = "VERTICAL"
    data.angle_y = math.radians(float(cam["fov_y_deg"]))
    obj = bpy.data.objects.new("camera", data)
    bpy.context.scene.collection.objects.link(obj)
    x, y, z = Vector(to_blender(r)), Vector(to_blender(u)), -Vector(to_blender(f))
    m = Matrix.Identity(4)
    for row in range(3):
        m[row][0], m[row][1], m[row][2], m[row][3] = x[row], y[row], z[row], to_blender(p)[row]
    obj.matrix_world = m
    bpy.context.scene.camera = obj


def configure_cycles(width, height, spp, seed):
    sc = bpy.context.scene
    sc.render.engine = "CYCLES"
    c = sc.cycles
    c.device = "CPU"
    c.samples = spp
    c.seed = seed
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    # Direct lighting only: the camera ray's surface is lit by the environment (light sampling
    # and the BSDF's own ray, combined by MIS), and nothing bounces further.
    c.max_bounces = 0
    c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = c.volume_bounces = 0
    c.transparent_max_bounces = 0
    c.sample_clamp_direct = c.sample_clamp_indirect = 0.0
    c.blur_glossy = 0.0
    sc.render.film_transparent = True
    sc.render.resolution_x, sc.render.resolution_y = width, height
    sc.render.resolution_percentage = 100
    sc.view_settings.view_transform = "Standard"
    sc.view_settings.look = "None"
    sc.view_settings.exposure = 0.0
    sc.view_settings.gamma = 1.0
    s = sc.render.image_settings
    s.file_format, s.color_mode, s.color_depth, s.exr_codec = "OPEN_EXR", "RGBA", "32", "ZIP"


def write_exr(path, rgba_top_down):
    """A float RGBA image (rows top-down), atomically, as the render is written (ZIP EXR)."""
    h, w, _ = rgba_top_down.shape
    img = bpy.data.images.new("out", w, h, alpha=True, float_buffer=True)
    img.colorspace_settings.name = "Non-Color"  # written as stored, no view transform
    img.pixels.foreach_set(np.ascontiguousarray(rgba_top_down[::-1]).astype(np.float32).ravel())
    tmp = path + ".tmp.exr"
    img.save_render(tmp, scene=bpy.context.scene)
    os.replace(tmp, path)


def erode(mask, n):
    """n passes of a 3 x 3 minimum filter, the border replicated."""
    m = mask.copy()
    for _ in range(n):
        p = np.pad(m, 1, mode="edge")
        m = np.logical_and.reduce([p[dy:dy + m.shape[0], dx:dx + m.shape[1]]
                                   for dy in range(3) for dx in range(3)])
    return m


def centre_masks(cam, width, height, alpha, min_floor_elevation_deg):
    """R every pixel, G the interior, B what the pixel centre sees (0 nothing, 1 mesh, 2 ground).

    Interior: covered (alpha >= 0.999, eroded by 2 px) and more than 2 px (Chebyshev) from a
    change of object between 4-neighbours or a relative depth jump over 2 % between two mesh
    pixels; ground pixels also need a view at least min_floor_elevation above the floor."""
    p, f, r, u = camera_basis(cam)
    tan_y = math.tan(math.radians(float(cam["fov_y_deg"])) / 2)
    tan_x = tan_y * width / height
    sc = bpy.context.scene
    deps = bpy.context.evaluated_depsgraph_get()
    oid = np.zeros((height, width), np.int32)
    depth = np.zeros((height, width))
    elevation = np.zeros((height, width))
    origin = Vector(to_blender(p))
    for i in range(height):
        for j in range(width):
            d = (f + (2 * (j + 0.5) / width - 1) * tan_x * r +
                 (1 - 2 * (i + 0.5) / height) * tan_y * u)
            d /= np.linalg.norm(d)
            hit, loc, _, _, obj, _ = sc.ray_cast(deps, origin, Vector(to_blender(d)))
            if hit:
                oid[i, j] = int(obj.original.get("trillium_id", 0))
                depth[i, j] = (loc - origin).length
                elevation[i, j] = math.degrees(math.asin(max(-1.0, min(1.0, -d[1]))))
    edge = np.zeros_like(oid, bool)
    for ax in (0, 1):
        a = oid.take(range(oid.shape[ax] - 1), axis=ax)
        b = oid.take(range(1, oid.shape[ax]), axis=ax)
        za = depth.take(range(depth.shape[ax] - 1), axis=ax)
        zb = depth.take(range(1, depth.shape[ax]), axis=ax)
        jump = np.abs(za - zb) / np.maximum(np.minimum(za, zb), 1e-9) > 0.02
        flag = (a != b) | ((a == 1) & (b == 1) & jump)
        pad = [(0, 0), (0, 0)]
        pad[ax] = (0, 1)
        edge |= np.pad(flag, pad)
        pad[ax] = (1, 0)
        edge |= np.pad(flag, pad)
    near_edge = ~erode(~edge, 2)
    interior = erode(alpha >= 0.999, 2) & ~near_edge
    interior &= (oid != 2) | (elevation >= min_floor_elevation_deg)
    return np.stack([np.ones_like(depth), interior.astype(np.float64), oid.astype(np.float64),
                     np.ones_like(depth)], axis=-1)


def main():
    o = parse_args()
    scene_dir = os.path.dirname(os.path.abspath(o["scene"]))
    with open(o["scene"]) as fh:
        scene_json = json.load(fh)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    materials = {k: make_material(k, v, scene_dir) for k, v in scene_json["materials"].items()}
    add_meshes(scene_json, scene_dir, materials)
    if "ground" in scene_json:
        add_ground(scene_json["ground"], materials)
    add_world(scene_json["environment"], scene_dir)
    w, h = int(scene_json["image"]["width"]), int(scene_json["image"]["height"])
    add_camera(scene_json["camera"])
    configure_cycles(w, h, o["spp"], o["seed"])
    bpy.ops.render.render()
    result = bpy.data.images["Render Result"]
    tmp = o["out"] + ".tmp.exr"
    result.save_render(tmp)
    os.replace(tmp, o["out"])
    if o["masks"]:
        # The render's alpha (coverage), read back from the file: in the background the Render
        # Result holds no pixels that Python can read.
        back = bpy.data.images.load(os.path.abspath(o["out"]))
        rgba = np.asarray(back.pixels[:], np.float64).reshape(h, w, 4)[::-1]
        masks = centre_masks(scene_json["camera"], w, h, rgba[..., 3], o["min_floor_elevation"])
        write_exr(o["masks"], masks)


main()
