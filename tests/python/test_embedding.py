"""save_embedding / load_embedding: a saved object gives the same answers as the context."""
import numpy as np
import pytest

import pcl_gaml


def test_embedding_round_trip(estimator, model, obj, targets, tmp_path):
    path = tmp_path / "mug.emb"
    estimator.save_embedding(path)  # os.PathLike works as well as str
    emb = pcl_gaml.Embedding.load(str(path))
    own = estimator.embedding
    assert emb.object_id == own.object_id == obj.id
    assert emb.diameter == pytest.approx(obj.diameter)
    assert emb.model_id == model.model_id
    assert emb.has_colours
    np.testing.assert_array_equal(emb.keypoints, own.keypoints)
    np.testing.assert_allclose(emb.keypoints, obj.keypoints, atol=1e-6)

    other = pcl_gaml.Estimator(model)
    assert other.embedding is None
    other.load_embedding(str(path), mesh=obj)
    t = targets[0]
    a = estimator.estimate(t.rgb, t.depth, t.K)
    b = other.estimate(t.rgb, t.depth, t.K)
    assert a.found and b.found
    np.testing.assert_array_equal(a.object_indices, b.object_indices)
    np.testing.assert_allclose(a.pose, b.pose, atol=1e-9)

    # An Embedding object works too; without the mesh there is no dense search, but the
    # segmentation (network only) is the same.
    third = pcl_gaml.Estimator(model)
    third.load_embedding(emb)
    c = third.estimate(t.rgb, t.depth, t.K)
    assert len(c.object_indices) > 0
    emb.save(tmp_path / "copy.emb")
    assert (tmp_path / "copy.emb").read_bytes() == path.read_bytes()


def test_register_returns_the_embedding_and_takes_tuples(model, obj, views):
    est = pcl_gaml.Estimator(model)
    tuples = [(v.rgb, v.depth, v.K, v.pose, v.mask) for v in views]
    emb = est.register(tuples, obj)
    assert isinstance(emb, pcl_gaml.Embedding)
    est2 = pcl_gaml.Estimator(model)
    emb2 = est2.register(views, obj)
    np.testing.assert_array_equal(emb.keypoints, emb2.keypoints)
    assert emb.has_colours and emb2.has_colours
    # Captured views: not rendered from the mesh, and so the embedding says.
    assert not any(v.rendered_from_mesh for v in views)
    assert emb.context_source == "views" and emb2.context_source == "views"


def test_bad_embedding_files(model, tmp_path):
    est = pcl_gaml.Estimator(model)
    with pytest.raises(pcl_gaml.InvalidInput, match="no object"):
        est.save_embedding(tmp_path / "none.emb")
    with pytest.raises(pcl_gaml.IoError) as e:
        est.load_embedding(str(tmp_path / "missing.emb"))
    assert e.value.path.endswith("missing.emb")
    assert isinstance(e.value, OSError)
    bad = tmp_path / "bad.emb"
    bad.write_bytes(b"not an embedding at all" * 10)
    with pytest.raises(pcl_gaml.FormatError) as e:
        pcl_gaml.Embedding.load(str(bad))
    assert "bad.emb" in str(e.value) and e.value.path.endswith("bad.emb") and e.value.field
