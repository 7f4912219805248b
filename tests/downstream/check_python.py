"""The installed pcl_gaml package: imported from the prefix given, it finds its libraries
and the shipped model there (run by run_downstream.cmake with PYTHONPATH set to it)."""
import os
import sys

import pcl_gaml

prefix = os.path.realpath(sys.argv[1])
where = os.path.realpath(pcl_gaml.__file__)
assert where.startswith(prefix + os.sep), f"imported {where}, not from {prefix}"
assert os.path.realpath(pcl_gaml._pcl_gaml.__file__).startswith(prefix + os.sep), pcl_gaml._pcl_gaml.__file__
model_path = os.path.realpath(pcl_gaml.default_model_path())
assert model_path.startswith(prefix + os.sep), f"default model {model_path}, not under {prefix}"
model = pcl_gaml.Model.load()
print("python:", pcl_gaml.__version__, os.path.relpath(where, prefix), model.model_id,
      pcl_gaml.Estimator(model).config["seeds"])
