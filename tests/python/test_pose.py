"""The pipeline from Python: a pose recovered on generated frames, the same answer whatever
form the frame comes in, region and mask options, the GIL released while it runs."""
import threading
import time

import numpy as np
import pytest

import pcl_gaml


def add_d(obj, pose, gt):
    return pcl_gaml.add(obj.vertices, pose, gt) / obj.diameter


def test_pose_is_recovered_on_generated_frames(estimator, obj, targets):
    # The shipped model on a new mug (seed 7): ADD 0.02, 0.01, 0.07 and 0.12 diameters. With the
    # colour channels swapped it gets 2 of them; wrong depth units or a transposed pose, none.
    errors = []
    for t in targets:
        r = estimator.estimate(t.rgb, t.depth, t.K)
        assert r.pose.shape == (4, 4) and r.pose.dtype == np.float64
        errors.append(add_d(obj, r.pose, t.pose) if r.found else np.inf)
    correct = sum(e < 0.1 for e in errors)
    assert correct >= 3, f"ADD / diameter per target: {errors}"


def test_result_fields(estimator, targets):
    t = targets[0]
    r = estimator.estimate(t.rgb, t.depth, t.K)
    assert r.found, r.reason
    assert r.reason == ""
    assert 0.0 < r.confidence <= 1.0
    assert 0.0 <= r.visible_support <= 1.0  # a found pose with the object's points and depth
    np.testing.assert_allclose(r.pose[3], [0, 0, 0, 1])
    R = r.pose[:3, :3]
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-9)
    assert r.keypoints.shape == (9, 3) and r.keypoints.dtype == np.float32
    h, w = t.depth.shape
    assert r.object_indices.dtype == np.int32 and len(r.object_indices) >= 20
    assert r.object_indices.min() >= 0 and r.object_indices.max() < h * w
    # Segmented seeds are pixels with depth, and most lie on the object's visible mask.
    u, v = r.object_indices % w, r.object_indices // w
    assert (t.depth[v, u] > 0).all()
    assert t.mask[v, u].mean() > 0.5
    # The voted centre keypoint is near the true centre, in the camera frame.
    centre = t.pose[:3, :3] @ estimator.embedding.keypoints[8] + t.pose[:3, 3]
    assert np.linalg.norm(r.keypoints[8] - centre) < 0.5 * estimator.embedding.diameter
    assert set(r.times) == {"cloud_and_seeds", "network", "voting_and_pose", "total"}
    assert r.times["total"] > 0
    # The colour check ran: a found object has at least absent_colour_below of its seeds in colour.
    assert estimator.config["absent_colour_below"] <= r.colour_match <= 1.0
    # One object per call: nothing ordered it, nothing waited.
    assert r.segmented_seeds >= 20 and r.presence == -1.0 and r.deferred is False
    # The votes agreed on a centre (the pipeline's "not found" needs a centre support of 0.2)
    # and their inliers lie within the bandwidth of their modes.
    assert set(r.votes) == {"centre_support", "mean_support", "mean_spread"}
    assert 0.2 <= r.votes["centre_support"] <= 1.0 and 0.0 < r.votes["mean_support"] <= 1.0
    assert 0.0 < r.votes["mean_spread"] < 1.0


def test_same_answer_from_frame_arrays_uint16_and_strided_depth(estimator, dataset, keys, targets):
    t = targets[1]
    frame = dataset.load_frame(keys[5])
    from_frame = estimator.estimate(frame)
    from_arrays = estimator.estimate(frame.rgb, frame.depth, frame.K)
    # The dataset's PNG holds depth in 0.1 mm (synth's default depth_scale).
    raw = np.round(t.depth * 10000.0).astype(np.uint16)
    from_uint16 = estimator.estimate(t.rgb, raw, t.K, depth_scale=0.1)
    wide = np.zeros((t.depth.shape[0], 2 * t.depth.shape[1]), np.float32)
    wide[:, ::2] = t.depth
    from_strided = estimator.estimate(t.rgb, wide[:, ::2], t.K)  # not contiguous: copied inside
    rgb_f = np.asfortranarray(t.rgb)
    from_fortran = estimator.estimate(rgb_f, t.depth, t.K)
    for r in (from_arrays, from_uint16, from_strided, from_fortran):
        assert r.found == from_frame.found
        np.testing.assert_array_equal(r.object_indices, from_frame.object_indices)
        np.testing.assert_allclose(r.pose, from_frame.pose, atol=1e-9)


def test_region_of_interest_and_mask(estimator, obj, targets):
    t = targets[0]
    ys, xs = np.nonzero(t.mask)
    box = (int(xs.min()), int(ys.min()), int(xs.max() - xs.min() + 1), int(ys.max() - ys.min() + 1))
    h, w = t.depth.shape
    r = estimator.estimate(t.rgb, t.depth, t.K, roi=box)
    u, v = r.object_indices % w, r.object_indices // w
    assert ((u >= box[0]) & (u < box[0] + box[2]) & (v >= box[1]) & (v < box[1] + box[3])).all()
    r = estimator.estimate(t.rgb, t.depth, t.K, mask=t.mask)
    assert r.found, r.reason
    assert t.mask[r.object_indices // w, r.object_indices % w].all()  # the given segmentation
    assert add_d(obj, r.pose, t.pose) < 0.1
    # Options apply to one call: an empty mask finds nothing, the next call is unaffected.
    empty = estimator.estimate(t.rgb, t.depth, t.K, mask=np.zeros_like(t.mask))
    assert not empty.found and empty.reason
    again = estimator.estimate(t.rgb, t.depth, t.K)
    assert again.found
    with pytest.raises(pcl_gaml.InvalidInput, match="not inside"):
        estimator.estimate(t.rgb, t.depth, t.K, roi=(w - 10, h - 10, 50, 50))


def test_gil_is_released_during_estimate(estimator, targets):
    t = targets[2]
    span = {}

    def work():
        span["start"] = time.perf_counter()
        estimator.estimate(t.rgb, t.depth, t.K)
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=work)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    duration = span["end"] - span["start"]
    middle = [x for x in ticks if span["start"] + 0.25 * duration < x < span["end"] - 0.25 * duration]
    assert len(middle) > 100, f"the main thread ran {len(middle)} times in the middle of a {duration:.3f} s estimate"


def test_config_keywords(model):
    est = pcl_gaml.Estimator(model, seeds=512, search="flips", zoom=False, line_of_sight=[])
    c = est.config
    assert c["seeds"] == 512 and c["search"] == "flips" and c["zoom"] is False and c["line_of_sight"] == []
    assert pcl_gaml.Estimator(model).config["seeds"] == 1024
    assert pcl_gaml.Estimator(model, search="off").config["search"] == "off"
    with pytest.raises(TypeError, match="unexpected keyword argument 'sedes'.*seeds"):
        pcl_gaml.Estimator(model, sedes=512)
    with pytest.raises(pcl_gaml.InvalidInput, match="search must be 'cube', 'flips' or 'none'"):
        pcl_gaml.Estimator(model, search="sphere")
    with pytest.raises(pcl_gaml.InvalidInput, match="seeds: expected an int, got a str"):
        pcl_gaml.Estimator(model, seeds="many")
    with pytest.raises(pcl_gaml.InvalidInput, match="regions must be >= 1"):
        pcl_gaml.Estimator(model, regions=0)
    assert pcl_gaml.Estimator(model, context_seeds=256).config["context_seeds"] == 256
    with pytest.raises(pcl_gaml.InvalidInput, match="context_seeds must be 0 .* or at least 16, got 8"):
        pcl_gaml.Estimator(model, context_seeds=8)
    assert pcl_gaml.Estimator(model).config["absent_colour_below"] == pytest.approx(0.15)
    assert pcl_gaml.Estimator(model, absent_colour_below=0).config["absent_colour_below"] == 0
    with pytest.raises(pcl_gaml.InvalidInput, match="absent_colour_below must be >= 0"):
        pcl_gaml.Estimator(model, absent_colour_below=-0.1)
    retrying = pcl_gaml.Estimator(model, coarse_retry="resample", coarse_retry_below=0.3).config
    assert retrying["coarse_retry"] == "resample" and retrying["coarse_retry_below"] == pytest.approx(0.3)
    with pytest.raises(pcl_gaml.InvalidInput, match="coarse retry must be off, whole-frame or resample"):
        pcl_gaml.Estimator(model, coarse_retry="twice")
    looking = pcl_gaml.Estimator(model).config
    assert looking["surface_regions"] == 3 and looking["region_box"] == pytest.approx(1.0)
    assert looking["region_snap"] is True and looking["region_full_searches"] == 3
    assert looking["region_snap_retry"] is True and looking["surface_stride"] == 6
    off = pcl_gaml.Estimator(model, surface_regions=0, region_box=0, region_snap=False).config
    assert off["surface_regions"] == 0 and off["region_box"] == 0 and off["region_snap"] is False
    with pytest.raises(pcl_gaml.InvalidInput, match="surface_regions must be >= 0"):
        pcl_gaml.Estimator(model, surface_regions=-1)
    assert looking["search_threads"] == 0 and pcl_gaml.Estimator(model, search_threads=2).config["search_threads"] == 2
    with pytest.raises(pcl_gaml.InvalidInput, match="search_threads must be >= 0"):
        pcl_gaml.Estimator(model, search_threads=-1)
    assert looking["frame_model_passes"] == "coarse,regions" and looking["frame_model_fallback"] is True
    assert pcl_gaml.Estimator(model, frame_model_passes="none").config["frame_model_passes"] == "none"
    with pytest.raises(pcl_gaml.InvalidInput, match="comma list of coarse, regions and given"):
        pcl_gaml.Estimator(model, frame_model_passes="coarse,everything")
    assert looking["network_threads"] == 0 and pcl_gaml.Estimator(model, network_threads=1).config["network_threads"] == 1
    with pytest.raises(pcl_gaml.InvalidInput, match="network_threads must be >= 0"):
        pcl_gaml.Estimator(model, network_threads=-1)
    assert looking["refocus"] == "better" and looking["region_support_weight"] == pytest.approx(0.1)
    assert looking["refocus_margin"] == pytest.approx(0.1) and looking["refocus_below"] == float("inf")
    assert pcl_gaml.Estimator(model, refocus_below=0.6).config["refocus_below"] == pytest.approx(0.6)
    assert looking["vote_starts"] == 32 and pcl_gaml.Estimator(model, vote_starts=0).config["vote_starts"] == 0
    with pytest.raises(pcl_gaml.InvalidInput, match="vote_starts must be >= 0"):
        pcl_gaml.Estimator(model, vote_starts=-1)
    assert looking["region_accept"] == pytest.approx(0.4)
    assert looking["mesh_switch_margin"] == 0.0 and looking["switch_margin"] == pytest.approx(0.03)
    assert pcl_gaml.Estimator(model, mesh_switch_margin=-1).config["mesh_switch_margin"] == -1.0
    with pytest.raises(pcl_gaml.InvalidInput, match="mesh_switch_margin must be a finite number"):
        pcl_gaml.Estimator(model, mesh_switch_margin=float("nan"))
    assert looking["icp_early_points"] == 0 and pcl_gaml.Estimator(model, icp_early_points=64).config["icp_early_points"] == 64
    with pytest.raises(pcl_gaml.InvalidInput, match="icp_early_points must be >= 0"):
        pcl_gaml.Estimator(model, icp_early_points=-1)
    assert looking["decoded_points"] == 256 and pcl_gaml.Estimator(model, decoded_points=0).config["decoded_points"] == 0
    with pytest.raises(pcl_gaml.InvalidInput, match="decoded_points must be >= 0"):
        pcl_gaml.Estimator(model, decoded_points=-1)
    with pytest.raises(pcl_gaml.InvalidInput, match="refocus_below must be"):
        pcl_gaml.Estimator(model, refocus_below=float("nan"))
    plain = pcl_gaml.Estimator(model, refocus="off", region_support_weight=0).config
    assert plain["refocus"] == "off" and plain["region_support_weight"] == 0
    with pytest.raises(pcl_gaml.InvalidInput, match="refocus must be off, better or always"):
        pcl_gaml.Estimator(model, refocus="twice")
    with pytest.raises(pcl_gaml.InvalidInput, match="region_support_weight must be >= 0"):
        pcl_gaml.Estimator(model, region_support_weight=-1)
    assert looking["warm_up"] is True and pcl_gaml.Estimator(model, warm_up=False).config["warm_up"] is False
    assert looking["local_seed_normals"] is True
    assert looking["heap_reserve_mb"] == 128 and pcl_gaml.Estimator(model, heap_reserve_mb=0).config["heap_reserve_mb"] == 0
    with pytest.raises(pcl_gaml.InvalidInput, match="heap_reserve_mb must be >= 0"):
        pcl_gaml.Estimator(model, heap_reserve_mb=-1)
    assert pcl_gaml.Estimator(model, local_seed_normals=False).config["local_seed_normals"] is False
    assert looking["camera_frame_uniform_rotations"] == -1
    assert pcl_gaml.Estimator(model, camera_frame_uniform_rotations=72).config["camera_frame_uniform_rotations"] == 72
    with pytest.raises(pcl_gaml.InvalidInput, match="camera_frame_uniform_rotations must be >= -1"):
        pcl_gaml.Estimator(model, camera_frame_uniform_rotations=-2)


def test_register_from_the_mesh_alone(model, obj, targets):
    # Views rendered from the mesh: no annotated view at all. A mug is the shipped model's
    # weakest category (near-symmetric: 17% ADD-0.1d on the PBR test set), so its four targets
    # say little about accuracy, which RESULTS.md measures on the whole test set from the mesh
    # alone. Here: every target found and located (centre within a quarter diameter), the pose
    # right in one at least (ADD 0.02, 0.66, 0.11, 0.11 d when written), deterministic in seed.
    est = pcl_gaml.Estimator(model)
    emb = est.register_mesh(obj, views=8, seed=0)
    assert emb.object_id == obj.id and emb.has_colours and emb.context_source == "mesh"
    errors, located = [], 0
    for t in targets:
        r = est.estimate(t.rgb, t.depth, t.K)
        assert r.found, r.reason
        errors.append(add_d(obj, r.pose, t.pose))
        c = emb.keypoints[8]
        located += np.linalg.norm(r.pose[:3, :3] @ c + r.pose[:3, 3] - (t.pose[:3, :3] @ c + t.pose[:3, 3])) \
            < 0.25 * obj.diameter
    assert located == len(targets)
    assert sum(e < 0.1 for e in errors) >= 1, f"ADD / diameter per target: {errors}"
    again = pcl_gaml.Estimator(model)
    np.testing.assert_array_equal(again.register_mesh(obj, views=8, seed=0).keypoints, emb.keypoints)
    r1 = est.estimate(targets[0].rgb, targets[0].depth, targets[0].K)
    r2 = again.estimate(targets[0].rgb, targets[0].depth, targets[0].K)
    np.testing.assert_array_equal(r1.pose, r2.pose)
    with pytest.raises(pcl_gaml.InvalidInput, match="elevation"):
        est.register_mesh(obj, elevation=(10, 89))
    with pytest.raises(pcl_gaml.InvalidInput, match="size"):
        est.register_mesh(obj, K=targets[0].K)


def test_instances_start_with_the_single_answer(estimator, targets):
    t = targets[0]
    one = estimator.estimate(t.rgb, t.depth, t.K)
    many = estimator.estimate_instances(t.rgb, t.depth, t.K, max_instances=3)
    assert 1 <= len(many) <= 3
    np.testing.assert_array_equal(many[0].pose, one.pose)
    centre = estimator.embedding.keypoints[8]
    for r in many[1:]:  # further copies are found ones, away from the first
        assert r.found
        assert np.linalg.norm(r.pose[:3, :3] @ centre + r.pose[:3, 3] - (one.pose[:3, :3] @ centre + one.pose[:3, 3])) \
            >= 0.5 * estimator.embedding.diameter
    with pytest.raises(pcl_gaml.InvalidInput):
        estimator.estimate_instances(t.rgb, t.depth, t.K, max_instances=0)


def test_several_objects_get_the_answers_they_get_alone(model, estimator, obj, targets):
    # Two registered objects (from the views and from the mesh) in one MultiEstimator: the
    # frame's backbone is shared, and each gets exactly its own Estimator's pose.
    from_mesh = pcl_gaml.Estimator(model)
    from_mesh.register_mesh(obj, views=8, seed=0)
    multi = pcl_gaml.MultiEstimator(model)
    assert multi.add(estimator.embedding) == 0
    assert multi.add(from_mesh.embedding) == 1
    assert len(multi) == 2
    t = targets[0]
    both = multi.estimate(t.rgb, t.depth, t.K)
    assert len(both) == 2
    for r, alone in zip(both, (estimator, from_mesh)):
        a = alone.estimate(t.rgb, t.depth, t.K)
        assert r.found == a.found
        np.testing.assert_array_equal(r.pose, a.pose)
        assert r.presence > 0.0  # a crop: the two were ordered by their segmentation
    inst = multi.estimate_instances(t.rgb, t.depth, t.K, max_instances=2)
    assert len(inst) == 2 and all(len(x) >= 1 for x in inst)
    np.testing.assert_array_equal(inst[0][0].pose, both[0].pose)
    with pytest.raises(pcl_gaml.InvalidInput):
        multi.estimate(t.rgb, t.depth)  # no K


def test_network_math_is_set_and_checked(estimator, obj, targets):
    # oneDNN's float32 (the default) and LibTorch's BLAS sum in another order: the same pose.
    assert pcl_gaml.network_math() == "onednn"
    with pytest.raises(pcl_gaml.InvalidInput, match="'fp16'"):
        pcl_gaml.set_network_math("fp16")
    assert pcl_gaml.network_math() == "onednn"
    t = targets[0]
    onednn = estimator.estimate(t.rgb, t.depth, t.K)
    pcl_gaml.set_network_math("float32")
    try:
        assert pcl_gaml.network_math() == "float32"
        float32 = estimator.estimate(t.rgb, t.depth, t.K)
    finally:
        pcl_gaml.set_network_math("onednn")
    assert onednn.found and float32.found
    assert add_d(obj, onednn.pose, t.pose) < 0.1
    assert add_d(obj, onednn.pose, float32.pose) < 0.01
