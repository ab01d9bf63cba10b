"""Images: `Scene.render()` against closed forms (a plane under a uniform
sky shows ρ·L, the open ground ρ_g·L, the sky L), its files against those of
`skyband render` (the same pixel bytes; the headers differ only in the
command line) and against independent decoders, the same bits at any
thread count, errors, and atomic writes."""

from __future__ import annotations

import errno
import os
import pickle
import struct
import subprocess
from pathlib import Path

import numpy as np
import pytest

import skyband

from conftest import EXAMPLE_ROOM, ticks_while

L = 1234.0  # cd/m², the uniform sky
RHO_G = 0.3
W, H = 48, 32
WHITE_EFFICACY = 179.0  # lm/W: Radiance's .hdr holds cd/m² / 179


def plane_scene(reflectance) -> dict:
    """A horizontal square of side 2·10⁴ m at z = 1 under a uniform sky,
    seen from 20 m straight above: it sees the whole sky, E = πL, and shows
    L_c = ρ_c/π · E = ρ_c·L in each channel."""
    s = 1.0e4
    return {
        "sky": {"model": "uniform", "zenith_luminance": L},
        "ground": {"reflectance": RHO_G},
        "materials": {"plane": {"reflectance": reflectance}},
        "polygon": [{"vertices": [[-s, -s, 1.0], [s, -s, 1.0], [s, s, 1.0], [-s, s, 1.0]], "material": "plane"}],
        "camera": {"position": [0.0, 0.0, 20.0], "look_at": [0.0, 0.0, 0.0], "up": [0.0, 1.0, 0.0],
                   "fov": 60.0, "width": W, "height": H},
    }


# A coloured box in direct sun under an overcast sky: edges, a shadow and
# anti-aliasing, so that the comparisons with the command line cover them.
BOX = f"""
[sky]
model = "cie-overcast"
zenith_luminance = 4000.0

[sun]
altitude = 35.0
azimuth = 150.0
direct_normal_illuminance = 60000.0

[ground]
reflectance = 0.2

[materials.wall]
reflectance = [0.6, 0.5, 0.4]

[[box]]
min = [-1.0, -1.0, 0.0]
max = [1.0, 1.0, 2.0]
material = "wall"

[camera]
position = [5.0, -7.0, 4.0]
look_at = [0.0, 0.0, 0.8]
fov = 50.0
width = {W}
height = {H}

[render]
samples = 3
"""


@pytest.fixture()
def box(tmp_path) -> tuple[Path, skyband.Scene]:
    path = tmp_path / "box.toml"
    path.write_text(BOX, encoding="utf-8")
    return path, skyband.load_scene(path)


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and a.dtype == b.dtype and np.array_equal(a.view(np.uint32), b.view(np.uint32))


# --- closed forms ------------------------------------------------------------


@pytest.mark.parametrize("reflectance", [0.8, [0.6, 0.5, 0.4]])
@pytest.mark.parametrize("exact", [False, True])
def test_plane_under_a_uniform_sky_shows_rho_times_l(reflectance, exact):
    image = skyband.Scene.from_dict(plane_scene(reflectance)).render(exact=exact)
    assert image.shape == (H, W, 3) and image.dtype == np.float32
    want = np.broadcast_to(np.asarray(reflectance, dtype=np.float64), (3,)) * L
    np.testing.assert_allclose(image, np.broadcast_to(want, image.shape), rtol=1e-4, atol=0)


def test_a_level_view_shows_sky_above_and_ground_below_the_horizon():
    # No geometry: the ground z = 0 sees the whole sky, E = πL, and shows
    # ρ_g·L; above the horizon (the upper half of the rows, as the view is
    # level and the height even) the sky shows L.
    d = {
        "sky": {"model": "uniform", "zenith_luminance": L},
        "ground": {"reflectance": RHO_G},
        "camera": {"position": [0.0, 0.0, 1.5], "look_at": [0.0, 100.0, 1.5], "fov": 60.0, "width": W, "height": H},
    }
    image = skyband.Scene.from_dict(d).render()
    np.testing.assert_allclose(image[: H // 2], L, rtol=1e-6, atol=0)
    np.testing.assert_allclose(image[H // 2 :], RHO_G * L, rtol=1e-4, atol=0)


def test_shape_dtype_and_size_overrides(box):
    _, scene = box
    image = scene.render()
    assert image.shape == (scene.camera["height"], scene.camera["width"], 3) == (H, W, 3)
    assert image.dtype == np.float32 and image.flags["C_CONTIGUOUS"]
    assert np.all(np.isfinite(image)) and np.all(image >= 0.0)
    assert image.max() > image.min() > 0.0  # lit faces, shadow, sky
    small = scene.render(width=24, height=10, samples=1, tolerance=0.02)
    assert small.shape == (10, 24, 3)


def test_the_example_room_renders():
    image = skyband.load_scene(EXAMPLE_ROOM).render(width=W, height=H)
    assert image.shape == (H, W, 3) and image.dtype == np.float32
    assert np.all(np.isfinite(image)) and np.all(image >= 0.0) and image.max() > 0.0


# --- the same bits -----------------------------------------------------------


def test_same_bits_at_any_thread_count(box):
    _, scene = box
    assert same_bits(scene.render(threads=1), scene.render(threads=2))
    assert same_bits(scene.render(threads=2), scene.render())
    room = skyband.load_scene(EXAMPLE_ROOM)  # with interreflection
    assert same_bits(room.render(width=W, height=H, threads=1), room.render(width=W, height=H, threads=2))


def test_the_gil_is_released_while_rendering():
    room = skyband.load_scene(EXAMPLE_ROOM)
    ticks = ticks_while(lambda: room.render(width=W, height=H, threads=1))
    assert ticks > 20, ticks


# --- files, against the command line and independent decoders -------------------


def run_cli(cli: str, scene: Path, out: Path, *args: str) -> None:
    subprocess.run([cli, "--quiet", "render", str(scene), "-o", str(out), *args], check=True, capture_output=True)


def hdr_parts(path: Path) -> tuple[dict, bytes, tuple[int, int]]:
    """A Radiance picture's header (KEY= lines), pixel bytes and (H, W)."""
    data = path.read_bytes()
    assert data.startswith(b"#?RADIANCE\n")
    head, rest = data.split(b"\n\n", 1)
    size, pixels = rest.split(b"\n", 1)
    m, y, p, x = size.split()
    assert (m, p) == (b"-Y", b"+X")
    fields = {}
    for line in head.decode("utf-8").splitlines()[1:]:
        key, sep, value = line.partition("=")
        fields[key if sep else line] = value.strip()
    return fields, pixels, (int(y), int(x))


def decode_rgbe(pixels: bytes, shape: tuple[int, int]) -> np.ndarray:
    """Flat RGBE to floats, as Radiance's colr_color: (m + ½)·2^(e − 136)."""
    rgbe = np.frombuffer(pixels, dtype=np.uint8).reshape(*shape, 4).astype(np.float64)
    scale = np.where(rgbe[..., 3] > 0, np.ldexp(1.0, rgbe[..., 3].astype(int) - 136), 0.0)
    return (rgbe[..., :3] + 0.5) * scale[..., None]


def exr_parts(path: Path) -> tuple[dict, bytes, list[int]]:
    """An OpenEXR file's header attributes (name → (type, bytes)), its
    chunks (everything after the offset table) and the offsets."""
    data = path.read_bytes()
    assert data[:4] == b"\x76\x2f\x31\x01"
    at = 8
    attributes = {}
    while data[at] != 0:
        name_end = data.index(b"\0", at)
        type_end = data.index(b"\0", name_end + 1)
        (size,) = struct.unpack_from("<i", data, type_end + 1)
        value_at = type_end + 5
        attributes[data[at:name_end].decode()] = (data[name_end + 1 : type_end].decode(), data[value_at : value_at + size])
        at = value_at + size
    table = at + 1
    (first,) = struct.unpack_from("<Q", data, table)
    count = (first - table) // 8
    offsets = list(struct.unpack_from(f"<{count}Q", data, table))
    return attributes, data[first:], [o - first for o in offsets]


def exr_rle_decode(data: bytes, size: int) -> bytes:
    """OpenEXR's RLE (ImfRle.cpp), then its predictor and byte interleaving
    (ImfRleCompressor.cpp)."""
    out = bytearray()
    i = 0
    while i < len(data):
        count = struct.unpack_from("b", data, i)[0]
        if count < 0:
            out += data[i + 1 : i + 1 - count]
            i += 1 - count
        else:
            out += bytes([data[i + 1]]) * (count + 1)
            i += 2
    assert len(out) == size
    t = np.frombuffer(bytes(out), dtype=np.uint8).astype(np.int64)
    t[1:] -= 128
    t = np.cumsum(t) % 256
    half = (size + 1) // 2
    raw = np.empty(size, dtype=np.uint8)
    raw[0::2] = t[:half]
    raw[1::2] = t[half:]
    return raw.tobytes()


def exr_channels(chlist: bytes) -> list[tuple[str, int]]:
    """(name, pixel type) of an OpenEXR channel list (2 = FLOAT)."""
    out, at = [], 0
    while chlist[at] != 0:
        end = chlist.index(b"\0", at)
        (pixel_type,) = struct.unpack_from("<i", chlist, end + 1)
        out.append((chlist[at:end].decode(), pixel_type))
        at = end + 1 + 16  # type, pLinear + 3 reserved, x and y sampling
    return out


def decode_exr(path: Path) -> np.ndarray:
    """The (H, W, 3) float32 pixels of a tiled, RLE-compressed RGB float
    OpenEXR file (what skyband writes)."""
    attributes, chunks, offsets = exr_parts(path)
    assert attributes["compression"] == ("compression", b"\x01")  # RLE
    x0, y0, x1, y1 = struct.unpack("<4i", attributes["dataWindow"][1])
    w, h = x1 - x0 + 1, y1 - y0 + 1
    tw, th, _mode = struct.unpack("<IIB", attributes["tiles"][1])
    assert exr_channels(attributes["channels"][1]) == [("B", 2), ("G", 2), ("R", 2)]  # sorted, FLOAT
    image = np.zeros((h, w, 3), dtype=np.float32)
    for offset in offsets:
        tx, ty, _lx, _ly, size = struct.unpack_from("<5i", chunks, offset)
        data = chunks[offset + 20 : offset + 20 + size]
        cw, ch = min(tw, w - tx * tw), min(th, h - ty * th)
        raw_size = cw * ch * 3 * 4
        raw = data if size == raw_size else exr_rle_decode(data, raw_size)
        tile = np.frombuffer(raw, dtype="<f4").reshape(ch, 3, cw)  # per line: B, G, R
        image[ty * th : ty * th + ch, tx * tw : tx * tw + cw] = tile[:, ::-1, :].transpose(0, 2, 1)
    return image


def test_hdr_files_equal_the_cli_and_hold_cd_m2_over_179(cli, box, tmp_path):
    path, scene = box
    run_cli(cli, path, tmp_path / "cli.hdr")
    image = scene.render(output=tmp_path / "render.hdr")
    skyband.write_image(tmp_path / "write.hdr", image, scene=scene)
    cli_fields, cli_pixels, shape = hdr_parts(tmp_path / "cli.hdr")
    assert shape == (H, W)
    for name in ["render.hdr", "write.hdr"]:
        fields, pixels, py_shape = hdr_parts(tmp_path / name)
        assert py_shape == shape
        assert pixels == cli_pixels, name
        # The same header but for the command line.
        for key in ["FORMAT", "EXPOSURE", "VIEW", "SOFTWARE", "SKYBAND_SKY", "SKYBAND_SUN", "SKYBAND_UNITS"]:
            assert fields[key] == cli_fields[key], (name, key)
    assert cli_fields["SKYBAND_SKY"] == scene.sky_description
    assert cli_fields["VIEW"].startswith("-vtv -vp 5 -7 4 ")
    # Radiance's decoding gives the luminance / 179 to RGBE's 8-bit mantissa.
    decoded = decode_rgbe(cli_pixels, shape) * WHITE_EFFICACY
    largest = image.max(axis=-1, keepdims=True).astype(np.float64)
    assert np.all(np.abs(decoded - image) <= largest / 128.0)


def test_exr_files_equal_the_cli_and_hold_cd_m2(cli, box, tmp_path):
    path, scene = box
    run_cli(cli, path, tmp_path / "cli.exr")
    image = scene.render(output=tmp_path / "render.exr")
    skyband.write_image(tmp_path / "write.exr", image.astype(np.float64), scene=scene)
    cli_attributes, cli_chunks, cli_offsets = exr_parts(tmp_path / "cli.exr")
    for name in ["render.exr", "write.exr"]:
        attributes, chunks, offsets = exr_parts(tmp_path / name)
        assert chunks == cli_chunks and offsets == cli_offsets, name
        assert set(attributes) == set(cli_attributes)
        for key in set(attributes) - {"comments"}:  # the comments hold the command line
            assert attributes[key] == cli_attributes[key], (name, key)
        assert same_bits(decode_exr(tmp_path / name), image)
    assert struct.unpack("<f", cli_attributes["whiteLuminance"][1]) == (1.0,)


def test_png_files_equal_the_cli(cli, box, tmp_path):
    path, scene = box
    # Automatic exposure: on the surface pixels, which only a render knows.
    run_cli(cli, path, tmp_path / "cli.png")
    image = scene.render(output=tmp_path / "render.png")
    assert (tmp_path / "render.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    # A fixed exposure: the same bytes from any array of the same pixels.
    run_cli(cli, path, tmp_path / "cli-k.png", "--exposure", "0.0005")
    scene.render(output=tmp_path / "render-k.png", exposure=0.0005)
    skyband.write_image(tmp_path / "write-k.png", image, exposure=0.0005)
    skyband.write_image(tmp_path / "write-k2.png", image.tolist(), exposure=5e-4)
    for name in ["render-k.png", "write-k.png", "write-k2.png"]:
        assert (tmp_path / name).read_bytes() == (tmp_path / "cli-k.png").read_bytes(), name
    assert (tmp_path / "cli-k.png").read_bytes() != (tmp_path / "cli.png").read_bytes()


def test_write_image_without_a_scene(tmp_path):
    image = np.full((3, 5, 3), 2.0 * WHITE_EFFICACY, dtype=np.float32)  # RGBE (128, 128, 128, 130)
    skyband.write_image(tmp_path / "plain.hdr", image)
    fields, pixels, shape = hdr_parts(tmp_path / "plain.hdr")
    assert shape == (3, 5) and "VIEW" not in fields
    assert pixels == bytes([128, 128, 128, 130]) * 15
    skyband.write_image(str(tmp_path / "plain.exr"), image)
    assert same_bits(decode_exr(tmp_path / "plain.exr"), image)


# --- errors and atomic writes ------------------------------------------------


def test_no_camera_is_a_scene_error(tmp_path):
    d = {"sky": {"model": "uniform", "zenith_luminance": 100.0}}
    with pytest.raises(skyband.SceneError, match=r"no \[camera\] table") as info:
        skyband.Scene.from_dict(d).render()
    assert (info.value.file, info.value.line, info.value.key) == ("<dict>", None, "camera")
    path = tmp_path / "nocam.toml"
    path.write_text(skyband.scene_to_toml(d), encoding="utf-8")
    with pytest.raises(skyband.SceneError) as info:
        skyband.load_scene(path).render(output=tmp_path / "x.png")
    assert info.value.file == str(path) and str(info.value).startswith(f"{path}: no [camera] table")
    assert not (tmp_path / "x.png").exists()


@pytest.mark.parametrize(
    "options, message",
    [
        ({"width": 0}, "width must be at least 1"),
        ({"height": -3}, "height must be at least 1"),
        ({"width": 70_000}, "width must be at most 65535"),
        ({"samples": 0}, r"samples must be 1..=16, got 0"),
        ({"samples": 17}, r"samples must be 1..=16, got 17"),
        ({"tolerance": 0.0}, "tolerance must be positive"),
        ({"tolerance": float("nan")}, "tolerance must be positive"),
        ({"threads": 0}, "threads must be at least 1"),
        ({"exposure": "bright"}, "exposure must be"),
        ({"exposure": -1.0}, "exposure must be"),
        ({"exposure": True}, "exposure must be"),
        ({"output": "view.jpg"}, "unknown image format"),
        ({"output": "view"}, "unknown image format"),
    ],
)
def test_bad_options_are_input_errors(box, options, message):
    _, scene = box
    with pytest.raises(skyband.InputError, match=message):
        scene.render(**options)


def test_an_image_over_the_pixel_limit_is_refused_before_any_work(box, monkeypatch):
    _, scene = box
    monkeypatch.setenv("SKYBAND_MAX_PIXELS", "100")
    with pytest.raises(skyband.InputError, match=r"width × height: the image of 20 × 10"):
        scene.render(width=20, height=10)
    image = scene.render(width=10, height=10)
    assert image.shape == (10, 10, 3)


def test_bad_images_are_input_errors(tmp_path):
    ok = np.zeros((2, 2, 3), dtype=np.float32)
    cases = [
        (tmp_path / "x.tiff", ok, "unknown image format"),
        (tmp_path / "x.exr", np.zeros((2, 2)), "must have shape"),
        (tmp_path / "x.exr", np.zeros((2, 2, 4)), "must have shape"),
        (tmp_path / "x.exr", np.zeros((0, 2, 3)), "must have shape"),
        (tmp_path / "x.exr", np.where(np.arange(12).reshape(2, 2, 3) == 7, np.inf, 1.0), r"image\[1, 0\]"),
    ]
    for path, image, message in cases:
        with pytest.raises(skyband.InputError, match=message):
            skyband.write_image(path, image)
    with pytest.raises(skyband.InputError, match="exposure"):
        skyband.write_image(tmp_path / "x.png", ok, exposure="dark")
    assert list(tmp_path.iterdir()) == []


def test_a_failed_write_leaves_what_was_there(box, tmp_path):
    _, scene = box
    image = np.ones((2, 2, 3), dtype=np.float32)
    out = tmp_path / "out"
    out.mkdir()

    # A folder where the file should go: refused before writing
    # (docs/reliability.md: regular files and new paths only).
    target = out / "view.exr"
    target.mkdir()
    (target / "kept").write_bytes(b"kept")
    with pytest.raises(skyband.OutputError) as info:
        scene.render(output=target, width=4, height=3)
    e = info.value
    assert isinstance(e, OSError) and e.filename == str(target)
    assert str(e).startswith("refusing to write ") and e.message == str(e)
    assert (target / "kept").read_bytes() == b"kept"

    # A file name as long as the system allows: the temporary sibling's name
    # is cut to fit, so the write succeeds.
    try:
        name_max = os.pathconf(out, "PC_NAME_MAX")
    except (OSError, ValueError):  # pragma: no cover
        name_max = None
    if name_max is not None and name_max < 1000:
        existing = out / ("k" * (name_max - 4) + ".hdr")
        existing.write_bytes(b"old")
        skyband.write_image(existing, image)
        assert existing.read_bytes().startswith(b"#?RADIANCE")
        existing.unlink()

    # A missing folder.
    with pytest.raises(skyband.OutputError) as info:
        skyband.write_image(out / "missing" / "x.hdr", image)
    assert info.value.errno == errno.ENOENT
    copy = pickle.loads(pickle.dumps(info.value))
    assert type(copy) is skyband.OutputError and str(copy) == str(info.value)
    assert (copy.errno, copy.filename) == (info.value.errno, info.value.filename)

    # Nothing else was left behind, not even a temporary file.
    assert sorted(p.name for p in out.iterdir()) == ["view.exr"]


def test_belts_png_equals_the_cli_and_refuses_luminance_files(cli, box, tmp_path):
    path, scene = box
    ours, theirs = tmp_path / "ours.png", tmp_path / "cli.png"
    image = scene.render(output=ours, exposure=0.002, belts=True, belt_thresholds=[10, 20, 40])
    run_cli(cli, path, theirs, "--exposure", "0.002", "--bands", "10,20,40")
    assert ours.read_bytes() == theirs.read_bytes()
    # The belts go on the PNG only: the returned luminance is the plain image,
    # and the legend panel widens the file.
    assert same_bits(image, scene.render())
    with open(ours, "rb") as f:
        head = f.read(24)
    width, height = struct.unpack(">II", head[16:24])
    assert width > image.shape[1] and height >= image.shape[0]
    with pytest.raises(skyband.InputError, match="PNG images only"):
        scene.render(output=tmp_path / "x.hdr", belts=True)
    with pytest.raises(skyband.InputError, match="increasing"):
        scene.render(output=tmp_path / "y.png", belt_thresholds=[2.0, 1.0])
    assert not (tmp_path / "x.hdr").exists() and not (tmp_path / "y.png").exists()
