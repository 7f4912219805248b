"""Tracking from Python: Estimator.track on a generated sequence follows the object (the first
frame estimated, the others tracked at their true poses), and reset_track starts over."""
import numpy as np

import pcl_gaml


def add_d(obj, pose, gt):
    return pcl_gaml.add(obj.vertices, pose, gt) / obj.diameter


def test_track_follows_a_generated_sequence(model, tmp_path):
    root = str(tmp_path / "seq")
    report = pcl_gaml.synth(root, preset="pbr", categories=["camera"], objects_per_category=1,
                            images_per_object=4, split="test", seed=11, threads=1, sequence=6,
                            sequence_degrees=20.0)
    assert report["images"] == 4 + 6
    data = pcl_gaml.open_dataset(root, "test")
    obj = data.load_model(1)
    keys = data.images_of(1)
    est = pcl_gaml.Estimator(model)
    est.register([data.load_view(k, 1) for k in keys[:4]], obj)
    frames = [data.load_view(k, 1) for k in keys[4:]]
    results = [est.track(f.rgb, f.depth, f.K) for f in frames]
    assert [r.tracked for r in results] == [False] + [True] * 5
    errors = [add_d(obj, r.pose, f.pose) for r, f in zip(results, frames)]
    assert all(r.found for r in results)
    assert max(errors) < 0.05, errors
    assert results[1].pose.shape == (4, 4) and results[1].pose.dtype == np.float64
    assert "tracked" in repr(results[1])
    est.reset_track()
    again = est.track(frames[2].rgb, frames[2].depth, frames[2].K)
    assert not again.tracked
