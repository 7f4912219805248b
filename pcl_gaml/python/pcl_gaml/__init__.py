"""pcl_gaml: few-shot 6D object pose estimation from RGB-D (GAML), from Python.

Register an object never seen in training from a few annotated views, then estimate its pose
in RGB-D frames::

    import pcl_gaml
    ds = pcl_gaml.open_dataset("data/pbr_val", "test")
    obj = ds.load_model(1)
    views = [ds.load_view(k, 1) for k in ds.images_of(1)[:4]]
    est = pcl_gaml.Estimator(pcl_gaml.Model.load())      # the shipped model
    est.register(views, obj)
    r = est.estimate(rgb, depth, K)                        # NumPy arrays
    if r.found:
        print(r.pose, r.confidence)

Conventions (NumPy side):
  * rgb: (H, W, 3) uint8 in RGB order (OpenCV's BGR is used inside; converted for you);
  * depth: (H, W) float32 metres, 0 where there is no data; or uint16 raw with
    depth_scale = millimetres per unit (BOP's convention: 1.0 for mm);
  * K: 3x3 [[fx, 0, cx], [0, fy, cy], [0, 0, 1]];
  * poses: 4x4 float64 object-to-camera transforms in metres, x_cam = R x_obj + t;
  * masks: (H, W) bool.

Errors are pcl_gaml.Error subclasses carrying the C++ message: InvalidInput (also a ValueError;
a wrong array names the argument, the expected and the given dtype and shape), IoError (an
OSError), FormatError (a ValueError) and NotFound (a LookupError).
"""

import warnings as _warnings

import os as _os

# LibTorch's OpenMP team waits passively after a short spin unless the environment chooses (as
# the gaml tool does: long spinning waits stall when another process holds a core, and sleeping
# at once makes every parallel region wake its partner). libgomp reads this when it is loaded,
# i.e. on the import below, unless something imported before (NumPy with an OpenMP BLAS) loaded
# it already: then set OMP_WAIT_POLICY=PASSIVE GOMP_SPINCOUNT=10000 before starting Python.
if "OMP_WAIT_POLICY" not in _os.environ and "GOMP_SPINCOUNT" not in _os.environ:
    _os.environ["GOMP_SPINCOUNT"] = "10000"
_os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from . import _pcl_gaml  # noqa: E402
from ._pcl_gaml import (  # noqa: F401
    Dataset,
    Embedding,
    Error,
    Estimator,
    FormatError,
    Frame,
    GtInstance,
    InvalidInput,
    IoError,
    Model,
    MultiEstimator,
    NotFound,
    Object,
    Result,
    View,
    add,
    adds,
    auc,
    category_split,
    default_model_path,
    draw_overlay,
    open_dataset,
    procedural_categories,
    read_depth,
    read_image,
    network_math,
    set_network_math,
    set_threads,
    synth,
    write_image,
)

__version__ = _pcl_gaml.__version__

# pybind11 2.10 (Debian 12) finds NumPy's C API under numpy.core, which NumPy 2 renamed
# (numpy.core still works there, with a DeprecationWarning): load it once, quietly.
with _warnings.catch_warnings():
    _warnings.filterwarnings("ignore", message=r".*numpy\.core", category=DeprecationWarning)
    _pcl_gaml._init_numpy()

__all__ = [
    "Dataset", "Embedding", "Error", "Estimator", "FormatError", "Frame", "GtInstance",
    "InvalidInput", "IoError", "Model", "MultiEstimator", "NotFound", "Object", "Result", "View", "add", "adds",
    "auc", "category_split", "default_model_path", "draw_overlay", "open_dataset",
    "network_math", "procedural_categories", "read_depth", "read_image", "set_network_math", "set_threads", "synth",
    "write_image",
]

# help(pcl_gaml.Estimator) and reprs say pcl_gaml.X, not pcl_gaml._pcl_gaml.X.
for _name in __all__:
    _obj = globals()[_name]
    if isinstance(_obj, type) and _obj.__module__ == _pcl_gaml.__name__:
        _obj.__module__ = __name__
del _name, _obj
