#!/usr/bin/env python3
"""Renders the Cornell box of ../shared/reference/cornell with Mitsuba 3's
spectral variant (`llvm_ad_spectral`), as the RGB reference there was made
(mitsuba.cornell_box(), 512x512, path, max_depth 8, rr_depth 5, box filter),
and writes its per-channel means to
crates/luxel/tests/data/mitsuba-spectral-cornell.json, which
crates/luxel/tests/spectral.rs compares Luxel's spectral render with.

Needs `pip install mitsuba numpy` and Debian's libllvm19. Usage:

    python3 scripts/mitsuba-spectral-cornell.py [--spp 1024] [--exr out.exr] [--variant llvm_ad_spectral]
"""
import argparse
import json
import pathlib
import sys

import mitsuba as mi
import numpy as np

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--spp", type=int, default=1024)
ap.add_argument("--variant", default="llvm_ad_spectral")
ap.add_argument("--exr", help="also write the image (linear RGB EXR)")
ap.add_argument("--out", default=str(pathlib.Path(__file__).resolve().parent.parent / "crates/luxel/tests/data/mitsuba-spectral-cornell.json"))
args = ap.parse_args()

mi.set_variant(args.variant)
scene_dict = mi.cornell_box()
scene_dict["sensor"]["film"]["rfilter"] = {"type": "box"}
scene_dict["sensor"]["film"]["width"] = 512
scene_dict["sensor"]["film"]["height"] = 512
scene_dict["integrator"] = {"type": "path", "max_depth": 8, "rr_depth": 5}
scene = mi.load_dict(scene_dict)
image = mi.render(scene, spp=args.spp, seed=0)
rgb = np.array(image)[:, :, :3].astype(np.float64)
if args.exr:
    mi.util.write_bitmap(args.exr, image)
means = rgb.mean(axis=(0, 1)).tolist()
record = {
    "renderer": f"Mitsuba {mi.__version__}, variant {args.variant}",
    "scene": "mitsuba.cornell_box(), 512x512, path max_depth 8 rr_depth 5, box filter",
    "spp": args.spp,
    "mean_rgb": means,
    "made_by": "python3 scripts/mitsuba-spectral-cornell.py --spp %d" % args.spp,
}
pathlib.Path(args.out).parent.mkdir(parents=True, exist_ok=True)
pathlib.Path(args.out).write_text(json.dumps(record, indent=1) + "\n")
print(json.dumps(record, indent=1))
sys.exit(0)
