#pragma once
// The Python module's parts, one translation unit each (built in parallel):
//   module.cpp   - the module, its exceptions, threads and the default model path
//   data.cpp     - Object, Frame, View, datasets, metrics, overlays, images, synth
//   pipeline.cpp - Model, Embedding, Estimator, Result (the only one with the pipeline's
//                  PCL-heavy header; LibTorch stays inside learn/)
#include <string>

#include "convert.h"
#include "pcl_gaml/annotated_view.h"
#include "pcl_gaml/object_model.h"

namespace pcl_gaml::python {

void bindData(py::module_& m);
void bindPipeline(py::module_& m);

/// A frame from NumPy arrays (see convert.h); `keep` holds arrays the frame views in place.
RgbdFrame frameFrom(py::handle rgb, py::handle depth, py::handle K, double depth_scale, const std::string& where,
                    py::object* keep_depth);
/// A pcl_gaml.View, or a tuple (rgb, depth, K, pose, mask[, depth_scale]), as a view that
/// owns its images.
AnnotatedView viewFrom(py::handle view, const std::string& where);
/// A pcl_gaml.Object, or a path to a mesh file (loaded as Object.load(path) does).
ObjectModel objectFrom(py::handle object, const std::string& where);
/// A str or os.PathLike as a path.
std::string pathFrom(py::handle path, const std::string& where);
/// The shipped model next to this module (build tree or install prefix).
std::string defaultModelPath();

}  // namespace pcl_gaml::python
