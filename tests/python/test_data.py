"""Dataset readers, objects, images (RGB order), overlays, synth options, docstrings."""
import os
import struct
import zlib

import numpy as np
import pytest

import pcl_gaml


def write_png_rgb(path, rgb):
    """A minimal 8-bit RGB PNG (filter 0), written without OpenCV: the file's byte order is RGB."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    h, w, _ = rgb.shape
    raw = b"".join(b"\0" + rgb[r].tobytes() for r in range(h))
    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
           chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
    with open(path, "wb") as f:
        f.write(png)


def test_images_are_rgb(tmp_path):
    rgb = np.zeros((2, 3, 3), np.uint8)
    rgb[0, 0] = (255, 0, 0)   # red
    rgb[1, 2] = (0, 0, 255)   # blue
    write_png_rgb(tmp_path / "a.png", rgb)
    read = pcl_gaml.read_image(tmp_path / "a.png")
    assert read.dtype == np.uint8 and read.shape == (2, 3, 3)
    np.testing.assert_array_equal(read, rgb)
    pcl_gaml.write_image(tmp_path / "b.png", read)  # and back: the same pixels
    np.testing.assert_array_equal(pcl_gaml.read_image(tmp_path / "b.png"), rgb)
    mask = np.zeros((2, 3), bool)
    mask[1, 1] = True
    pcl_gaml.write_image(tmp_path / "m.png", mask)
    np.testing.assert_array_equal(pcl_gaml.read_image(tmp_path / "m.png")[:, :, 0], mask * 255)


def test_dataset_reader(dataset, dataset_dir, keys, views, obj):
    assert dataset.object_ids() == [1]
    assert dataset.categories() == {1: "mug"}
    assert dataset.images() == keys
    assert all(k[0] == 1 for k in keys)  # scene_id = obj_id
    assert obj.id == 1 and obj.category == "mug" and 0.05 < obj.diameter < 0.5
    assert obj.keypoints.shape == (9, 3) and obj.vertices.shape[1] == 3 and obj.faces.dtype == np.int32
    gt = dataset.ground_truth(keys[0])
    assert len(gt) == 1 and gt[0].obj_id == 1 and gt[0].gt_index == 0
    v = views[0]
    np.testing.assert_allclose(gt[0].pose, v.pose)
    np.testing.assert_array_equal(dataset.load_visible_mask(keys[0], 0), v.mask)
    assert v.mask.dtype == bool and v.mask.any()
    assert v.depth.dtype == np.float32 and v.depth.shape == v.mask.shape
    assert v.rgb.shape == v.depth.shape + (3,)
    # The view's colours are the PNG's, in RGB order; its depth the PNG's, in metres (0.1 mm units).
    scene, im = keys[0]
    folder = os.path.join(dataset_dir, "test", f"{scene:06d}")
    np.testing.assert_array_equal(v.rgb, pcl_gaml.read_image(os.path.join(folder, "rgb", f"{im:06d}.png")))
    np.testing.assert_array_equal(v.depth, pcl_gaml.read_depth(os.path.join(folder, "depth", f"{im:06d}.png"), 0.1))
    assert 0.1 < float(np.median(v.depth[v.mask])) < 3.0
    frame = dataset.load_frame(keys[0])
    np.testing.assert_array_equal(frame.rgb, v.rgb)
    assert (frame.width, frame.height) == (240, 240)
    np.testing.assert_allclose(frame.K, [[375, 0, 120], [0, 375, 120], [0, 0, 1]])


def test_view_and_frame_from_arrays(views):
    v = views[0]
    copy = pcl_gaml.View(v.rgb, v.depth, v.K, v.pose, v.mask, object_id=3)
    assert copy.object_id == 3
    np.testing.assert_array_equal(copy.rgb, v.rgb)
    np.testing.assert_array_equal(copy.mask, v.mask)
    np.testing.assert_array_equal(copy.depth, v.depth)
    raw = np.round(v.depth * 1000).astype(np.uint16)  # mm
    f = pcl_gaml.Frame(v.rgb, raw, v.K, depth_scale=1.0)
    np.testing.assert_allclose(f.depth, raw / 1000.0, atol=1e-6)
    with pytest.raises(pcl_gaml.InvalidInput, match="Frame: depth has no valid"):
        pcl_gaml.Frame(v.rgb, np.zeros_like(v.depth), v.K)


def test_object_from_mesh_and_file(tmp_path):
    s = 0.05
    vertices = np.array([[x, y, z] for x in (-s, s) for y in (-s, s) for z in (-s, s)])
    faces = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                      [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    cube = pcl_gaml.Object.from_mesh(vertices, faces, id=7, name="cube")
    assert cube.id == 7 and cube.name == "cube"
    assert cube.diameter == pytest.approx(2 * s * np.sqrt(3), rel=1e-5)
    np.testing.assert_allclose(cube.keypoints[8], [0, 0, 0], atol=1e-6)  # the box centre
    assert cube.symmetric
    pts = cube.sample_points(500, seed=1)
    assert pts.shape == (500, 3) and np.abs(pts).max() <= s + 1e-6
    np.testing.assert_array_equal(pts, cube.sample_points(500, seed=1))
    # The same cube as an ASCII PLY in millimetres.
    lines = ["ply", "format ascii 1.0", "element vertex 8", "property float x", "property float y",
             "property float z", "element face 12", "property list uchar int vertex_indices", "end_header"]
    lines += [" ".join(str(1000 * c) for c in v) for v in vertices]
    lines += ["3 " + " ".join(map(str, f)) for f in faces]
    (tmp_path / "cube.ply").write_text("\n".join(lines) + "\n")
    loaded = pcl_gaml.Object.load(tmp_path / "cube.ply", unit="mm")
    assert loaded.name == "cube" and loaded.diameter == pytest.approx(cube.diameter, rel=1e-5)
    with pytest.raises(pcl_gaml.InvalidInput, match="face 1 indexes vertex 8 of 8"):
        pcl_gaml.Object.from_mesh(vertices, np.array([[0, 1, 2], [0, 1, 8]]))
    with pytest.raises(pcl_gaml.InvalidInput, match="unit must be 'm' or 'mm'"):
        pcl_gaml.Object.load(tmp_path / "cube.ply", unit="inch")


def test_overlay_draws_in_rgb(targets, obj):
    t = targets[0]
    reddish = lambda img: int(((img[:, :, 0] > 200) & (img[:, :, 1] < 80) & (img[:, :, 2] < 80)).sum())
    greenish = lambda img: int(((img[:, :, 1] > 200) & (img[:, :, 0] < 80) & (img[:, :, 2] < 80)).sum())
    truth = pcl_gaml.draw_overlay(t.rgb, t.K, obj, gt_pose=t.pose)  # red outline
    estimate = pcl_gaml.draw_overlay(t.rgb, t.K, obj, pose=t.pose)   # green outline
    assert truth.shape == t.rgb.shape and truth.dtype == np.uint8
    assert reddish(truth) > reddish(t.rgb) + 20
    assert greenish(estimate) > greenish(t.rgb) + 20
    np.testing.assert_array_equal(pcl_gaml.draw_overlay(t.rgb, t.K, obj), t.rgb)


def test_synth_options(tmp_path):
    cats = pcl_gaml.procedural_categories()
    assert "mug" in cats and cats == sorted(cats)
    train, novel = pcl_gaml.category_split("pbr"), pcl_gaml.category_split("pbr", novel=True)
    assert train and novel and not set(train) & set(novel) and set(train) | set(novel) <= set(cats)
    out = str(tmp_path / "small")
    r = pcl_gaml.synth(out, preset="pbr", categories="mug,cap", objects_per_category=1, images_per_object=2,
                       split="train", seed=2, threads=1, camera=(300, 300, 80, 60, 160, 120), object_size=(40, 60))
    assert (r["objects"], r["scenes_written"], r["images"]) == (2, 2, 4)
    d = pcl_gaml.open_dataset(out, "train")
    assert d.categories() == {1: "mug", 2: "cap"}
    assert d.load_frame(d.images()[0]).rgb.shape == (120, 160, 3)
    again = pcl_gaml.synth(out, preset="pbr", categories=["mug", "cap"], objects_per_category=1,
                           images_per_object=2, split="train", seed=2, threads=1,
                           camera=(300, 300, 80, 60, 160, 120), object_size=(40, 60))
    assert again["scenes_skipped"] == 2 and again["images"] == 0
    with pytest.raises(pcl_gaml.InvalidInput, match="preset must be"):
        pcl_gaml.synth(out, preset="cartoon")
    with pytest.raises(pcl_gaml.InvalidInput, match="unknown category 'unicorn'"):
        pcl_gaml.synth(out, categories=["unicorn"])
    with pytest.raises(pcl_gaml.InvalidInput, match="synth: camera: expected 'crop', 'linemod' or"):
        pcl_gaml.synth(out, camera="kinect")
    with pytest.raises(pcl_gaml.InvalidInput, match="object_size must be"):
        pcl_gaml.synth(out, object_size=(4, 2))
    with pytest.raises(TypeError):
        pcl_gaml.synth(out, "pbr")  # options are keyword-only


def test_everything_has_a_docstring():
    for name in pcl_gaml.__all__:
        item = getattr(pcl_gaml, name)
        assert item.__doc__ and len(item.__doc__.strip()) > 20, name
    doc = pcl_gaml.Estimator.__doc__
    for key in ("seeds", "search", "keypoint_weight", "zoom", "RGB order", "depth_scale"):
        assert key in doc, key
    for method in ("register", "estimate", "save_embedding", "load_embedding"):
        assert len(getattr(pcl_gaml.Estimator, method).__doc__) > 60, method
    assert os.path.exists(pcl_gaml.default_model_path())
    # The shipped model comes with its camera-frame model; a model file of one's own serves every frame.
    shipped = pcl_gaml.Model.load()
    assert shipped.frame_model_path is not None and os.path.exists(shipped.frame_model_path)
    assert pcl_gaml.Model.load(pcl_gaml.default_model_path()).frame_model_path is None
    # A pair of one's own: the second serves camera frames.
    pair = pcl_gaml.Model.load(pcl_gaml.default_model_path(), frame_model=shipped.frame_model_path)
    assert pair.frame_model_path == shipped.frame_model_path
    with pytest.raises(pcl_gaml.IoError, match="no_such_frames.model"):
        pcl_gaml.Model.load(pcl_gaml.default_model_path(), frame_model="no_such_frames.model")
