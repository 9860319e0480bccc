"""Rendered scenes for perch: Blender's Cycles path tracer with its physical
(Nishita) sky, textured cumulus layers, and a camera at the gripper looking up
at a round bar. No code of perch's draws a pixel of these frames.

Run by `scripts/render-scenes.sh` (which installs Blender and numpy from
Debian when missing):

    blender -b --python-exit-code 1 -P scripts/render_scenes.py -- \
        --out DIR [--per-kind N] [--kinds a,b] [--shard K/N] [--samples S] \
        [--lens CONFIG.toml]

With --lens (a perch configuration's [lens] section: OpenCV's pinhole or
fisheye model), every frame is seen through that lens: Cycles renders an
equidistant fisheye wide enough for it, and `wide_lens.warp` makes the
lens's frame of it. The bars are sized for the lens's fx, and the truth is
what the pinhole camera with the lens's fx, fy, cx, cy sees: the view perch
reports in with the matching [lens].

For every scene, DIR gets NAME.png (the judged frame: 8-bit Y, the camera's
exposure, gamma and noise), NAME.prev.png (the frame before it: the same view
with its own noise, as the chip binarizes each frame with the threshold of the
one before) and NAME.json (the scene's parameters and its truth). NAME is
KIND-SEED. The truth comes from the geometry: the two contour generators of
the cylinder (the lines where the tangent planes through the camera's centre
touch it) projected into the frame; the bar's line is their middle and its
apparent diameter their distance, in perch's convention (x = col + 0.5 - W/2,
y = row + 0.5 - H/2, y down; x cos(theta) + y sin(theta) = rho, theta in
[0, 180)). Negatives have "truth": null.

A scene's parameters depend only on its kind and seed (Python's own seeded
generator), so any shard renders the same scene on any machine.
"""
import argparse
import json
import math
import os
import random
import sys

import bpy
import numpy as np
from mathutils import Matrix, Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import wide_lens  # noqa: E402

W, H = 640, 480
# The OV7670 module's lens: about 60 degrees across the frame's width.
HFOV_DEG = 60.0
F_PX = (W / 2) / math.tan(math.radians(HFOV_DEG / 2))
# The pinhole view the truth is in: fx, fy, cx, cy (OpenCV's pixels). The
# lens's own with --lens.
VIEW = {"fx": F_PX, "fy": F_PX, "cx": W / 2 - 0.5, "cy": H / 2 - 0.5}
LENS = None

# The kinds: (name, is_negative). The judging split is seeds >= JUDGE_FROM_SEED
# of every kind (perch_sim::rendered::JUDGE_FROM_SEED); seeds below it are the
# tuning split.
JUDGE_FROM_SEED = 16
KINDS = [
    ("steel", False),        # painted steel, daylight with cumulus
    ("metal", False),        # bare metal pipe reflecting the sky
    ("wood", False),         # wooden dowel
    ("plastic", False),      # plastic tube, light or coloured
    ("overcast", False),     # a full grey cloud deck
    ("dusk", False),         # sun near or below the horizon
    ("backlit", False),      # the sun in view, behind the bar
    ("tilted", False),       # the drone tilted 5 to 15 degrees
    ("defocus", False),      # a near bar out of the fixed-focus lens's depth
    ("motion", False),       # motion blur of a yawing camera
    ("two-bars", False),     # two bars at different heights: the nearer is the answer
    ("empty-sky", True),     # clouds alone
    ("empty-dusk", True),    # a dusk sky alone
    ("far-cable", True),     # one thin cable far away
    ("wires", True),         # a pair of thin parallel wires
    ("branches", True),      # a crooked twig
]
KIND_NAMES = [k for k, _ in KINDS]


def args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="render_scenes.py")
    p.add_argument("--out", required=True)
    p.add_argument("--per-kind", type=int, default=32)
    p.add_argument("--first-seed", type=int, default=0)
    p.add_argument("--kinds", default=",".join(KIND_NAMES))
    p.add_argument("--shard", default="1/1", help="K/N: render the seeds s with s mod N = K - 1")
    p.add_argument("--samples", type=int, default=8)
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--lens", help="a perch configuration: render through its [lens]")
    a = p.parse_args(argv)
    if a.lens:
        try:
            a.lens = wide_lens.Lens.from_config(a.lens)
        except (OSError, ValueError) as e:
            p.error(f"--lens {a.lens}: {e}")
    k, n = (int(v) for v in a.shard.split("/"))
    if not 1 <= k <= n:
        p.error(f"--shard {a.shard}: K must be within 1..N")
    a.shard = (k, n)
    for kind in a.kinds.split(","):
        if kind not in KIND_NAMES:
            p.error(f"unknown kind {kind!r} (kinds: {', '.join(KIND_NAMES)})")
    a.kinds = a.kinds.split(",")
    return a


# ---------------------------------------------------------------- the scene


def describe(kind, seed):
    """The parameters of scene (kind, seed): plain data, JSON-ready."""
    rng = random.Random(f"{kind}/{seed}")
    u = rng.uniform
    s = {"kind": kind, "seed": seed}
    # Light: the sun's elevation and azimuth, the clouds' cover.
    s["sun_elevation_deg"] = u(25, 70)
    s["sun_azimuth_deg"] = u(0, 360)
    s["cloud_cover"] = u(0.25, 0.6)
    s["cloud_scale"] = u(0.6, 1.6)
    s["overcast"] = False
    s["sun_in_view"] = False
    if kind in ("overcast",):
        s["overcast"] = True
        s["cloud_cover"] = 1.0
    if kind in ("dusk", "empty-dusk"):
        s["sun_elevation_deg"] = u(-3.0, 4.0)
        s["cloud_cover"] = u(0.0, 0.45)
    if kind == "backlit":
        s["sun_elevation_deg"] = u(68, 80)
        s["sun_in_view"] = True
        s["cloud_cover"] = u(0.0, 0.35)
    # The camera: tilt (pitch and roll), yaw rate during the exposure, focus.
    tilt_max = 15.0 if kind == "tilted" else 2.0
    tilt_min = 5.0 if kind == "tilted" else 0.0
    tilt = u(tilt_min, tilt_max)
    tilt_dir = u(0, 360)
    s["tilt_deg"] = tilt
    s["tilt_dir_deg"] = tilt_dir
    s["yaw_rate_dps"] = u(40, 120) * rng.choice([-1, 1]) if kind == "motion" else 0.0
    s["exposure_s"] = 1 / 30 if kind == "motion" else u(1 / 500, 1 / 60)
    s["defocus"] = kind == "defocus"
    # The camera's response: auto-exposure's target and the sensor's noise.
    s["ae_target"] = u(0.35, 0.55)
    s["read_noise"] = u(0.002, 0.006)
    s["full_well"] = u(4000, 9000)
    # The bars.
    bars = []
    material = {"steel": "painted", "metal": "metal", "wood": "wood", "plastic": "plastic"}.get(kind)
    if kind not in ("empty-sky", "empty-dusk", "far-cable", "wires", "branches"):
        bars.append(bar(rng, material or rng.choice(["painted", "painted", "wood", "plastic", "metal"]),
                        near_defocus=s["defocus"]))
    if kind == "two-bars":
        near = bars[0]
        far = bar(rng, rng.choice(["painted", "wood", "plastic"]))
        # The far bar higher up and thinner in the frame.
        far["distance_m"] = near["distance_m"] * u(1.6, 2.5)
        far["diameter_m"] = near["diameter_m"] * u(0.4, 0.8)
        far["azimuth_deg"] = near["azimuth_deg"] + u(20, 70) * rng.choice([-1, 1])
        far["offset_m"] = u(-0.3, 0.3) * far["distance_m"]
        far["answer"] = False
        bars.append(far)
    if kind == "far-cable":
        bars.append(wire(rng, u(0.004, 0.012), u(3.0, 8.0)))
    if kind == "wires":
        w1 = wire(rng, u(0.003, 0.008), u(1.5, 5.0))
        w2 = dict(w1)
        w2["offset_m"] = w1["offset_m"] + u(0.03, 0.12)
        bars += [w1, w2]
    s["bars"] = bars
    if kind == "branches":
        s["branch"] = branch(rng)
    # Drawn last, so adding it left every earlier draw as it was.
    s["fstop"] = u(1.4, 2.8)
    return s


def bar(rng, material, near_defocus=False):
    u = rng.uniform
    d = u(0.01, 0.06)
    # Apparent diameter 10..58 px: distance within 0.3..2 m where that holds.
    f = VIEW["fx"]
    lo, hi = max(0.3, f * d / 58), min(2.0, f * d / 10)
    if near_defocus:
        hi = min(hi, 0.6)
        lo = min(lo, hi)
    dist = u(lo, hi)
    colours = {
        "painted": rng.choice([(0.05, 0.05, 0.05), (0.3, 0.05, 0.03), (0.04, 0.1, 0.25), (0.35, 0.35, 0.33), (0.5, 0.3, 0.02)]),
        "metal": (0.9, 0.9, 0.92),
        "wood": (0.45, 0.28, 0.14),
        "plastic": rng.choice([(0.8, 0.8, 0.78), (0.1, 0.3, 0.6), (0.7, 0.5, 0.1), (0.05, 0.05, 0.05)]),
    }
    return {
        "material": material,
        "colour": colours[material],
        "roughness": {"painted": u(0.3, 0.6), "metal": u(0.05, 0.3), "wood": u(0.6, 0.9), "plastic": u(0.2, 0.5)}[material],
        "diameter_m": d,
        "distance_m": dist,
        # The axis's direction in the horizontal plane and its offset from the
        # point above the camera (within what keeps it inside the valid region).
        "azimuth_deg": u(0, 180),
        "offset_m": u(-0.12, 0.12) * dist,
        "answer": True,
    }


def wire(rng, d, dist):
    return {"material": "painted", "colour": (0.03, 0.03, 0.03), "roughness": 0.5, "diameter_m": d,
            "distance_m": dist, "azimuth_deg": rng.uniform(0, 180), "offset_m": rng.uniform(-0.1, 0.1) * dist,
            "answer": False}


def branch(rng):
    """A crooked twig: segments joined end to end, each turning."""
    u = rng.uniform
    z = u(0.8, 2.5)
    x, y = u(-0.4, 0.4) * z, u(-0.4, 0.4) * z
    heading = u(0, 360)
    pts = []
    for _ in range(8):
        pts.append((x, y, z + u(-0.05, 0.05)))
        heading += u(-45, 45)
        step = u(0.1, 0.3) * z
        x += step * math.cos(math.radians(heading))
        y += step * math.sin(math.radians(heading))
    # Centred on the view's axis (within a tenth of the height), so the twig
    # crosses the inner circle.
    mx = sum(q[0] for q in pts) / len(pts) - u(-0.1, 0.1) * z
    my = sum(q[1] for q in pts) / len(pts) - u(-0.1, 0.1) * z
    pts = [(q[0] - mx, q[1] - my, q[2]) for q in pts]
    return {"points": pts, "diameter_m": u(0.005, 0.02)}


# ------------------------------------------------------------- the geometry


def camera_rotation(s, t_frac=0.5):
    """The camera's orientation (columns: image right, image up, backwards)
    in world coordinates, at a fraction t_frac of the exposure: looking up
    (+Z), tilted, and yawed about the vertical by the yaw rate."""
    look_up = Matrix(((1, 0, 0), (0, -1, 0), (0, 0, -1)))
    a = math.radians(s["tilt_dir_deg"])
    tilt_axis = Vector((math.cos(a), math.sin(a), 0))
    tilt = Matrix.Rotation(math.radians(s["tilt_deg"]), 3, tilt_axis)
    yaw = Matrix.Rotation(math.radians(s["yaw_rate_dps"] * s["exposure_s"] * (t_frac - 0.5)), 3, "Z")
    return yaw @ tilt @ look_up


def bar_axis(b):
    """A point on the bar's axis and its direction, in world coordinates."""
    a = math.radians(b["azimuth_deg"])
    u = Vector((math.cos(a), math.sin(a), 0))
    n = Vector((-math.sin(a), math.cos(a), 0))
    return n * b["offset_m"] + Vector((0, 0, b["distance_m"])), u


def image_line(point, direction, rot):
    """The image line (theta_deg, rho_px) of a 3D line, in perch's convention."""
    to_cam = rot.transposed()

    def model(v):  # camera coordinates: x right, y down (image), z forward
        c = to_cam @ v
        return Vector((c.x, -c.y, -c.z))

    p, d = model(point), model(direction)
    n = p.cross(d)
    # The plane n·X = 0 meets the view at (n.x/fx)(u − cx) + (n.y/fy)(v − cy)
    # + n.z = 0, with u = x − 0.5 + W/2 (perch's x from OpenCV's u).
    a, b = n.x / VIEW["fx"], n.y / VIEW["fy"]
    ox, oy = VIEW["cx"] + 0.5 - W / 2, VIEW["cy"] + 0.5 - H / 2
    r = math.hypot(a, b)
    theta = math.degrees(math.atan2(b, a))
    rho = (a * ox + b * oy - n.z) / r
    if theta < 0:
        theta += 180
        rho = -rho
    if theta >= 180:
        theta -= 180
        rho = -rho
    return theta, rho


def silhouette(b, rot):
    """The bar's two contour generators' image lines, their middle and their
    distance (the apparent diameter at the frame's centre)."""
    p, u = bar_axis(b)
    p = p - u * p.dot(u)  # the axis's point nearest the camera's centre
    dist = p.length
    r = b["diameter_m"] / 2
    m = u.cross(p).normalized()
    k = math.sqrt(dist * dist - r * r) / dist
    lines = []
    for side in (1, -1):
        t = p * (1 - (r / dist) ** 2) + m * (side * r * k)
        lines.append(image_line(t, u, rot))
    (t1, r1), (t2, r2) = lines
    if t2 - t1 > 90:
        t2, r2 = t2 - 180, -r2
    elif t1 - t2 > 90:
        t2, r2 = t2 + 180, -r2
    theta, rho = (t1 + t2) / 2, (r1 + r2) / 2
    if theta < 0:
        theta, rho = theta + 180, -rho
    if theta >= 180:
        theta, rho = theta - 180, -rho
    return {"theta_deg": theta, "rho_px": rho, "diameter_px": abs(r1 - r2), "edges": lines}


def truth(s):
    rot = camera_rotation(s)
    answers = [silhouette(b, rot) for b in s["bars"] if b["answer"]]
    return answers[0] if answers else None


# ----------------------------------------------------------- Blender scene


def reset():
    bpy.ops.wm.read_factory_settings(use_empty=True)


def material(b):
    m = bpy.data.materials.new("bar")
    m.use_nodes = True
    p = m.node_tree.nodes["Principled BSDF"]
    c = b["colour"]
    p.inputs["Base Color"].default_value = (c[0], c[1], c[2], 1)
    p.inputs["Roughness"].default_value = b["roughness"]
    p.inputs["Metallic"].default_value = 1.0 if b["material"] == "metal" else 0.0
    if b["material"] == "plastic":
        p.inputs["Specular"].default_value = 0.5
        p.inputs["Subsurface"].default_value = 0.05
    if b["material"] == "wood":
        nt = m.node_tree
        noise = nt.nodes.new("ShaderNodeTexWave")
        noise.inputs["Scale"].default_value = 3.0
        noise.inputs["Distortion"].default_value = 6.0
        ramp = nt.nodes.new("ShaderNodeValToRGB")
        ramp.color_ramp.elements[0].color = (c[0] * 0.6, c[1] * 0.6, c[2] * 0.6, 1)
        ramp.color_ramp.elements[1].color = (c[0] * 1.2, c[1] * 1.2, c[2] * 1.2, 1)
        nt.links.new(noise.outputs["Fac"], ramp.inputs["Fac"])
        nt.links.new(ramp.outputs["Color"], p.inputs["Base Color"])
    return m


def add_cylinder(name, centre, direction, diameter, length, mat):
    bpy.ops.mesh.primitive_cylinder_add(vertices=64, radius=diameter / 2, depth=length, location=centre)
    o = bpy.context.active_object
    o.name = name
    o.rotation_mode = "QUATERNION"
    o.rotation_quaternion = Vector((0, 0, 1)).rotation_difference(direction)
    bpy.ops.object.shade_smooth()
    o.data.materials.append(mat)
    return o


def sky(s):
    world = bpy.data.worlds.new("sky")
    bpy.context.scene.world = world
    world.use_nodes = True
    nt = world.node_tree
    bg = nt.nodes["Background"]
    tex = nt.nodes.new("ShaderNodeTexSky")
    tex.sky_type = "NISHITA"
    tex.sun_elevation = math.radians(s["sun_elevation_deg"])
    tex.sun_rotation = math.radians(s["sun_azimuth_deg"])
    tex.sun_disc = s["sun_in_view"]
    tex.sun_size = math.radians(0.545)
    tex.air_density = 1.0
    tex.dust_density = 3.0 if s["overcast"] else 1.0
    nt.links.new(tex.outputs["Color"], bg.inputs["Color"])
    # The sun as a lamp too, so the bar and the clouds are lit without the
    # noise of finding a tiny disc in the sky's map (none below the horizon).
    if s["sun_elevation_deg"] > 0 and not s["sun_in_view"]:
        bpy.ops.object.light_add(type="SUN")
        sun = bpy.context.active_object
        sun.data.angle = math.radians(0.545)
        e, a = math.radians(s["sun_elevation_deg"]), math.radians(s["sun_azimuth_deg"])
        to_sun = Vector((math.cos(e) * math.sin(a), -math.cos(e) * math.cos(a), math.sin(e)))
        sun.rotation_mode = "QUATERNION"
        sun.rotation_quaternion = Vector((0, 0, 1)).rotation_difference(to_sun)
        # Nishita's sun disc at 45 degrees lights a white plane as a lamp of
        # about 120 W/m2 with this colour (measured with this Blender); air
        # mass (Kasten and Young) dims and reddens it towards the horizon.
        el = s["sun_elevation_deg"]
        air = 1.0 / (math.sin(e) + 0.50572 * (el + 6.07995) ** -1.6364)
        sun.data.energy = 120.0 * math.exp(-0.12 * (air - 1.41))
        sun.data.color = tuple(c ** (air / 1.41) for c in (1.0, 0.85, 0.7))


def clouds(s):
    if s["cloud_cover"] <= 0.02:
        return
    rng = random.Random(f"clouds/{s['kind']}/{s['seed']}")
    for layer, height in enumerate((800.0, 1500.0)):
        if s["overcast"] and layer == 1:
            break
        bpy.ops.mesh.primitive_plane_add(size=40000, location=(0, 0, height))
        plane = bpy.context.active_object
        m = bpy.data.materials.new(f"cloud{layer}")
        m.use_nodes = True
        m.blend_method = "BLEND"
        nt = m.node_tree
        out = nt.nodes["Material Output"]
        nt.nodes.remove(nt.nodes["Principled BSDF"])
        coord = nt.nodes.new("ShaderNodeTexCoord")
        mapping = nt.nodes.new("ShaderNodeMapping")
        mapping.inputs["Location"].default_value = (rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3), 0)
        mapping.inputs["Scale"].default_value = [1.0 / (600 * s["cloud_scale"] * (1 + layer))] * 3
        noise = nt.nodes.new("ShaderNodeTexNoise")
        noise.inputs["Scale"].default_value = 1.0
        noise.inputs["Detail"].default_value = 8.0
        noise.inputs["Roughness"].default_value = 0.6
        ramp = nt.nodes.new("ShaderNodeValToRGB")
        cover = s["cloud_cover"] * (0.6 if layer else 1.0)
        ramp.color_ramp.elements[0].position = max(0.0, 0.62 - 0.3 * cover)
        ramp.color_ramp.elements[1].position = max(0.05, 0.62 - 0.3 * cover) + 0.12
        if s["overcast"]:
            ramp.color_ramp.elements[0].position = 0.0
            ramp.color_ramp.elements[1].position = 0.01
        nt.links.new(coord.outputs["Object"], mapping.inputs["Vector"])
        nt.links.new(mapping.outputs["Vector"], noise.inputs["Vector"])
        nt.links.new(noise.outputs["Fac"], ramp.inputs["Fac"])
        # A cloud's underside: light through it (translucent) and sky light
        # off it (diffuse), thicker in its middle, so darker there.
        shade = nt.nodes.new("ShaderNodeValToRGB")
        shade.color_ramp.elements[0].color = (0.95, 0.95, 0.95, 1)
        shade.color_ramp.elements[1].color = (0.45, 0.46, 0.5, 1) if s["overcast"] else (0.6, 0.62, 0.66, 1)
        nt.links.new(noise.outputs["Fac"], shade.inputs["Fac"])
        trans = nt.nodes.new("ShaderNodeBsdfTranslucent")
        diff = nt.nodes.new("ShaderNodeBsdfDiffuse")
        nt.links.new(shade.outputs["Color"], trans.inputs["Color"])
        nt.links.new(shade.outputs["Color"], diff.inputs["Color"])
        body = nt.nodes.new("ShaderNodeMixShader")
        body.inputs["Fac"].default_value = 0.35 if s["overcast"] else 0.5
        nt.links.new(trans.outputs["BSDF"], body.inputs[1])
        nt.links.new(diff.outputs["BSDF"], body.inputs[2])
        clear = nt.nodes.new("ShaderNodeBsdfTransparent")
        mix = nt.nodes.new("ShaderNodeMixShader")
        nt.links.new(ramp.outputs["Color"], mix.inputs["Fac"])
        nt.links.new(clear.outputs["BSDF"], mix.inputs[1])
        nt.links.new(body.outputs["Shader"], mix.inputs[2])
        nt.links.new(mix.outputs["Shader"], out.inputs["Surface"])
        plane.data.materials.append(m)


def ground():
    """Grass below the camera: the light that reaches a bar's underside."""
    bpy.ops.mesh.primitive_plane_add(size=2000, location=(0, 0, -1.5))
    m = bpy.data.materials.new("ground")
    m.use_nodes = True
    m.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.08, 0.12, 0.05, 1)
    bpy.context.active_object.data.materials.append(m)


def build(s):
    reset()
    scene = bpy.context.scene
    sky(s)
    clouds(s)
    ground()
    for i, b in enumerate(s["bars"]):
        p, u = bar_axis(b)
        add_cylinder(f"bar{i}", p, u, b["diameter_m"], 60.0, material(b))
    if "branch" in s:
        br = s["branch"]
        mb = material({"material": "wood", "colour": (0.2, 0.13, 0.07), "roughness": 0.8})
        pts = [Vector(q) for q in br["points"]]
        for i in range(len(pts) - 1):
            seg = pts[i + 1] - pts[i]
            d = br["diameter_m"] * (1 - 0.08 * i)
            add_cylinder(f"twig{i}", (pts[i] + pts[i + 1]) / 2, seg.normalized(), d, seg.length + d, mb)
            bpy.ops.mesh.primitive_uv_sphere_add(radius=d / 2, location=pts[i + 1])
            bpy.context.active_object.data.materials.append(mb)
    # The camera.
    cam_data = bpy.data.cameras.new("cam")
    cam_data.sensor_fit = "HORIZONTAL"
    cam_data.sensor_width = 36.0
    cam_data.lens = 18.0 / math.tan(math.radians(HFOV_DEG / 2))
    if LENS is not None:
        # Wide enough for the lens: an equidistant fisheye, warped after.
        cam_data.type = "PANO"
        cam_data.cycles.panorama_type = "FISHEYE_EQUIDISTANT"
        cam_data.cycles.fisheye_fov = wide_lens.source_size(LENS, W, H)[0]
    cam_data.clip_start = 0.01
    cam_data.clip_end = 50000
    if s["defocus"]:
        cam_data.dof.use_dof = True
        # The fixed-focus lens set at 1.5 m, wide open: a bar at 0.3-0.6 m
        # is blurred by about 10 to 30 px.
        cam_data.dof.focus_distance = 1.5
        cam_data.dof.aperture_fstop = s["fstop"]
    cam = bpy.data.objects.new("cam", cam_data)
    scene.collection.objects.link(cam)
    scene.camera = cam
    cam.rotation_mode = "QUATERNION"
    scene.frame_start, scene.frame_end = 1, 2
    for frame, frac in ((1, 0.0), (2, 1.0)):
        cam.rotation_quaternion = camera_rotation(s, frac).to_quaternion()
        cam.keyframe_insert("rotation_quaternion", frame=frame)
    scene.frame_set(1)
    scene.render.use_motion_blur = s["yaw_rate_dps"] != 0
    scene.render.motion_blur_shutter = 1.0
    scene.cycles.motion_blur_position = "START"


def render(s, samples, threads, path):
    """The render's linear RGB, top row first: the frame itself, or with a
    lens the equidistant fisheye it is warped from."""
    w, h = (W, H) if LENS is None else (wide_lens.source_size(LENS, W, H)[1],) * 2
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    # The lens's blur and the shutter's are sampled too: three times the rays.
    scene.cycles.samples = samples * (3 if s["defocus"] or s["yaw_rate_dps"] else 1)
    scene.cycles.use_adaptive_sampling = True
    scene.cycles.adaptive_threshold = 0.02
    scene.cycles.max_bounces = 4
    scene.cycles.use_denoising = False
    scene.render.threads_mode = "FIXED" if threads else "AUTO"
    if threads:
        scene.render.threads = threads
    scene.render.resolution_x, scene.render.resolution_y = w, h
    scene.render.resolution_percentage = 100
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0
    scene.view_settings.gamma = 1
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    img = bpy.data.images.load(path)
    flat = np.empty(w * h * 4, dtype=np.float32)
    img.pixels.foreach_get(flat)
    rgba = flat.reshape(h, w, 4)[::-1]  # top row first
    bpy.data.images.remove(img)
    os.remove(path)
    return rgba[..., :3]


# ------------------------------------------------------------ the camera


def camera_frames(s, rgb):
    """The OV7670's view of linear light: luma, auto-exposure to its target
    mean, shot and read noise, its gamma (about 1/2.2) and 8 bits. Two frames
    of the same view, each with its own noise."""
    lum = 0.299 * rgb[..., 0] + 0.587 * rgb[..., 1] + 0.114 * rgb[..., 2]
    lum = np.maximum(lum, 0)
    # Auto-exposure: the gain that brings the frame's mean (the brightest 2 %
    # clipped, so the sun's disc does not black the frame out) to its target.
    clipped = np.minimum(lum, np.percentile(lum, 98))
    gain = (s["ae_target"] ** 2.2) / max(float(np.mean(clipped)), 1e-9)
    # The analogue gain above a daylight sky's (linear mean about 3 in
    # Blender's units) lifts the read noise, up to 16 times at dusk.
    amp = min(16.0, max(1.0, gain * 3.0 / (s["ae_target"] ** 2.2)))
    frames = []
    for k in range(2):
        rng = np.random.default_rng([KIND_NAMES.index(s["kind"]), s["seed"], k])
        x = np.clip(lum * gain, 0, 1)
        electrons = rng.poisson(x * s["full_well"]) / s["full_well"]
        x = electrons + rng.normal(0, s["read_noise"] * amp, x.shape)
        y = np.clip(x, 0, 1) ** (1 / 2.2)
        frames.append(np.clip(np.round(y * 255), 0, 255).astype(np.uint8))
    return frames, gain, amp


def save_grey(arr, path):
    img = bpy.data.images.new("out", W, H, alpha=False, float_buffer=False)
    flat = np.repeat((arr[::-1].astype(np.float32) / 255.0)[..., None], 4, axis=2)
    flat[..., 3] = 1
    img.pixels.foreach_set(flat.ravel())
    img.filepath_raw = path
    img.file_format = "PNG"
    scene = bpy.context.scene
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "BW"
    scene.render.image_settings.color_depth = "8"
    scene.render.image_settings.compression = 100
    img.save_render(path, scene=scene)
    bpy.data.images.remove(img)


def main():
    global LENS
    a = args()
    if a.lens is not None:
        LENS = a.lens
        VIEW.update(fx=LENS.fx, fy=LENS.fy, cx=LENS.cx, cy=LENS.cy)
    os.makedirs(a.out, exist_ok=True)
    # Seed by seed across the kinds, a tuning seed then a judging one, so a
    # partial run covers every kind and both splits.
    seeds = list(range(a.first_seed, a.first_seed + a.per_kind))
    tuning = [s for s in seeds if s < JUDGE_FROM_SEED]
    judging = [s for s in seeds if s >= JUDGE_FROM_SEED]
    order = [s for pair in zip(tuning, judging) for s in pair]
    order += [s for s in seeds if s not in order]
    todo = [(k, seed) for seed in order for k in a.kinds]
    # Shard K of N holds the seeds s with s mod N = K - 1, as
    # `perch accuracy --rendered --shard K/N` judges them.
    k, n = a.shard
    mine = [(kind, seed) for kind, seed in todo if seed % n == k - 1]
    for i, (kind, seed) in enumerate(mine):
        name = f"{kind}-{seed:03d}"
        if os.path.exists(os.path.join(a.out, name + ".json")):
            continue
        s = describe(kind, seed)
        build(s)
        rgb = render(s, a.samples, a.threads, os.path.join(a.out, name + ".exr"))
        if LENS is not None:
            fov, n = wide_lens.source_size(LENS, W, H)
            rgb = wide_lens.warp(rgb, fov, LENS, W, H)
            s["lens"] = LENS.as_json()
            s["source"] = {"panorama": "FISHEYE_EQUIDISTANT", "fov_deg": math.degrees(fov), "size_px": n}
        (frame, prev), gain, amp = camera_frames(s, rgb)
        save_grey(frame, os.path.join(a.out, name + ".png"))
        save_grey(prev, os.path.join(a.out, name + ".prev.png"))
        s["gain"], s["analogue_gain"] = gain, amp
        s["truth"] = truth(s)
        with open(os.path.join(a.out, name + ".json"), "w") as f:
            json.dump(s, f, indent=1)
        print(f"[{i + 1}/{len(mine)}] {name}", flush=True)


main()
