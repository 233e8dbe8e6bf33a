"""Mitsuba 3 beside `luxel bench render`: the same scene file rendered by both.

Reads a Luxel scene (TOML) of the kinds issue 17's targets use, builds the
same scene for Mitsuba 3 (quads as rectangles, spheres, OBJ meshes with a
scale-and-translate transform, Lambertian, dielectric and GGX materials,
area, point and environment lights, a pinhole camera, the box filter,
`path` with the scene's max_depth and rr_depth) and times its render:

    python bench.py SCENE.toml [--variant llvm_ad_rgb] [--spp N] [--rounds R] [--out FILE.exr]

The first render of a variant compiles its kernels; each round renders
again and reports its wall time, the median last. `--sky FILE` writes
the environment map the bunny scene uses (16×8 texels of a blue sky over
a brown ground) and exits. Not part of the test suite.
"""

import argparse
import os
import sys
import time
import tomllib

import drjit as dr
import mitsuba as mi


def sky(path):
    import numpy as np
    h, w = 32, 64
    img = np.zeros((h, w, 3), dtype=np.float32)
    for y in range(h):
        up = 1.0 - (y + 0.5) / h * 2.0  # +1 at the top row
        img[y, :, :] = [0.5, 0.7, 1.2] if up > 0 else [0.3, 0.22, 0.15]
        if up > 0:
            img[y, :, :] *= 0.6 + 0.8 * up
    img[3:6, 40:44, :] = 60.0  # a sun
    mi.Bitmap(img).write(path)


def rgb(v):
    if isinstance(v, (int, float)):
        v = [v, v, v]
    return {"type": "rgb", "value": [float(x) for x in v]}


def material(m):
    model = m.get("model", "classic")
    if m.get("transmission", 0) > 0:
        return {"type": "dielectric", "int_ior": float(m.get("ior", 1.5)), "ext_ior": 1.0}
    if model == "ggx":
        r = float(m.get("roughness", 0.5))
        return {"type": "roughconductor", "distribution": "ggx", "alpha": r * r, "material": "none", "specular_reflectance": rgb(m.get("specular", 1.0))}
    if m.get("specular", 0) not in (0, [0, 0, 0]):
        sys.exit(f"bench.py: a classic material with a specular lobe has no Mitsuba twin here: {m}")
    return {"type": "diffuse", "reflectance": rgb(m.get("diffuse", 0.5))}


def quad(o, u, v):
    """The rectangle's to_world: [-1, 1]² onto the parallelogram o + a·u + b·v, normal u × v."""
    o, u, v = (mi.ScalarVector3f(*x) for x in (o, u, v))
    n = dr.normalize(dr.cross(u, v))
    c = o + u * 0.5 + v * 0.5
    m = [[u[0] / 2, v[0] / 2, n[0], c[0]], [u[1] / 2, v[1] / 2, n[1], c[1]], [u[2] / 2, v[2] / 2, n[2], c[2]], [0, 0, 0, 1]]
    return mi.ScalarTransform4f(m)


def mitsuba_scene(path, spp):
    doc = tomllib.load(open(path, "rb"))
    here = os.path.dirname(os.path.abspath(path))
    r = doc["render"]
    cam = doc["camera"]
    scene = {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": int(r.get("max_depth", 8)), "rr_depth": int(r.get("rr_depth", 5))},
        "sensor": {
            "type": "perspective",
            "fov": float(cam.get("fov", 45)),
            "fov_axis": "y",
            "to_world": mi.ScalarTransform4f().look_at(origin=cam["position"], target=cam["look_at"], up=cam.get("up", [0, 1, 0])),
            "sampler": {"type": "independent", "sample_count": spp},
            "film": {"type": "hdrfilm", "width": int(r["width"]), "height": int(r["height"]), "rfilter": {"type": "box"}, "pixel_format": "rgb"},
        },
    }
    mats = doc.get("materials", {})
    for i, o in enumerate(doc.get("objects", [])):
        m = mats[o["material"]]
        shape = {"bsdf": material(m)}
        if o["type"] == "quad":
            shape.update(type="rectangle", to_world=quad(o["origin"], o["edge_u"], o["edge_v"]))
        elif o["type"] == "sphere":
            shape.update(type="sphere", center=[float(x) for x in o["center"]], radius=float(o["radius"]))
        elif o["type"] == "mesh":
            t = o.get("transform", {})
            to_world = mi.ScalarTransform4f().translate(t.get("translate", [0, 0, 0])) @ mi.ScalarTransform4f().scale(t.get("scale", 1))
            shape.update(type="obj", filename=os.path.join(here, o["file"]), to_world=to_world, face_normals=False)
        else:
            sys.exit(f"bench.py: object type {o['type']} has no Mitsuba twin here")
        if "emission" in m:
            shape["emitter"] = {"type": "area", "radiance": rgb(m["emission"])}
        scene[f"object-{i}"] = shape
    for i, light in enumerate(doc.get("lights", [])):
        s = float(light.get("intensity", 1))
        if light["type"] == "point":
            scene[f"light-{i}"] = {"type": "point", "position": [float(x) for x in light["position"]], "intensity": rgb(s)}
        elif light["type"] == "environment":
            # Mitsuba's image centre looks along +z, Luxel's along −z (both
            # with the top row up): half a turn about +y, and then Luxel's
            # `rotate` on top.
            turn = 180.0 + float(light.get("rotate", 0))
            scene[f"light-{i}"] = {"type": "envmap", "filename": os.path.join(here, light["file"]), "scale": s, "to_world": mi.ScalarTransform4f().rotate([0, 1, 0], turn)}
        else:
            sys.exit(f"bench.py: light type {light['type']} has no Mitsuba twin here")
    return mi.load_dict(scene)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", nargs="?")
    ap.add_argument("--variant", default="llvm_ad_rgb")
    ap.add_argument("--spp", type=int)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--out")
    ap.add_argument("--sky")
    a = ap.parse_args()
    mi.set_variant(a.variant)
    if a.sky:
        sky(a.sky)
        return
    spp = a.spp or int(tomllib.load(open(a.scene, "rb"))["render"].get("spp", 16))
    scene = mitsuba_scene(a.scene, spp)
    t = time.perf_counter()
    img = mi.render(scene, spp=spp)
    mi.Bitmap(img).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.Float32)
    first = time.perf_counter() - t
    times = []
    for k in range(a.rounds):
        t = time.perf_counter()
        img = mi.render(scene, spp=spp, seed=k + 1)
        bmp = mi.Bitmap(img)  # waits for the kernels
        times.append(time.perf_counter() - t)
    times.sort()
    print(f"mitsuba {mi.__version__} {a.variant}: {a.scene} at {spp} spp: first render {first:.3f} s (with kernel compilation), rounds {', '.join(f'{x:.3f}' for x in times)} s, median {times[len(times) // 2]:.3f} s")
    if a.out:
        bmp.write(a.out)


if __name__ == "__main__":
    main()
