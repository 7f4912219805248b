"""Bad input raises pcl_gaml exceptions whose messages name the argument, the expected and
the given dtype and shape (or the file and field)."""
import numpy as np
import pytest

import pcl_gaml


def test_exception_hierarchy():
    assert issubclass(pcl_gaml.InvalidInput, pcl_gaml.Error) and issubclass(pcl_gaml.InvalidInput, ValueError)
    assert issubclass(pcl_gaml.IoError, pcl_gaml.Error) and issubclass(pcl_gaml.IoError, OSError)
    assert issubclass(pcl_gaml.FormatError, pcl_gaml.Error) and issubclass(pcl_gaml.FormatError, ValueError)
    assert issubclass(pcl_gaml.NotFound, pcl_gaml.Error) and issubclass(pcl_gaml.NotFound, LookupError)
    assert issubclass(pcl_gaml.Error, RuntimeError)
    assert pcl_gaml.InvalidInput.__module__ == "pcl_gaml"


def test_view_with_wrong_dtype_or_shape_is_refused(model, obj, views):
    est = pcl_gaml.Estimator(model)
    v = views[0]
    good = [(w.rgb, w.depth, w.K, w.pose, w.mask) for w in views]
    h, w = v.depth.shape

    def register_with(i, item):
        tuples = list(good)
        tuples[i] = item
        est.register(tuples, obj)

    with pytest.raises(pcl_gaml.InvalidInput) as e:
        register_with(1, (v.rgb, v.depth.astype(np.float64), v.K, v.pose, v.mask))
    msg = str(e.value)
    assert "register: views[1]: depth" in msg and "float32" in msg and "uint16" in msg
    assert f"got a float64 array of shape ({h}, {w})" in msg
    with pytest.raises(pcl_gaml.InvalidInput, match=r"views\[2\]: rgb: expected a uint8 array of shape "
                                                   r"\(H, W, 3\) in RGB order, got a uint8 array of shape"):
        register_with(2, (v.rgb[:, :, 0], v.depth, v.K, v.pose, v.mask))
    with pytest.raises(pcl_gaml.InvalidInput, match=r"views\[0\]: rgb: .*got a float32 array"):
        register_with(0, (v.rgb.astype(np.float32), v.depth, v.K, v.pose, v.mask))
    with pytest.raises(pcl_gaml.InvalidInput, match=rf"views\[3\]: mask: expected a bool .* shape \({h}, {w}\), "
                                                   rf"got a bool array of shape \({h}, {w - 1}\)"):
        register_with(3, (v.rgb, v.depth, v.K, v.pose, v.mask[:, 1:]))
    with pytest.raises(pcl_gaml.InvalidInput, match=r"views\[0\]: depth: .*shape \(%d, %d\), got a float32 array "
                                                   r"of shape \(%d, %d\)" % (h, w, h - 1, w)):
        register_with(0, (v.rgb, v.depth[1:], v.K, v.pose, v.mask))
    with pytest.raises(pcl_gaml.InvalidInput, match=r"views\[1\]: K: expected a 3x3 camera matrix.*got a float64 "
                                                   r"array of shape \(4, 4\)"):
        register_with(1, (v.rgb, v.depth, v.pose, v.pose, v.mask))
    with pytest.raises(pcl_gaml.InvalidInput, match=r"views\[1\]: pose: the pose's 3x3 block is not a rotation"):
        register_with(1, (v.rgb, v.depth, v.K, 2 * v.pose * np.r_[1, 1, 1, 0.5][:, None], v.mask))
    with pytest.raises(pcl_gaml.InvalidInput, match=r"views\[1\]: pose: the pose's last row must be"):
        register_with(1, (v.rgb, v.depth, v.K, v.pose.T, v.mask))
    with pytest.raises(pcl_gaml.InvalidInput, match=r"views\[0\]: expected a pcl_gaml.View or a tuple .*got a 3-tuple"):
        register_with(0, (v.rgb, v.depth, v.K))
    with pytest.raises(pcl_gaml.InvalidInput, match=r"views\[0\]: expected a pcl_gaml.View or a tuple .*got a dict"):
        register_with(0, {"rgb": v.rgb})
    # The C++ checks come through with their messages: an empty mask, a pose off its view.
    with pytest.raises(pcl_gaml.InvalidInput, match="view 0 .*empty visible mask"):
        register_with(0, (v.rgb, v.depth, v.K, v.pose, np.zeros_like(v.mask)))
    moved = v.pose.copy()
    moved[:3, 3] += 0.5
    with pytest.raises(pcl_gaml.InvalidInput, match="view 1 .*the pose does not fit the view"):
        register_with(1, (v.rgb, v.depth, v.K, moved, v.mask))
    with pytest.raises(pcl_gaml.InvalidInput, match="at least 2 are needed"):
        est.register(good[:1], obj)
    with pytest.raises(pcl_gaml.InvalidInput, match="register: mesh: expected a pcl_gaml.Object"):
        est.register(good, 42)


def test_estimate_input_is_checked(estimator, model, targets):
    t = targets[0]
    h, w = t.depth.shape
    with pytest.raises(pcl_gaml.InvalidInput, match="estimate: no object"):
        pcl_gaml.Estimator(model).estimate(t.rgb, t.depth, t.K)
    with pytest.raises(pcl_gaml.InvalidInput, match=r"estimate: depth: .*got a int32 array"):
        estimator.estimate(t.rgb, t.depth.astype(np.int32), t.K)
    with pytest.raises(pcl_gaml.InvalidInput, match=r"estimate: rgb: .*got a list"):
        estimator.estimate(t.rgb.tolist(), t.depth, t.K)
    with pytest.raises(pcl_gaml.InvalidInput, match=r"estimate: K: .* fx, fy > 0"):
        estimator.estimate(t.rgb, t.depth, np.diag([0.0, 1.0, 1.0]))
    with pytest.raises(pcl_gaml.InvalidInput, match=r"estimate: K: expected a 3x3 camera matrix.*got a str"):
        estimator.estimate(t.rgb, t.depth, "K")
    with pytest.raises(pcl_gaml.InvalidInput, match="depth_scale must be a positive"):
        estimator.estimate(t.rgb, t.depth.astype(np.uint16), t.K, depth_scale=0)
    nan = t.depth.copy()
    nan[0, 0] = np.nan
    with pytest.raises(pcl_gaml.InvalidInput, match="1 NaN, infinite or negative pixels"):
        estimator.estimate(t.rgb, nan, t.K)
    with pytest.raises(pcl_gaml.InvalidInput, match=r"estimate: mask: .*got a float32 array"):
        estimator.estimate(t.rgb, t.depth, t.K, mask=t.mask.astype(np.float32))
    with pytest.raises(pcl_gaml.InvalidInput, match=r"estimate: roi: expected \(x, y, width, height\)"):
        estimator.estimate(t.rgb, t.depth, t.K, roi=(1, 2, 3))
    with pytest.raises(pcl_gaml.InvalidInput, match="expected \\(rgb, depth, K\\) arrays or a Frame"):
        estimator.estimate(t.rgb)
    with pytest.raises(pcl_gaml.InvalidInput, match="Estimator: model: expected a pcl_gaml.Model"):
        pcl_gaml.Estimator("share/models/gaml_pbr_gnn.model")


def test_files_errors_name_the_file(tmp_path):
    with pytest.raises(pcl_gaml.IoError) as e:
        pcl_gaml.Model.load(str(tmp_path / "nope.model"))
    assert "nope.model" in str(e.value) and e.value.path.endswith("nope.model")
    assert str(e.value).startswith(e.value.path + ": ")
    bad = tmp_path / "bad.model"
    bad.write_bytes(b"\0" * 64)
    with pytest.raises(pcl_gaml.FormatError, match="bad.model"):
        pcl_gaml.Model.load(bad)
    with pytest.raises(pcl_gaml.IoError, match="no_such_dataset.*dataset folder not found"):
        pcl_gaml.open_dataset(str(tmp_path / "no_such_dataset"), "test")
    with pytest.raises(pcl_gaml.IoError, match="missing.ply"):
        pcl_gaml.Object.load(str(tmp_path / "missing.ply"))
    with pytest.raises(pcl_gaml.IoError, match="missing.png"):
        pcl_gaml.read_image(str(tmp_path / "missing.png"))
    with pytest.raises(pcl_gaml.InvalidInput, match="read_image: path: expected a path"):
        pcl_gaml.read_image(3)


def test_dataset_errors(dataset, keys):
    with pytest.raises(pcl_gaml.NotFound):
        dataset.load_view(keys[0], 2)
    with pytest.raises(pcl_gaml.InvalidInput, match="no model with obj_id 9"):
        dataset.load_model(9)
