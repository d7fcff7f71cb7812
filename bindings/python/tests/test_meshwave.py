"""meshwave's Python module against the shared data and the meshwave tool."""
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import meshwave

DATA = os.environ.get("MESHWAVE_DATA_DIR", os.path.join(os.path.dirname(__file__), "../../../../shared/data"))
CLI = os.environ.get("MESHWAVE_CLI")


def data(name):
    path = os.path.join(DATA, name)
    if not os.path.exists(path):
        pytest.fail(f"shared data missing: {path} (set MESHWAVE_DATA_DIR)")
    return path


@pytest.fixture(scope="module")
def horse():
    return meshwave.read_animation(data("horse-gallop.pc2"))


def test_read_animation_gives_numpy_views(horse):
    p = horse.positions
    assert p.dtype == np.float32 and p.shape == (48, 8431, 3)
    assert horse.triangles.dtype == np.int32 and horse.triangles.shape == (16843, 3)
    assert not p.flags["OWNDATA"]  # a view into the animation, no copy
    assert horse.positions.ctypes.data == p.ctypes.data
    assert horse.fps == pytest.approx(30.0)


def test_round_trip_through_write(tmp_path, horse):
    out = str(tmp_path / "h.pc2")
    meshwave.write_animation(out, horse)
    back = meshwave.read_animation(out)
    np.testing.assert_array_equal(back.positions, horse.positions)
    np.testing.assert_array_equal(back.triangles, horse.triangles)


def test_encode_decode_kg_and_report(horse):
    report = {}
    mwv = meshwave.encode(horse, rate=2, report=report)
    assert isinstance(mwv, bytes)
    assert report["bytes"] == len(mwv)
    assert report["bpvf"] <= 2.0 and report["mode_used"] in ("i", "iv")
    assert report["warnings"] == []  # horse-gallop needs no repair
    dec = meshwave.decode(mwv, original_connectivity=True)
    assert dec.positions.shape == horse.positions.shape
    e = meshwave.kg(horse, dec)
    assert 0 < e < 1.0
    d = meshwave.surface_distance(horse, dec, frame_step=8)
    assert 0 < d["rms_percent_diag"] < d["hausdorff_percent_diag"]
    assert d["kg_percent"] == pytest.approx(e)
    i = meshwave.info(mwv)
    assert i["frames"] == 48 and i["input_vertices"] == 8431 and i["mode"] == report["mode_used"]
    assert i["fps"] == pytest.approx(dec.fps) and i["has_original_connectivity"]


def test_same_bytes_as_the_cli(tmp_path, horse):
    if not CLI:
        pytest.fail("MESHWAVE_CLI is not set")
    out = tmp_path / "h.mwv"
    subprocess.run([CLI, "encode", data("horse-gallop.pc2"), "-o", str(out), "--rate", "2", "--mode", "iv"],
                   check=True, capture_output=True)
    assert meshwave.encode(horse, rate=2, mode="iv") == out.read_bytes()


def test_size_targets_bytes_as_the_cli(tmp_path, horse):
    if not CLI:
        pytest.fail("MESHWAVE_CLI is not set")
    out = tmp_path / "h.mwv"
    subprocess.run([CLI, "encode", data("horse-gallop.pc2"), "-o", str(out), "--size", "64k", "--mode", "iv"],
                   check=True, capture_output=True)
    mwv = meshwave.encode(horse, size=65536, mode="iv")
    assert mwv == out.read_bytes()
    assert 0.97 * 65536 < len(mwv) <= 65536
    with pytest.raises(ValueError):
        meshwave.encode(horse, size=65536, rate=2)


def test_settings_are_checked(horse):
    sub = horse.positions[:8]
    with pytest.raises(ValueError, match="gop = -1 is out of range"):
        meshwave.encode(sub, horse.triangles, gop=-1)
    with pytest.raises(TypeError, match="gop must be an integer, not float"):
        meshwave.encode(sub, horse.triangles, gop=2.5)
    with pytest.raises(ValueError, match="threads must be 0"):
        meshwave.encode(sub, horse.triangles, threads=-1)
    mwv = meshwave.encode(sub, horse.triangles, quality=50, gop=np.int64(8))  # numpy integers are integers
    with pytest.raises(ValueError, match="threads must be 0"):
        meshwave.decode(mwv, threads=-1)


def test_positions_and_triangles_arrays(horse):
    sub = horse.positions[:9].astype(np.float64)  # any float dtype, converted
    mwv = meshwave.encode(sub, horse.triangles.astype(np.int64), quality=70, mode="iv", gop=8)
    dec = meshwave.decode(mwv, original_connectivity=True, frames=(2, 5))
    assert dec.frame_count == 3
    ref = meshwave.Animation(sub[2:5], horse.triangles)
    assert meshwave.kg(ref, dec) < 2.0


def test_scalable_decode(horse):
    mwv = meshwave.encode(horse, rate=3, mode="iv")
    coarse = meshwave.decode(mwv, original_connectivity=True, lod=1)
    assert 0 < coarse.vertex_count < horse.vertex_count
    half = meshwave.decode(mwv, temporal_level=1)
    assert half.frame_count == 24
    prefix = meshwave.decode(mwv, max_bytes=len(mwv) // 2)
    assert prefix.frame_count > 0


def test_stream_decoder_frames_as_bytes_arrive(horse):
    mwv = meshwave.encode(horse, rate=2, mode="iv", gop=16)
    whole = meshwave.decode(mwv)
    s = meshwave.StreamDecoder()
    got = []
    for i in range(0, len(mwv), 4096):
        got += s.push(mwv[i:i + 4096])
    s.finish()
    assert s.ended and [f for f, _ in got] == list(range(48))
    np.testing.assert_array_equal(np.stack([p for _, p in got]), whole.positions)
    assert s.triangles.shape[1] == 3
    cut = meshwave.StreamDecoder()
    cut.push(mwv[: len(mwv) // 2])
    with pytest.raises(meshwave.NeedsMoreDataError):
        cut.finish()


def test_errors_carry_the_decoders_message(tmp_path, horse):
    mwv = bytearray(meshwave.encode(horse, rate=1, mode="iv"))
    with pytest.raises(meshwave.BadInputError, match="bad magic"):
        meshwave.decode(b"not a stream at all, not at all")
    mwv[len(mwv) // 2] ^= 0xFF
    with pytest.raises(meshwave.Error, match="CRC"):
        meshwave.decode(bytes(mwv))
    with pytest.raises(meshwave.LimitError):
        meshwave.decode(meshwave.encode(horse, rate=1, mode="iv"), limits={"max_vertices": 100})
    with pytest.raises(meshwave.BadInputError, match="no such file"):
        meshwave.read_animation(str(tmp_path / "missing.pc2"))
    with pytest.raises(ValueError):
        meshwave.encode(horse, rate=2, quality=50)
    with pytest.raises(TypeError, match="unknown setting"):
        meshwave.encode(horse, rate=2, gopp=8)
    assert issubclass(meshwave.NeedsMoreDataError, meshwave.Error)


def test_gil_is_released_during_encode(horse):
    # A Python thread keeps running while another thread encodes.
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    t.start()
    start = time.perf_counter()
    meshwave.encode(horse, rate=4, mode="iv", threads=1)
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    assert end - start > 0.05 and len(during) >= 5


def test_gltf_source(tmp_path):
    anim = meshwave.read_animation(data("gltf/CesiumMan.gltf"))
    mwv = meshwave.encode(anim, rate=4, mode="iv")
    dec = meshwave.decode(mwv, original_connectivity=True)
    assert dec.vertex_count == anim.vertex_count
    assert meshwave.kg(anim, dec) < 1.0


def test_gltf_attributes_and_texture_travel(tmp_path):
    anim = meshwave.read_animation(data("gltf/CesiumMan.gltf"))
    uv = anim.attributes["TEXCOORD_0"]
    assert uv.shape == (anim.vertex_count, 2) and uv.dtype == np.float32
    mime, image = anim.texture
    assert mime == "image/jpeg" and len(image) > 1000
    report = {}
    mwv = meshwave.encode(anim, rate=8, mode="iv", texture=True, report=report)
    assert report["bytes_texture"] == len(image)
    dec = meshwave.decode(mwv, original_connectivity=True)
    assert np.abs(dec.attributes["TEXCOORD_0"] - uv).max() < 1e-4
    assert dec.texture == (mime, image)
    stream = meshwave.StreamDecoder(original_connectivity=True)
    assert stream.attributes is None
    stream.push(mwv)
    stream.finish()
    assert np.array_equal(stream.attributes["TEXCOORD_0"], dec.attributes["TEXCOORD_0"])
    exact = meshwave.decode(meshwave.encode(anim, rate=8, mode="iv", attribute_bits=0), original_connectivity=True)
    assert np.array_equal(exact.attributes["TEXCOORD_0"], uv) and exact.texture is None
    out = str(tmp_path / "out.glb")
    meshwave.write_animation(out, dec)
    back = meshwave.read_animation(out)
    assert np.array_equal(back.attributes["TEXCOORD_0"], dec.attributes["TEXCOORD_0"])
    assert back.texture == (mime, image)


def test_gltf_parts_and_materials_travel(tmp_path):
    anim = meshwave.read_animation(data("gltf/RobotExpressive.glb"), clip="all")
    assert len(anim.parts) == 19 and [m["name"] for m in anim.materials] == ["Grey", "Main", "Black"]
    dec = meshwave.decode(meshwave.encode(anim, rate=2, mode="iv"), original_connectivity=True)
    assert dec.materials == anim.materials
    assert [(p["first_vertex"], p["vertex_count"], p["triangle_count"], p["material"]) for p in dec.parts] == \
        [(p["first_vertex"], p["vertex_count"], p["triangle_count"], p["material"]) for p in anim.parts]
    tri = dec.triangles
    for p in dec.parts:
        block = tri[p["first_triangle"]:p["first_triangle"] + p["triangle_count"]]
        assert block.min() >= p["first_vertex"] and block.max() < p["first_vertex"] + p["vertex_count"]
    out = str(tmp_path / "robot.glb")
    meshwave.write_animation(out, dec)
    assert meshwave.read_animation(out).materials == anim.materials


def test_obj_texcoords_and_materials_travel(tmp_path):
    # RobotExpressive as an OBJ sequence (materials.mtl beside it), read back and through the codec.
    robot = meshwave.read_animation(data("gltf/RobotExpressive.glb"))
    seq = tmp_path / "robot"
    meshwave.write_animation(str(seq) + "/", robot)
    assert (seq / "materials.mtl").exists()
    anim = meshwave.read_animation(str(seq))
    assert [p["name"] for p in anim.parts] == [p["name"] for p in robot.parts]
    assert [m["name"] for m in anim.materials] == ["Grey", "Main", "Black"]
    assert np.array_equal(anim.positions, robot.positions)
    dec = meshwave.decode(meshwave.encode(anim, rate=2, mode="iv"), original_connectivity=True)
    assert dec.materials == anim.materials
    # attributes=False leaves CesiumMan's UVs out.
    cesium = meshwave.read_animation(data("gltf/CesiumMan.gltf"))
    with_uv = meshwave.decode(meshwave.encode(cesium, rate=4, mode="iv"), original_connectivity=True)
    without = meshwave.decode(meshwave.encode(cesium, rate=4, mode="iv", attributes=False), original_connectivity=True)
    assert "TEXCOORD_0" in with_uv.attributes and not without.attributes
    # A square of two UV islands: four positions, six (position, vt) vertices.
    square = tmp_path / "square.obj"
    square.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 0.5\nvt 1 1\nvt 0 1\n"
                      "f 1/1 2/2 3/3\nf 1/4 3/5 4/6\n")
    sq = meshwave.read_animation(str(square))
    assert sq.vertex_count == 6
    uv = sq.attributes["TEXCOORD_0"]
    assert uv.shape == (6, 2) and uv[0].tolist() == [0.0, 1.0]  # glTF's top-left origin


def test_help_shows_the_api():
    text = __import__("pydoc").render_doc(meshwave)
    for name in ("read_animation", "encode", "decode", "StreamDecoder", "surface_distance"):
        assert name in text


def test_polygons_come_back(tmp_path):
    # Two frames of an OBJ with a quad and a triangle: the decode on the input's
    # connectivity gives the faces back (`faces`: corners per face).
    for f in range(2):
        (tmp_path / f"f{f}.obj").write_text(
            f"v 0 0 {0.1 * f}\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3 4\nf 2 5 3\n")
    anim = meshwave.read_animation(str(tmp_path))
    assert list(anim.faces) == [4, 3]
    mwv = meshwave.encode(anim, quality=80)
    dec = meshwave.decode(mwv, original_connectivity=True)
    assert dec.faces is not None and sorted(int(c) for c in dec.faces) == [3, 4]
    streamed = meshwave.StreamDecoder(original_connectivity=True)
    assert streamed.faces is None  # nothing known before the first GOP
    streamed.push(mwv)
    assert list(streamed.faces) == list(dec.faces)
    assert meshwave.read_animation(data("horse-gallop.pc2")).faces is None
