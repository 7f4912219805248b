"""Shared fixtures: a tiny generated dataset (fixed seed), the shipped model, an estimator
registered from the first views of the dataset's object."""
import os

import pytest

import pcl_gaml

CONTEXT_VIEWS = 4
IMAGES = 8  # 4 context views, 4 targets


def pytest_configure(config):
    # ctest runs suites in parallel: one LibTorch thread here, as the C++ suites use.
    pcl_gaml.set_threads(1)


@pytest.fixture(scope="session")
def dataset_dir(tmp_path_factory):
    root = str(tmp_path_factory.mktemp("data") / "mug")
    report = pcl_gaml.synth(root, preset="pbr", categories=["mug"], objects_per_category=1,
                            images_per_object=IMAGES, split="test", seed=7, threads=1)
    assert report["objects"] == 1 and report["images"] == IMAGES
    return root


@pytest.fixture(scope="session")
def dataset(dataset_dir):
    return pcl_gaml.open_dataset(dataset_dir, "test")


@pytest.fixture(scope="session")
def obj(dataset):
    return dataset.load_model(1)


@pytest.fixture(scope="session")
def keys(dataset):
    k = dataset.images_of(1)
    assert len(k) == IMAGES
    return k


@pytest.fixture(scope="session")
def views(dataset, keys):
    return [dataset.load_view(k, 1) for k in keys[:CONTEXT_VIEWS]]


@pytest.fixture(scope="session")
def targets(dataset, keys):
    return [dataset.load_view(k, 1) for k in keys[CONTEXT_VIEWS:]]


@pytest.fixture(scope="session")
def model():
    return pcl_gaml.Model.load()


@pytest.fixture(scope="session")
def estimator(model, views, obj):
    est = pcl_gaml.Estimator(model)
    est.register(views, obj)
    return est


@pytest.fixture(scope="session")
def repo_root():
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
