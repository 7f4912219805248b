#pragma once
// NumPy <-> library types for the Python module. Every check raises pcl_gaml.InvalidInput
// naming the argument, what it should be and what it was:
//   "estimate: depth: expected a float32 (metres) or uint16 (with depth_scale) array of shape
//    (240, 240), got a float64 array of shape (240, 240)"
//
// NumPy 1.x and 2.x: pybind11 2.10 (Debian 12) reads the dtype descriptor's itemsize at the
// NumPy 1 offset, which moved in NumPy 2. Nothing here asks pybind11 for an itemsize: every
// array is created with explicit strides, dtypes are compared, not measured, and elements are
// read through data() (array_t::at() divides by the itemsize).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "pcl_gaml/camera.h"
#include "pcl_gaml/pose.h"

namespace pcl_gaml::python {

namespace py = pybind11;

/// "a float64 array of shape (3, 3)", "a list", "None".
std::string describe(py::handle obj);
/// Throws InvalidInput "<where>: expected <expected>, got <describe(got)>".
[[noreturn]] void badArgument(const std::string& where, const std::string& expected, py::handle got);

/// An HxWx3 uint8 RGB array as a new BGR image (the library's order). h, w: its size.
cv::Mat bgrFromRgb(py::handle rgb, const std::string& where);
/// Depth to CV_32FC1 metres, of size rows x cols: float32 metres is used in place when its
/// rows are contiguous (`keep` then holds the array), uint16 is raw * depth_scale mm.
cv::Mat depthMetres(py::handle depth, const std::string& where, double depth_scale, int rows, int cols,
                    py::object* keep);
/// A bool or uint8 HxW mask as CV_8UC1 (non-zero inside), in place when its rows are
/// contiguous (`keep` then holds the array).
cv::Mat maskImage(py::handle mask, const std::string& where, int rows, int cols, py::object* keep);
/// A 3x3 pinhole matrix (any real dtype) + the image size -> intrinsics.
CameraIntrinsics intrinsics(py::handle K, const std::string& where, int cols, int rows, double depth_scale);
/// A 4x4 rigid transform (any real dtype): finite, last row 0 0 0 1, rotation orthonormal.
Pose poseFrom(py::handle pose, const std::string& where);
/// An Nx3 array of points (any real dtype), N >= 1.
std::vector<Eigen::Vector3f> pointsFrom(py::handle points, const std::string& where);
/// depth_scale > 0 and finite.
double checkedDepthScale(double depth_scale, const std::string& where);

/// New arrays (NumPy owns nothing it did not get: the C++ buffer moves into a capsule).
template <typename T>
py::array ownedArray(std::vector<T> data, const std::vector<py::ssize_t>& shape) {
  auto* owner = new std::vector<T>(std::move(data));
  py::capsule capsule(owner, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t step = sizeof(T);
  for (size_t i = shape.size(); i-- > 0;) {
    strides[i] = step;
    step *= shape[i];
  }
  return py::array(py::dtype::of<T>(), shape, strides, owner->data(), capsule);
}
/// A cv::Mat as an array without a copy (the array keeps the Mat's buffer alive):
/// HxW for one channel, HxWxC otherwise.
py::array arrayOf(const cv::Mat& image);
/// A BGR image as a new HxWx3 RGB array.
py::array rgbArrayOf(const cv::Mat& bgr);
py::array poseArray(const Pose& pose);
py::array matrixArray(const Eigen::Matrix3d& m);
py::array pointsArray(const std::vector<Eigen::Vector3f>& points);
template <size_t N>
py::array pointsArray(const std::array<Eigen::Vector3f, N>& points) {
  return pointsArray(std::vector<Eigen::Vector3f>(points.begin(), points.end()));
}

}  // namespace pcl_gaml::python
