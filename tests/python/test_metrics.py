"""ADD, ADD-S and AUC against values worked out by hand."""
import math

import numpy as np
import pytest

import pcl_gaml


def pose(angle_z=0.0, t=(0.0, 0.0, 0.0)):
    c, s = math.cos(angle_z), math.sin(angle_z)
    m = np.eye(4)
    m[:2, :2] = [[c, -s], [s, c]]
    m[:3, 3] = t
    return m


def test_add_by_hand():
    points = np.array([[0, 0, 0], [1, 0, 0]], np.float32)
    assert pcl_gaml.add(points, pose(t=(0.1, 0, 0)), pose()) == pytest.approx(0.1, abs=1e-7)
    # A quarter turn about z moves (1, 0, 0) to (0, 1, 0): sqrt(2); the origin stays.
    assert pcl_gaml.add(points, pose(math.pi / 2), pose()) == pytest.approx(math.sqrt(2) / 2, abs=1e-6)
    # Any real dtype and nested lists are accepted.
    assert pcl_gaml.add(points.astype(np.float64).tolist(), pose(t=(0, 0.2, 0)), pose()) == pytest.approx(0.2, abs=1e-7)


def test_adds_by_hand():
    points = np.array([[1, 0, 0], [-1, 0, 0]], np.float32)
    half_turn = pose(math.pi)
    assert pcl_gaml.add(points, half_turn, pose()) == pytest.approx(2.0, abs=1e-6)
    assert pcl_gaml.adds(points, half_turn, pose()) == pytest.approx(0.0, abs=1e-6)
    # Shifted by 0.5 along x: each posed point's nearest neighbour is 0.5 away.
    assert pcl_gaml.adds(points, pose(t=(0.5, 0, 0)), pose()) == pytest.approx(0.5, abs=1e-6)


def test_auc_by_hand():
    errors = [0.0, 0.05, 0.1, float("inf")]
    assert pcl_gaml.auc(errors) == pytest.approx((1 + 0.5 + 0 + 0) / 4)
    assert pcl_gaml.auc(errors, max_threshold=0.2) == pytest.approx((1 + 0.75 + 0.5 + 0) / 4)
    assert pcl_gaml.auc(np.array([0.02, float("nan")])) == pytest.approx(0.4)
    assert pcl_gaml.auc([]) == 0.0
    with pytest.raises(pcl_gaml.InvalidInput):
        pcl_gaml.auc(errors, max_threshold=0.0)


def test_metric_arguments_are_checked():
    with pytest.raises(pcl_gaml.InvalidInput, match=r"add: points: expected an \(N, 3\) array.*got a float64 array "
                                                   r"of shape \(4, 2\)"):
        pcl_gaml.add(np.zeros((4, 2)), pose(), pose())
    with pytest.raises(pcl_gaml.InvalidInput, match=r"adds: pose_gt: expected a 4x4 rigid transform.*\(3, 3\)"):
        pcl_gaml.adds(np.zeros((4, 3)), pose(), np.eye(3))
    with pytest.raises(pcl_gaml.InvalidInput, match=r"add: pose_est: .*got a bool array"):
        pcl_gaml.add(np.zeros((4, 3)), np.eye(4, dtype=bool), pose())
