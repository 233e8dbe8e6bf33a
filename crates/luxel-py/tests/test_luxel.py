"""The Python package against the command line and its own promises."""

from __future__ import annotations

import _thread
import os
import pickle
import shutil
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import luxel

ROOT = Path(__file__).resolve().parents[3]
SHARED = ROOT.parent / "shared"
SHININESS = ROOT / "scenes" / "shininess.toml"


def cli() -> Path:
    """The `luxel` command: $LUXEL_BIN, else one built in target/."""
    env = os.environ.get("LUXEL_BIN")
    if env:
        return Path(env)
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "luxel"
        if p.exists():
            return p
    if os.environ.get("CI") == "true":
        pytest.fail("no luxel command: build it (cargo build --release) or set LUXEL_BIN")
    pytest.skip("no luxel command built")


def shared(rel: str) -> Path:
    p = SHARED / rel
    if not p.exists():
        if os.environ.get("CI") == "true":
            pytest.fail(f"{p} is missing (../shared is needed under CI)")
        pytest.skip(f"{p} is missing")
    return p


def read_pfm(path: Path) -> np.ndarray:
    data = path.read_bytes()
    header, rest = data.split(b"\n", 3)[:3], data.split(b"\n", 3)[3]
    assert header[0] == b"PF" and header[2] == b"-1.0"
    w, h = map(int, header[1].split())
    return np.frombuffer(rest, dtype="<f4").reshape(h, w, 3)[::-1]


SMALL = dict(width=64, height=48, spp=2)


@pytest.mark.parametrize("integrator", ["phong", "path", "raster"])
def test_the_render_equals_the_command_lines_pfm_bit_for_bit(tmp_path: Path, integrator: str) -> None:
    out = tmp_path / "cli.pfm"
    subprocess.run(
        [str(cli()), "render", str(SHININESS), "--width", "64", "--height", "48", "--spp", "2", "--integrator", integrator, "-o", str(out)],
        check=True,
        capture_output=True,
    )
    image = luxel.load(SHININESS).render(integrator=integrator, progress=False, **SMALL)
    assert np.array_equal(np.asarray(image), read_pfm(out))
    # And the files it saves are the command line's.
    png = tmp_path / "cli.png"
    subprocess.run([str(cli()), "render", str(SHININESS), "--width", "64", "--height", "48", "--spp", "2", "--integrator", integrator, "-o", str(png)], check=True, capture_output=True)
    image.save(tmp_path / "py.png")
    assert (tmp_path / "py.png").read_bytes() == png.read_bytes()
    assert image.encode("png") == png.read_bytes()


def test_spectral_and_blurred_renders_equal_the_command_lines(tmp_path: Path) -> None:
    """Wavelength and time through the scene's keys: a spectral, motion-blurred
    render is the command line's, bit for bit."""
    out = tmp_path / "cli.pfm"
    moving = ROOT / "scenes" / "motion-blur.toml"
    subprocess.run([str(cli()), "render", str(moving), "--width", "48", "--height", "27", "--spp", "4", "--spectral", "-o", str(out)], check=True, capture_output=True)
    scene = luxel.load(moving)
    scene["render.spectral"] = True
    image = scene.render(width=48, height=27, spp=4, progress=False)
    assert np.array_equal(np.asarray(image), read_pfm(out))
    # The explanation of a spectral pixel carries its samples' wavelengths.
    e = scene.explain(10, 10, width=48, height=27, spp=4)
    assert len(e["spectral"]["samples"]) == 4
    assert all(360 <= w <= 830 for s in e["spectral"]["samples"] for w in s["wavelengths_nm"])
    with pytest.raises(luxel.SceneError):
        scene["render.integrator"] = "phong"


def test_the_array_shares_the_images_memory() -> None:
    image = luxel.Scene().render(progress=False, **SMALL)
    a, b = np.asarray(image), np.asarray(image)
    assert a.shape == (48, 64, 3) and a.dtype == np.float32
    assert np.shares_memory(a, b) and a.base is image
    assert not a.flags.writeable
    # A copy is a copy.
    c = np.array(image)
    assert not np.shares_memory(a, c) and np.array_equal(a, c)
    srgb = image.to_srgb8()
    assert srgb.shape == (48, 64, 3) and srgb.dtype == np.uint8
    assert image._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"


def test_errors_carry_file_line_column_and_key(tmp_path: Path) -> None:
    with pytest.raises(luxel.SceneError) as e:
        luxel.loads("[render]\nwidth = 10\nspp = \"x\"\n")
    assert (e.value.file, e.value.line, e.value.column, e.value.key) == ("<string>", 3, 7, "render.spp")
    assert str(e.value).startswith("error: <string>:3:7: `spp` of [render] must be an integer")
    bad = tmp_path / "bad.toml"
    bad.write_text("[materials.m]\nshininess = -1\n")
    with pytest.raises(luxel.SceneError) as e:
        luxel.load(bad)
    assert (e.value.file, e.value.line, e.value.key) == (str(bad), 2, "materials.m.shininess")
    # The command line says the same.
    run = subprocess.run([str(cli()), "info", str(bad)], capture_output=True, text=True)
    assert run.returncode == 2 and run.stderr.strip() == str(e.value)
    with pytest.raises(luxel.SceneError) as e:
        luxel.load(tmp_path / "missing.toml")
    assert "cannot read the scene file" in str(e.value) and e.value.line is None
    with pytest.raises(luxel.SceneError) as e:
        luxel.Scene.from_dict({"render": {"width": 32, "height": "tall"}})
    assert e.value.key == "render.height" and e.value.file == "<dict>"
    # The error pickles (it crosses processes in luxel.distributed).
    again = pickle.loads(pickle.dumps(e.value))
    assert (again.key, str(again)) == (e.value.key, str(e.value))


def test_values_are_set_and_read_by_key_path() -> None:
    scene = luxel.load(SHININESS)
    assert scene["materials.teal.shininess"] == 16
    before = np.asarray(scene.render(progress=False, **SMALL)).copy()
    scene["materials.teal.shininess"] = 64
    assert scene["materials.teal.shininess"] == 64
    after = np.asarray(scene.render(progress=False, **SMALL))
    assert not np.array_equal(before, after)
    # The same as the file with that value.
    text = SHININESS.read_text().replace("shininess = 16", "shininess = 64")
    same = luxel.loads(text, name=str(SHININESS)).render(progress=False, **SMALL)
    assert np.array_equal(after, np.asarray(same))
    # Validated as the file is; a bad value leaves the scene as it was.
    with pytest.raises(luxel.SceneError) as e:
        scene["materials.teal.shininess"] = -3
    assert e.value.key == "materials.teal.shininess" and "must be ≥ 0" in str(e.value)
    with pytest.raises(luxel.SceneError) as e:
        scene["lights.9.intensity"] = 1
    assert "out of range" in str(e.value) and e.value.key == "lights.9.intensity"
    assert scene["materials.teal.shininess"] == 64
    scene["camera.position"] = np.array([0.0, 0.4, 5.0])
    scene["materials.teal.specular_model"] = "blinn-phong"
    scene["render.background"] = (0.1, 0.1, 0.1)
    assert scene["camera.position"] == [0.0, 0.4, 5.0]
    with pytest.raises(TypeError):
        scene["render.spp"] = object()
    model = luxel.load(shared("testdata/obj/assimp/box.obj"))
    with pytest.raises(luxel.SceneError, match="no scene keys"):
        model["render.spp"] = 4


def test_render_arguments_are_checked() -> None:
    scene = luxel.Scene()
    for bad in (dict(spp=0), dict(integrator="raytrace"), dict(width=0), dict(threads=0), dict(time=-1.0), dict(rows=(5, 2))):
        with pytest.raises(ValueError):
            scene.render(progress=False, **bad)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="whole frames"):
        scene.render(integrator="raster", rows=(0, 4), progress=False, **SMALL)


def test_the_image_is_the_same_on_any_number_of_threads_and_bands_stitch() -> None:
    scene = luxel.load(SHININESS)
    one = np.asarray(scene.render(threads=1, integrator="path", progress=False, **SMALL))
    two = np.asarray(scene.render(threads=2, integrator="path", progress=False, **SMALL))
    assert np.array_equal(one, two)
    bands = [np.asarray(scene.render(rows=r, integrator="path", progress=False, **SMALL)) for r in ((0, 20), (20, 48))]
    assert np.array_equal(np.concatenate(bands), one)


def test_a_timed_render_says_what_it_reached() -> None:
    image = luxel.Scene().render(time=0.2, integrator="path", progress=False, **SMALL)
    assert image.spp >= 1


def test_a_callback_returning_false_cancels_within_a_second() -> None:
    scene = luxel.load(SHININESS)
    calls = []

    def stop(done: int, total: int) -> bool:
        calls.append((done, total))
        return False

    start = time.monotonic()
    with pytest.raises(luxel.RenderCancelled):
        # Minutes of work if it were not cancelled.
        scene.render(width=640, height=480, spp=4096, integrator="path", progress=stop)
    assert time.monotonic() - start < 1.0
    assert calls and calls[0][1] == 480
    # Progress is told while rendering.
    seen: list[tuple[int, int]] = []
    scene.render(progress=lambda d, t: seen.append((d, t)), width=64, height=48, spp=64, integrator="path")
    assert seen and all(t == 48 for _, t in seen)


def test_ctrl_c_cancels_a_render_within_a_second() -> None:
    scene = luxel.load(SHININESS)
    interrupted = []

    def interrupt() -> None:
        interrupted.append(time.monotonic())
        _thread.interrupt_main()

    timer = threading.Timer(0.3, interrupt)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        scene.render(width=640, height=480, spp=4096, integrator="path", progress=False)
    assert interrupted and time.monotonic() - interrupted[0] < 1.0
    # The scene renders again afterwards.
    assert scene.render(progress=False, **SMALL).width == 64


def test_explain_equals_the_command_line_and_the_pixel() -> None:
    scene = luxel.load(SHININESS)
    got = scene.explain(160, 120, width=320, height=240, spp=1)
    run = subprocess.run([str(cli()), "explain", str(SHININESS), "--pixel", "160,120", "--spp", "1", "--json"], capture_output=True, text=True, check=True)
    import json

    assert got == json.loads(run.stdout)
    pixel = np.asarray(scene.render(spp=1, progress=False))[120, 160]
    assert np.array_equal(pixel, np.asarray(got["total"], dtype=np.float32))
    with pytest.raises(IndexError):
        scene.explain(320, 0)


def test_components_add_up_to_the_picture() -> None:
    scene = luxel.load(SHININESS)
    parts = scene.components(progress=False, **SMALL)
    picture = parts["picture"]
    assert np.array_equal(picture, np.asarray(scene.render(progress=False, **SMALL)))
    terms = sum(parts[k] for k in ("emission", "ambient", "diffuse", "specular", "background"))
    assert np.allclose(terms, picture, atol=1e-5)
    assert {"normal", "depth", "albedo"} <= set(parts)


def test_sweep_renders_every_value_and_a_sheet() -> None:
    scene = luxel.load(SHININESS)
    result = luxel.sweep(scene, {"materials.teal.shininess": [2, 16, 64]}, progress=False, **SMALL)
    assert [label for label, _ in result.images] == ["shininess = 2", "shininess = 16", "shininess = 64"]
    for (_, image), setting in zip(result.images, result.settings):
        s = scene.copy()
        s["materials.teal.shininess"] = setting["materials.teal.shininess"]
        assert np.array_equal(np.asarray(image), np.asarray(s.render(progress=False, **SMALL)))
    sheet = np.asarray(result.sheet)
    assert sheet.dtype == np.uint8 and sheet.shape[1] >= 3 * 64
    assert result._repr_png_()[:4] == b"\x89PNG"
    with pytest.raises(luxel.SceneError) as e:
        luxel.sweep(scene, {"materials.teal.shininess": [2, -1]}, progress=False, **SMALL)
    assert "must be ≥ 0" in str(e.value)


def test_plots_show_as_svg(tmp_path: Path) -> None:
    scene = luxel.load(SHININESS)
    lobe = luxel.plot_brdf(scene, "teal")
    assert lobe._repr_svg_().lstrip().startswith("<svg") or lobe._repr_svg_().lstrip().startswith("<?xml")
    lobe.save(tmp_path / "lobe.png")
    assert (tmp_path / "lobe.png").read_bytes()[:4] == b"\x89PNG"
    point = [i for i, (_, kind) in enumerate(scene.lights) if kind in ("point", "spot")][0]
    assert "<svg" in luxel.plot_light(scene, point).svg
    with pytest.raises(KeyError):
        luxel.plot_brdf(scene, "wood")
    with pytest.raises(ValueError):
        luxel.plot_light(scene, 0)  # the ambient light has no falloff


def test_a_pickled_scene_carries_its_files(tmp_path: Path) -> None:
    # A model with a material library and textures, copied so it can be removed.
    src = shared("testdata/obj/assimp")
    work = tmp_path / "models"
    work.mkdir()
    for name in ("spider.obj", "spider.mtl", "SpiderTex.jpg", "drkwood2.jpg", "engineflare1.jpg", "wal67ar_small.jpg", "wal69ar_small.jpg"):
        shutil.copy(src / name, work / name)
    (work / "scene.toml").write_text('[render]\nwidth = 48\nheight = 36\n[[objects]]\ntype = "mesh"\nfile = "spider.obj"\n[[lights]]\ntype = "directional"\n')
    scene = luxel.load(work / "scene.toml")
    scene["render.spp"] = 2
    assert any(p.endswith("SpiderTex.jpg") for p in scene.files_read)
    image = np.asarray(scene.render(progress=False))
    data = pickle.dumps(scene)
    shutil.rmtree(work)
    copy = pickle.loads(data)
    assert copy.spp == 2
    assert np.array_equal(np.asarray(copy.render(progress=False)), image)
    image_copy = pickle.loads(pickle.dumps(copy.render(progress=False)))
    assert np.array_equal(np.asarray(image_copy), image)
