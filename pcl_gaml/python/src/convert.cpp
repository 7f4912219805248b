#include "convert.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pcl_gaml/error.h"

namespace pcl_gaml::python {

namespace {

std::string shapeOf(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string sizeText(int rows, int cols) { return "(" + std::to_string(rows) + ", " + std::to_string(cols); }

/// The object as an ndarray (lists and tuples are converted); null when NumPy cannot.
py::array asArray(py::handle obj) {
  if (py::isinstance<py::array>(obj)) return py::reinterpret_borrow<py::array>(obj);
  if (obj.is_none()) return py::array();
  py::array a = py::array::ensure(obj);
  if (!a) PyErr_Clear();
  return a;
}

template <typename T>
bool isDtype(const py::array& a) {
  return a.dtype().equal(py::dtype::of<T>());
}

/// Rows contiguous (elements packed within a row, rows `strides(0)` bytes apart, forward):
/// the layout a cv::Mat header can describe.
bool rowsContiguous(const py::array& a, py::ssize_t element_bytes) {
  if (a.ndim() < 2) return false;
  py::ssize_t inner = element_bytes;
  for (py::ssize_t d = a.ndim() - 1; d >= 1; --d) {
    if (a.shape(d) > 1 && a.strides(d) != inner) return false;
    inner *= a.shape(d);
  }
  return a.strides(0) >= inner && a.strides(0) % element_bytes == 0;
}

/// A real-valued array (float, int or uint dtype; not bool) as C-contiguous float64.
py::array_t<double, py::array::c_style | py::array::forcecast> realArray(py::handle obj, const std::string& where,
                                                                          const std::string& expected) {
  py::array a = asArray(obj);
  if (!a) badArgument(where, expected, obj);
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') badArgument(where, expected, obj);
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

}  // namespace

std::string describe(py::handle obj) {
  if (obj.is_none()) return "None";
  if (py::isinstance<py::array>(obj)) {
    const auto a = py::reinterpret_borrow<py::array>(obj);
    return "a " + std::string(py::str(a.dtype())) + " array of shape " + shapeOf(a);
  }
  const std::string type = py::str(py::type::handle_of(obj).attr("__name__"));
  if (py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) {
    py::array a = asArray(obj);
    if (a && a.dtype().kind() != 'O') return "a " + type + " of shape " + shapeOf(a);
  }
  return "a " + type;
}

void badArgument(const std::string& where, const std::string& expected, py::handle got) {
  throw InvalidInput(where + ": expected " + expected + ", got " + describe(got));
}

cv::Mat bgrFromRgb(py::handle rgb, const std::string& where) {
  const std::string expected = "a uint8 array of shape (H, W, 3) in RGB order";
  if (!py::isinstance<py::array>(rgb)) badArgument(where, expected, rgb);
  auto a = py::reinterpret_borrow<py::array>(rgb);
  if (!isDtype<std::uint8_t>(a) || a.ndim() != 3 || a.shape(2) != 3 || a.shape(0) < 1 || a.shape(1) < 1)
    badArgument(where, expected, rgb);
  if (!rowsContiguous(a, 1)) a = py::array_t<std::uint8_t, py::array::c_style>::ensure(a);
  const cv::Mat view(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), CV_8UC3,
                     const_cast<void*>(a.data()), static_cast<size_t>(a.strides(0)));
  cv::Mat bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

cv::Mat depthMetres(py::handle depth, const std::string& where, double depth_scale, int rows, int cols,
                    py::object* keep) {
  const std::string expected = "a float32 (metres) or uint16 (raw, with depth_scale) array of shape " +
                               sizeText(rows, cols) + ")";
  if (!py::isinstance<py::array>(depth)) badArgument(where, expected, depth);
  auto a = py::reinterpret_borrow<py::array>(depth);
  const bool is_float = isDtype<float>(a), is_u16 = isDtype<std::uint16_t>(a);
  if ((!is_float && !is_u16) || a.ndim() != 2 || a.shape(0) != rows || a.shape(1) != cols)
    badArgument(where, expected, depth);
  const py::ssize_t bytes = is_float ? 4 : 2;
  if (!rowsContiguous(a, bytes)) {
    a = is_float ? py::array(py::array_t<float, py::array::c_style>::ensure(a))
                 : py::array(py::array_t<std::uint16_t, py::array::c_style>::ensure(a));
  }
  const cv::Mat view(rows, cols, is_float ? CV_32FC1 : CV_16UC1, const_cast<void*>(a.data()),
                     static_cast<size_t>(a.strides(0)));
  if (is_float) {
    *keep = a;  // the Mat is a view of NumPy's buffer
    return view;
  }
  cv::Mat metres;
  view.convertTo(metres, CV_32FC1, checkedDepthScale(depth_scale, where) / 1000.0);
  return metres;
}

cv::Mat maskImage(py::handle mask, const std::string& where, int rows, int cols, py::object* keep) {
  const std::string expected = "a bool (or uint8, non-zero inside) array of shape " + sizeText(rows, cols) + ")";
  if (!py::isinstance<py::array>(mask)) badArgument(where, expected, mask);
  auto a = py::reinterpret_borrow<py::array>(mask);
  if ((!isDtype<bool>(a) && !isDtype<std::uint8_t>(a)) || a.ndim() != 2 || a.shape(0) != rows ||
      a.shape(1) != cols)
    badArgument(where, expected, mask);
  // NumPy's bool is one byte, 0 or 1: as CV_8UC1 it is already "non-zero inside".
  if (!rowsContiguous(a, 1)) {
    a = isDtype<bool>(a) ? py::array(py::array_t<bool, py::array::c_style>::ensure(a))
                         : py::array(py::array_t<std::uint8_t, py::array::c_style>::ensure(a));
  }
  *keep = a;
  return cv::Mat(rows, cols, CV_8UC1, const_cast<void*>(a.data()), static_cast<size_t>(a.strides(0)));
}

double checkedDepthScale(double depth_scale, const std::string& where) {
  if (!(depth_scale > 0) || !std::isfinite(depth_scale))
    throw InvalidInput(where + ": depth_scale must be a positive number of millimetres per raw unit, got " +
                       std::to_string(depth_scale));
  return depth_scale;
}

CameraIntrinsics intrinsics(py::handle K, const std::string& where, int cols, int rows, double depth_scale) {
  const std::string expected = "a 3x3 camera matrix [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]";
  const auto a = realArray(K, where, expected);
  if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3) badArgument(where, expected, K);
  CameraIntrinsics c;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c.K(r, k) = a.data()[3 * r + k];  // C-contiguous; not at(): itemsize
  if (!c.K.allFinite() || !(c.K(0, 0) > 0) || !(c.K(1, 1) > 0) || c.K(2, 0) != 0 || c.K(2, 1) != 0 ||
      c.K(2, 2) != 1 || c.K(1, 0) != 0)
    throw InvalidInput(where + ": expected " + expected + " with fx, fy > 0, got [[" + std::to_string(c.K(0, 0)) +
                       ", " + std::to_string(c.K(0, 1)) + ", " + std::to_string(c.K(0, 2)) + "], [" +
                       std::to_string(c.K(1, 0)) + ", " + std::to_string(c.K(1, 1)) + ", " +
                       std::to_string(c.K(1, 2)) + "], [" + std::to_string(c.K(2, 0)) + ", " +
                       std::to_string(c.K(2, 1)) + ", " + std::to_string(c.K(2, 2)) + "]]");
  c.width = cols;
  c.height = rows;
  c.depth_scale = depth_scale;
  return c;
}

Pose poseFrom(py::handle pose, const std::string& where) {
  const std::string expected = "a 4x4 rigid transform (object to camera, metres)";
  const auto a = realArray(pose, where, expected);
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) badArgument(where, expected, pose);
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) m(r, k) = a.data()[4 * r + k];
  if (!m.allFinite()) throw InvalidInput(where + ": the pose holds NaN or infinite values");
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6)
    throw InvalidInput(where + ": the pose's last row must be [0, 0, 0, 1] (a 4x4 x_cam = R x_obj + t)");
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 || R.determinant() < 0)
    throw InvalidInput(where + ": the pose's 3x3 block is not a rotation (orthonormal, determinant +1)");
  return Pose::fromMatrix(m);
}

std::vector<Eigen::Vector3f> pointsFrom(py::handle points, const std::string& where) {
  const std::string expected = "an (N, 3) array of points (metres), N >= 1";
  const auto a = realArray(points, where, expected);
  if (a.ndim() != 2 || a.shape(1) != 3 || a.shape(0) < 1) badArgument(where, expected, points);
  std::vector<Eigen::Vector3f> out(static_cast<size_t>(a.shape(0)));
  const double* p = a.data();
  for (size_t i = 0; i < out.size(); ++i, p += 3) out[i] = Eigen::Vector3d(p[0], p[1], p[2]).cast<float>();
  return out;
}

py::array arrayOf(const cv::Mat& image) {
  auto* owner = new cv::Mat(image);  // shares (and keeps) the buffer; rows may be padded
  py::capsule capsule(owner, [](void* p) { delete static_cast<cv::Mat*>(p); });
  py::dtype dtype;
  switch (owner->depth()) {
    case CV_8U: dtype = py::dtype::of<std::uint8_t>(); break;
    case CV_16U: dtype = py::dtype::of<std::uint16_t>(); break;
    case CV_32S: dtype = py::dtype::of<std::int32_t>(); break;
    case CV_32F: dtype = py::dtype::of<float>(); break;
    case CV_64F: dtype = py::dtype::of<double>(); break;
    default: throw InvalidInput("arrayOf: unsupported image type " + std::to_string(owner->type()));
  }
  const auto esz = static_cast<py::ssize_t>(owner->elemSize1());
  const py::ssize_t channels = owner->channels(), rows = owner->rows, cols = owner->cols;
  const auto step = static_cast<py::ssize_t>(owner->step[0]);
  if (channels == 1) return py::array(dtype, {rows, cols}, {step, esz}, owner->data, capsule);
  return py::array(dtype, {rows, cols, channels}, {step, esz * channels, esz}, owner->data, capsule);
}

py::array rgbArrayOf(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return arrayOf(rgb);
}

py::array poseArray(const Pose& pose) {
  const Eigen::Matrix4d m = pose.isometry().matrix();
  std::vector<double> v(16);
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) v[4 * r + k] = m(r, k);
  return ownedArray(std::move(v), {4, 4});
}

py::array matrixArray(const Eigen::Matrix3d& m) {
  std::vector<double> v(9);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) v[3 * r + k] = m(r, k);
  return ownedArray(std::move(v), {3, 3});
}

py::array pointsArray(const std::vector<Eigen::Vector3f>& points) {
  std::vector<float> v(3 * points.size());
  for (size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = points[i][k];
  return ownedArray(std::move(v), {static_cast<py::ssize_t>(points.size()), 3});
}

}  // namespace pcl_gaml::python
