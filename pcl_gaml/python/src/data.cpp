// Object, Frame, View, datasets, metrics, overlays, images and synth for Python.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "bindings.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/eval/metrics.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/io/image.h"
#include "pcl_gaml/io/ply.h"
#include "pcl_gaml/keypoints.h"
#include "pcl_gaml/pipeline/overlay.h"
#include "pcl_gaml/synth/categories.h"
#include "pcl_gaml/synth/dataset_generator.h"
#include "pcl_gaml/synth/user_meshes.h"

namespace pcl_gaml::python {

namespace {

bool endsWithPly(std::string path) {
  std::transform(path.begin(), path.end(), path.begin(), [](unsigned char c) { return std::tolower(c); });
  return path.size() >= 4 && path.compare(path.size() - 4, 4, ".ply") == 0;
}

float unitScale(const std::string& unit, const std::string& where) {
  if (unit == "m") return 1.f;
  if (unit == "mm") return 0.001f;
  throw InvalidInput(where + ": unit must be 'm' or 'mm', got '" + unit + "'");
}

/// A mesh's model as the library's datasets make it: diameter, box, keypoints, symmetry.
ObjectModel modelOf(TriangleMesh mesh, int id, const std::string& name, const std::string& category,
                    const std::string& where) {
  mesh.validate(where);
  if (mesh.faces.empty()) throw InvalidInput(where + ": the mesh has no faces");
  if (mesh.normals.empty()) mesh.computeVertexNormals();
  ObjectModel model;
  model.id = id;
  model.name = name;
  model.category = category;
  model.mesh = std::move(mesh);
  model.updateFromMesh(true, 0);
  if (!(model.diameter > 0)) throw InvalidInput(where + ": the mesh is degenerate (zero diameter)");
  model.detectSymmetry();
  return model;
}

ObjectModel loadObject(const std::string& path, const std::string& unit, int id, const std::string& category) {
  const std::string where = "Object.load: " + path;
  const float scale = unitScale(unit, "Object.load");
  TriangleMesh mesh;
  if (endsWithPly(path)) {
    mesh = io::readPly(path);
    mesh.scale(scale);
  } else {
    mesh = synth::loadUserMesh(path, scale);
  }
  return modelOf(std::move(mesh), id, std::filesystem::path(path).stem().string(), category, where);
}

std::vector<Eigen::Vector3i> facesFrom(py::handle faces, size_t vertex_count, const std::string& where) {
  const std::string expected = "an (M, 3) integer array of vertex indices";
  py::array a = py::array::ensure(faces);
  if (!a) {
    PyErr_Clear();
    badArgument(where, expected, faces);
  }
  const char kind = a.dtype().kind();
  if ((kind != 'i' && kind != 'u') || a.ndim() != 2 || a.shape(1) != 3 || a.shape(0) < 1)
    badArgument(where, expected, faces);
  const auto f = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  std::vector<Eigen::Vector3i> out(static_cast<size_t>(f.shape(0)));
  const std::int64_t* p = f.data();
  for (size_t i = 0; i < out.size(); ++i, p += 3) {
    for (int k = 0; k < 3; ++k) {
      if (p[k] < 0 || p[k] >= static_cast<std::int64_t>(vertex_count))
        throw InvalidInput(where + ": face " + std::to_string(i) + " indexes vertex " + std::to_string(p[k]) +
                           " of " + std::to_string(vertex_count));
      out[i][k] = static_cast<int>(p[k]);
    }
  }
  return out;
}

py::array maskArray(const cv::Mat& mask) {
  std::vector<std::uint8_t> v(static_cast<size_t>(mask.rows) * mask.cols);
  for (int r = 0; r < mask.rows; ++r)
    for (int c = 0; c < mask.cols; ++c) v[static_cast<size_t>(r) * mask.cols + c] = mask.at<std::uint8_t>(r, c) != 0;
  py::array bytes = ownedArray(std::move(v), {mask.rows, mask.cols});
  return bytes.attr("view")(py::dtype::of<bool>());
}

io::ImageKey keyOf(const std::pair<int, int>& key) { return {key.first, key.second}; }

/// --categories of `gaml synth`: names, or the keywords train / novel (the preset's split) / all.
std::vector<std::string> resolveCategories(const std::vector<std::string>& given, const std::string& preset) {
  std::vector<std::string> out;
  for (const auto& c : given) {
    std::vector<std::string> add = {c};
    if (c == "train" || c == "novel") add = synth::categorySplit(preset, c == "novel");
    if (c == "all") {
      add.clear();
      for (const auto& info : synth::proceduralCategories()) add.push_back(info.name);
    }
    for (const auto& a : add) {
      if (!synth::isProceduralCategory(a)) throw InvalidInput("synth: categories: unknown category '" + a + "'");
      if (std::find(out.begin(), out.end(), a) == out.end()) out.push_back(a);
    }
  }
  return out;
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  for (char c : s + ",") {
    if (c != ',') {
      item += c;
    } else if (!item.empty()) {
      out.push_back(item);
      item.clear();
    }
  }
  return out;
}

CameraIntrinsics synthCamera(py::handle camera) {
  if (py::isinstance<py::str>(camera)) {
    const std::string name = camera.cast<std::string>();
    if (name == "crop") return CameraIntrinsics::mcmsDefault();
    if (name == "linemod") return CameraIntrinsics::linemod();
  }
  const std::string expected = "'crop', 'linemod' or (fx, fy, cx, cy, width, height)";
  std::vector<double> v;
  try {
    if (!py::isinstance<py::str>(camera)) v = camera.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
  }
  if (v.size() != 6) badArgument("synth: camera", expected, camera);
  if (!(v[0] > 0) || !(v[1] > 0) || v[4] < 1 || v[5] < 1 || v[4] != std::floor(v[4]) || v[5] != std::floor(v[5]) ||
      v[4] > 8192 || v[5] > 8192)
    throw InvalidInput("synth: camera: focal lengths must be > 0 and the size 1..8192 whole pixels");
  return CameraIntrinsics::fromFocal(v[0], v[1], v[2], v[3], static_cast<int>(v[4]), static_cast<int>(v[5]));
}

py::dict runSynth(const std::string& out, const std::string& preset, py::handle categories, int objects_per_category,
                  int images_per_object, const std::string& split, std::uint64_t seed, int threads,
                  const std::string& mesh_dir, const std::string& mesh_unit, int near_distractors, py::handle camera,
                  py::handle object_size, int distractors, const std::string& depth_model, bool noise, int sequence,
                  double sequence_degrees) {
  synth::DatasetConfig config;
  config.out = out;
  if (preset != "toy" && preset != "pbr" && preset != "occlusion")
    throw InvalidInput("synth: preset must be 'toy', 'pbr' or 'occlusion', got '" + preset + "'");
  config.scene.preset = synth::parsePreset(preset);
  config.scene.noise.enabled = noise;
  const bool crop = py::isinstance<py::str>(camera) && camera.cast<std::string>() == "crop";
  config.scene.camera = synthCamera(camera);
  std::vector<double> size;
  if (!object_size.is_none()) {
    try {
      size = object_size.cast<std::vector<double>>();
    } catch (const py::cast_error&) {
      badArgument("synth: object_size", "None or (min, max) pixels", object_size);
    }
    if (size.size() != 2) badArgument("synth: object_size", "None or (min, max) pixels", object_size);
  } else if (!crop) {
    size = {60, 200};
  }
  if (!size.empty()) {
    config.scene.min_object_pixels = static_cast<float>(size[0]);
    config.scene.max_object_pixels = static_cast<float>(size[1]);
    if (!(size[0] >= 8 && size[0] <= size[1]))
      throw InvalidInput("synth: object_size must be (min, max) pixels with 8 <= min <= max");
  }
  if (depth_model != "auto" && depth_model != "simple" && depth_model != "sensor")
    throw InvalidInput("synth: depth_model must be 'simple', 'sensor' or 'auto', got '" + depth_model + "'");
  config.scene.noise.sensor = depth_model == "sensor" || (depth_model == "auto" && !crop);
  if (!crop) config.depth_scale_mm = 1.0;  // camera frames reach farther: mm, as LineMOD's
  if (distractors < 0) throw InvalidInput("synth: distractors must be >= 0");
  if (near_distractors < 0 || near_distractors > distractors)
    throw InvalidInput("synth: near_distractors must be in [0, distractors=" + std::to_string(distractors) + "]");
  config.scene.distractors = distractors;
  config.scene.near_distractors = near_distractors;
  std::vector<std::string> names;
  if (py::isinstance<py::str>(categories)) {
    names = splitList(categories.cast<std::string>());
  } else {
    try {
      names = categories.cast<std::vector<std::string>>();
    } catch (const py::cast_error&) {
      badArgument("synth: categories", "a comma-separated str or a list of category names", categories);
    }
  }
  config.categories = resolveCategories(names, preset);
  if (objects_per_category < 1 || images_per_object < 1)
    throw InvalidInput("synth: objects_per_category and images_per_object must be >= 1");
  config.objects_per_category = objects_per_category;
  config.images_per_object = images_per_object;
  if (sequence < 0 || !std::isfinite(sequence_degrees))
    throw InvalidInput("synth: sequence must be >= 0 and sequence_degrees a number");
  config.sequence_frames = sequence;
  config.sequence_degrees = sequence_degrees;
  config.split = split;
  config.seed = seed;
  config.threads = threads;
  config.mesh_dir = mesh_dir;
  config.mesh_scale = unitScale(mesh_unit, "synth: mesh_unit");
  if (config.categories.empty() && config.mesh_dir.empty())
    throw InvalidInput("synth: no categories and no mesh_dir: nothing to generate");
  synth::DatasetReport r;
  {
    py::gil_scoped_release release;
    r = synth::DatasetGenerator(config).run();
  }
  py::dict report;
  report["objects"] = r.objects;
  report["scenes_written"] = r.scenes_written;
  report["scenes_skipped"] = r.scenes_skipped;
  report["images"] = r.images;
  report["out"] = out;
  return report;
}

}  // namespace

std::string pathFrom(py::handle path, const std::string& where) {
  if (py::isinstance<py::str>(path)) return path.cast<std::string>();
  if (py::hasattr(path, "__fspath__")) {
    py::object p = path.attr("__fspath__")();
    if (py::isinstance<py::str>(p)) return p.cast<std::string>();
  }
  badArgument(where, "a path (str or os.PathLike)", path);
}

RgbdFrame frameFrom(py::handle rgb, py::handle depth, py::handle K, double depth_scale, const std::string& where,
                    py::object* keep_depth) {
  RgbdFrame frame;
  frame.rgb = bgrFromRgb(rgb, where + ": rgb");
  frame.depth = depthMetres(depth, where + ": depth", depth_scale, frame.rgb.rows, frame.rgb.cols, keep_depth);
  frame.camera = intrinsics(K, where + ": K", frame.rgb.cols, frame.rgb.rows, checkedDepthScale(depth_scale, where));
  frame.source = where;
  return frame;
}

AnnotatedView viewFrom(py::handle view, const std::string& where) {
  if (py::isinstance<AnnotatedView>(view)) return view.cast<AnnotatedView>();
  const std::string expected = "a pcl_gaml.View or a tuple (rgb, depth, K, pose, mask[, depth_scale])";
  if (!py::isinstance<py::tuple>(view) && !py::isinstance<py::list>(view)) badArgument(where, expected, view);
  const auto items = py::reinterpret_borrow<py::sequence>(view);
  if (items.size() != 5 && items.size() != 6)
    throw InvalidInput(where + ": expected " + expected + ", got a " + std::to_string(items.size()) + "-tuple");
  double depth_scale = 1.0;
  if (items.size() == 6) {
    try {
      depth_scale = items[5].cast<double>();
    } catch (const py::cast_error&) {
      badArgument(where + ": depth_scale", "a number (millimetres per raw depth unit)", items[5]);
    }
  }
  AnnotatedView v;
  py::object keep;
  v.frame = frameFrom(items[0], items[1], items[2], depth_scale, where, &keep);
  v.frame.depth = v.frame.depth.clone();  // the view owns its images
  v.object_to_camera = poseFrom(items[3], where + ": pose");
  v.visible_mask = maskImage(items[4], where + ": mask", v.frame.rgb.rows, v.frame.rgb.cols, &keep) != 0;
  return v;
}

ObjectModel objectFrom(py::handle object, const std::string& where) {
  if (py::isinstance<ObjectModel>(object)) return object.cast<ObjectModel>();
  if (py::isinstance<py::str>(object) || py::hasattr(object, "__fspath__"))
    return loadObject(pathFrom(object, where), "m", 0, "");
  badArgument(where, "a pcl_gaml.Object or the path of a mesh file in metres", object);
}

void bindData(py::module_& m) {
  // ---- Object ----
  py::class_<ObjectModel>(m, "Object",
                          "An object model: triangle mesh in metres (object coordinates), diameter, 9 keypoints\n"
                          "(8 farthest-point samples on the surface, then the box centre) and symmetry.\n\n"
                          "Get one from a dataset (Dataset.load_model), a mesh file (Object.load) or arrays\n"
                          "(Object.from_mesh).")
      .def_static(
          "load",
          [](py::handle path, const std::string& unit, int id, const std::string& category) {
            return loadObject(pathFrom(path, "Object.load: path"), unit, id, category);
          },
          py::arg("path"), py::arg("unit") = "m", py::arg("id") = 0, py::arg("category") = "",
          "load(path, unit='m', id=0, category='') -> Object\n\n"
          "Reads a mesh file: PLY with the library's reader (vertex colours kept; without them, a texture\n"
          "named by 'comment TextureFile' mapped by texture_u / texture_v), any other format Assimp reads\n"
          "(.obj+.mtl, .stl, .off, .dae, .glb, ...; a texture mapped by the texture coordinates).\n"
          "unit: 'm' or 'mm' (BOP models are mm).\n"
          "Computes diameter, box, keypoints (seed 0) and symmetries.\n"
          "Raises IoError (missing/unreadable), FormatError (corrupt), InvalidInput (bad unit or mesh).")
      .def_static(
          "from_mesh",
          [](py::handle vertices, py::handle faces, py::handle colors, int id, const std::string& name,
             const std::string& category) {
            TriangleMesh mesh;
            mesh.vertices = pointsFrom(vertices, "Object.from_mesh: vertices");
            mesh.faces = facesFrom(faces, mesh.vertices.size(), "Object.from_mesh: faces");
            if (!colors.is_none()) {
              mesh.colors = pointsFrom(colors, "Object.from_mesh: colors");
              if (mesh.colors.size() != mesh.vertices.size())
                throw InvalidInput("Object.from_mesh: colors: expected one RGB colour in [0, 1] per vertex (" +
                                   std::to_string(mesh.vertices.size()) + "), got " +
                                   std::to_string(mesh.colors.size()));
            }
            return modelOf(std::move(mesh), id, name, category, "Object.from_mesh");
          },
          py::arg("vertices"), py::arg("faces"), py::arg("colors") = py::none(), py::arg("id") = 0,
          py::arg("name") = "", py::arg("category") = "",
          "from_mesh(vertices, faces, colors=None, id=0, name='', category='') -> Object\n\n"
          "vertices: (N, 3) float, metres; faces: (M, 3) int vertex indices, counter-clockwise seen\n"
          "from outside; colors: optional (N, 3) RGB in [0, 1].")
      .def_readwrite("id", &ObjectModel::id, "Object id (the dataset's obj_id).")
      .def_readwrite("name", &ObjectModel::name, "Name, e.g. 'obj_000001'.")
      .def_readwrite("category", &ObjectModel::category, "Category name; '' when unknown.")
      .def_readonly("diameter", &ObjectModel::diameter, "Largest distance between two vertices, metres.")
      .def_readonly("symmetric", &ObjectModel::symmetric, "The object has a symmetry (ADD-S applies).")
      .def_property_readonly(
          "symmetry", [](const ObjectModel& o) { return o.symmetry.describe(); },
          "The detected (or dataset's) symmetries, described in words.")
      .def_property_readonly(
          "keypoints", [](const ObjectModel& o) { return pointsArray(o.keypoints); },
          "(9, 3) float32 keypoints in object coordinates, metres; the last is the box centre.")
      .def_property_readonly(
          "vertices", [](const ObjectModel& o) { return pointsArray(o.mesh.vertices); },
          "(N, 3) float32 mesh vertices, metres (a copy).")
      .def_property_readonly(
          "faces",
          [](const ObjectModel& o) {
            std::vector<std::int32_t> v;
            v.reserve(3 * o.mesh.faces.size());
            for (const auto& f : o.mesh.faces) v.insert(v.end(), {f[0], f[1], f[2]});
            return ownedArray(std::move(v), {static_cast<py::ssize_t>(o.mesh.faces.size()), 3});
          },
          "(M, 3) int32 triangles (a copy).")
      .def_property_readonly(
          "colors", [](const ObjectModel& o) { return pointsArray(o.mesh.colors); },
          "(N, 3) float32 vertex colours, RGB in [0, 1]; (0, 3) when the mesh has none.")
      .def(
          "sample_points", [](const ObjectModel& o, int count, unsigned seed) {
            if (count < 1) throw InvalidInput("Object.sample_points: count must be >= 1");
            return pointsArray(sampleSurface(o.mesh, count, seed));
          },
          py::arg("count") = 2000, py::arg("seed") = 0,
          "sample_points(count=2000, seed=0) -> (count, 3) float32\n\n"
          "Points uniform over the surface (deterministic in seed), e.g. for add() / adds().")
      .def("__repr__", [](const ObjectModel& o) {
        return "<pcl_gaml.Object id=" + std::to_string(o.id) + " name='" + o.name + "' category='" + o.category +
               "' diameter=" + std::to_string(o.diameter) + " m, " + std::to_string(o.mesh.vertices.size()) +
               " vertices>";
      });

  // ---- Frame ----
  py::class_<RgbdFrame>(m, "Frame",
                        "An RGB-D image with its camera. Inside, the library keeps BGR (OpenCV's order); the\n"
                        "properties give NumPy arrays in RGB.")
      .def(py::init([](py::handle rgb, py::handle depth, py::handle K, double depth_scale) {
             py::object keep;
             RgbdFrame f = frameFrom(rgb, depth, K, depth_scale, "Frame", &keep);
             f.depth = f.depth.clone();
             f.validate();
             return f;
           }),
           py::arg("rgb"), py::arg("depth"), py::arg("K"), py::arg("depth_scale") = 1.0,
           "Frame(rgb, depth, K, depth_scale=1.0)\n\n"
           "rgb: (H, W, 3) uint8, RGB order. depth: (H, W) float32 metres (0 = no data), or uint16 raw\n"
           "with depth_scale millimetres per unit (BOP's convention: 1.0 for mm, 0.1 for 0.1 mm).\n"
           "K: 3x3 [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]. The frame keeps copies.")
      .def_property_readonly(
          "rgb", [](const RgbdFrame& f) { return rgbArrayOf(f.rgb); }, "(H, W, 3) uint8, RGB (a copy).")
      .def_property_readonly(
          "depth", [](const RgbdFrame& f) { return arrayOf(f.depth); },
          "(H, W) float32 depth in metres, 0 where there is none (shares the frame's buffer).")
      .def_property_readonly(
          "K", [](const RgbdFrame& f) { return matrixArray(f.camera.K); }, "3x3 camera matrix (float64).")
      .def_property_readonly(
          "width", [](const RgbdFrame& f) { return f.camera.width; }, "Image width, pixels.")
      .def_property_readonly(
          "height", [](const RgbdFrame& f) { return f.camera.height; }, "Image height, pixels.")
      .def_readonly("source", &RgbdFrame::source, "Where the frame came from (file, or 'scene/image').")
      .def("__repr__", [](const RgbdFrame& f) {
        return "<pcl_gaml.Frame " + std::to_string(f.camera.width) + "x" + std::to_string(f.camera.height) + " '" +
               f.source + "'>";
      });

  // ---- View ----
  py::class_<AnnotatedView>(m, "View",
                            "A context view: an RGB-D frame, the object's pose in it and its visible mask.\n"
                            "Estimator.register also takes plain tuples (rgb, depth, K, pose, mask[, depth_scale]).")
      .def(py::init([](py::handle rgb, py::handle depth, py::handle K, py::handle pose, py::handle mask,
                       double depth_scale, int object_id) {
             AnnotatedView v = viewFrom(py::make_tuple(rgb, depth, K, pose, mask, depth_scale), "View");
             v.object_id = object_id;
             return v;
           }),
           py::arg("rgb"), py::arg("depth"), py::arg("K"), py::arg("pose"), py::arg("mask"),
           py::arg("depth_scale") = 1.0, py::arg("object_id") = 0,
           "View(rgb, depth, K, pose, mask, depth_scale=1.0, object_id=0)\n\n"
           "rgb: (H, W, 3) uint8 RGB; depth: (H, W) float32 metres or uint16 raw (depth_scale mm per\n"
           "unit); K: 3x3; pose: 4x4 object-to-camera transform, metres (x_cam = R x_obj + t);\n"
           "mask: (H, W) bool (or uint8 non-zero), True where the object is visible. Copies its inputs.")
      .def_property_readonly(
          "frame", [](const AnnotatedView& v) { return v.frame; }, "The view's Frame.")
      .def_property_readonly(
          "rgb", [](const AnnotatedView& v) { return rgbArrayOf(v.frame.rgb); }, "(H, W, 3) uint8 RGB (a copy).")
      .def_property_readonly(
          "depth", [](const AnnotatedView& v) { return arrayOf(v.frame.depth); }, "(H, W) float32 metres.")
      .def_property_readonly(
          "K", [](const AnnotatedView& v) { return matrixArray(v.frame.camera.K); }, "3x3 camera matrix.")
      .def_property_readonly(
          "pose", [](const AnnotatedView& v) { return poseArray(v.object_to_camera); },
          "4x4 float64 object-to-camera transform, metres.")
      .def_property_readonly(
          "mask", [](const AnnotatedView& v) { return maskArray(v.visible_mask); }, "(H, W) bool visible mask.")
      .def_readonly("object_id", &AnnotatedView::object_id, "The object's id.")
      .def_readonly("rendered_from_mesh", &AnnotatedView::rendered_from_mesh,
                    "True for a view drawn from the object's mesh to register it, False for a captured one.")
      .def_readonly("visible_fraction", &AnnotatedView::visible_fraction,
                    "Visible fraction of the object's projection (BOP's visib_fract), or -1.")
      .def("__repr__", [](const AnnotatedView& v) {
        return "<pcl_gaml.View of object " + std::to_string(v.object_id) + ", " +
               std::to_string(v.frame.camera.width) + "x" + std::to_string(v.frame.camera.height) + " '" +
               v.frame.source + "'>";
      });

  // ---- datasets ----
  py::class_<io::GtInstance>(m, "GtInstance", "One annotated object instance in an image (BOP's scene_gt entry).")
      .def_readonly("obj_id", &io::GtInstance::obj_id)
      .def_readonly("gt_index", &io::GtInstance::gt_index, "Position in the image's list (names the mask file).")
      .def_property_readonly(
          "pose", [](const io::GtInstance& g) { return poseArray(g.object_to_camera); },
          "4x4 object-to-camera transform, metres.")
      .def_readonly("visible_fraction", &io::GtInstance::visible_fraction, "-1 when the dataset does not say.")
      .def("__repr__", [](const io::GtInstance& g) {
        return "<pcl_gaml.GtInstance obj_id=" + std::to_string(g.obj_id) + " gt_index=" + std::to_string(g.gt_index) +
               ">";
      });

  py::class_<io::PoseDataset, std::shared_ptr<io::PoseDataset>>(
      m, "Dataset",
      "A dataset of annotated RGB-D images (BOP or Linemod_preprocessed); open one with\n"
      "open_dataset(). Images are keyed by (scene_id, im_id) tuples. Units are metres.")
      .def("object_ids", &io::PoseDataset::objectIds, "object_ids() -> list of int: the object ids that have a model, ascending.")
      .def("load_model", &io::PoseDataset::loadModel, py::arg("obj_id"),
           "load_model(obj_id) -> Object  (metres, with keypoints and symmetry)")
      .def(
          "images", [](const io::PoseDataset& d) {
            std::vector<std::pair<int, int>> out;
            for (const auto& k : d.images()) out.emplace_back(k.scene_id, k.im_id);
            return out;
          },
          "images() -> list of (scene_id, im_id), sorted: every image of the split.")
      .def(
          "images_of", [](const io::PoseDataset& d, int obj_id) {
            std::vector<std::pair<int, int>> out;
            for (const auto& k : d.imagesOf(obj_id)) out.emplace_back(k.scene_id, k.im_id);
            return out;
          },
          py::arg("obj_id"), "images_of(obj_id) -> list of (scene_id, im_id) in which the object is annotated.")
      .def(
          "ground_truth", [](const io::PoseDataset& d, std::pair<int, int> key) { return d.groundTruth(keyOf(key)); },
          py::arg("key"), "ground_truth((scene_id, im_id)) -> list of GtInstance")
      .def(
          "load_frame",
          [](const io::PoseDataset& d, std::pair<int, int> key) {
            py::gil_scoped_release release;
            return d.loadFrame(keyOf(key));
          },
          py::arg("key"), "load_frame((scene_id, im_id)) -> Frame")
      .def(
          "load_view",
          [](const io::PoseDataset& d, std::pair<int, int> key, int obj_id) {
            py::gil_scoped_release release;
            return d.loadView(keyOf(key), obj_id);
          },
          py::arg("key"), py::arg("obj_id"),
          "load_view((scene_id, im_id), obj_id) -> View  (frame, pose, visible mask)\n"
          "Raises NotFound when the object is not annotated in that image.")
      .def(
          "load_visible_mask",
          [](const io::PoseDataset& d, std::pair<int, int> key, int gt_index) {
            return maskArray(d.loadVisibleMask(keyOf(key), gt_index));
          },
          py::arg("key"), py::arg("gt_index"), "load_visible_mask((scene_id, im_id), gt_index) -> (H, W) bool")
      .def("categories", &io::PoseDataset::categories, "categories() -> {obj_id: category} ({} when none).");

  m.def(
      "open_dataset", [](py::handle path, const std::string& split) {
        return io::openDataset(pathFrom(path, "open_dataset: path"), split);
      },
      py::arg("path"), py::arg("split") = "test",
      "open_dataset(path, split='test') -> Dataset\n\n"
      "Opens a BOP dataset root (models/ and a split folder: 'train', 'test', 'train_pbr', ...) or a\n"
      "Linemod_preprocessed root (data/NN/), whichever it is. Raises IoError / FormatError naming the\n"
      "file and field.");

  // ---- metrics ----
  m.def(
      "add", [](py::handle points, py::handle pose_est, py::handle pose_gt) {
        return eval::add(pointsFrom(points, "add: points"), poseFrom(pose_est, "add: pose_est"),
                         poseFrom(pose_gt, "add: pose_gt"));
      },
      py::arg("points"), py::arg("pose_est"), py::arg("pose_gt"),
      "add(points, pose_est, pose_gt) -> float\n\n"
      "ADD, metres: mean over the (N, 3) model points x of |(R_est x + t_est) - (R_gt x + t_gt)|.\n"
      "Poses are 4x4. A pose counts as correct (ADD-0.1d) when add < 0.1 * diameter.");
  m.def(
      "adds", [](py::handle points, py::handle pose_est, py::handle pose_gt) {
        return eval::adds(pointsFrom(points, "adds: points"), poseFrom(pose_est, "adds: pose_est"),
                          poseFrom(pose_gt, "adds: pose_gt"));
      },
      py::arg("points"), py::arg("pose_est"), py::arg("pose_gt"),
      "adds(points, pose_est, pose_gt) -> float\n\n"
      "ADD-S, metres: mean over x of the distance from the ground-truth-posed x to the nearest\n"
      "estimate-posed model point (symmetric objects).");
  m.def(
      "auc",
      [](const std::vector<double>& errors, double max_threshold) { return eval::accuracyAuc(errors, max_threshold); },
      py::arg("errors"), py::arg("max_threshold") = eval::kAucMaxThreshold,
      "auc(errors, max_threshold=0.1) -> float in [0, 1]\n\n"
      "Area under accuracy(threshold) for thresholds 0..max_threshold metres, divided by\n"
      "max_threshold (PoseCNN's ADD(-S) AUC): the mean of max(0, 1 - e / max_threshold). NaN and\n"
      "infinite errors (pose not found) count as 0; no errors gives 0.");

  // ---- overlays and images ----
  m.def(
      "draw_overlay",
      [](py::handle rgb, py::handle K, const ObjectModel& object, py::handle pose, py::handle keypoints,
         py::handle gt_pose) {
        const cv::Mat bgr = bgrFromRgb(rgb, "draw_overlay: rgb");
        const CameraIntrinsics cam = intrinsics(K, "draw_overlay: K", bgr.cols, bgr.rows, 1.0);
        Pose est, gt;
        std::array<Eigen::Vector3f, kNumKeypoints> kp{};
        if (!pose.is_none()) est = poseFrom(pose, "draw_overlay: pose");
        if (!gt_pose.is_none()) gt = poseFrom(gt_pose, "draw_overlay: gt_pose");
        if (!keypoints.is_none()) {
          const auto p = pointsFrom(keypoints, "draw_overlay: keypoints");
          if (p.size() != kp.size())
            badArgument("draw_overlay: keypoints", "a (9, 3) array of camera-frame keypoints", keypoints);
          std::copy(p.begin(), p.end(), kp.begin());
        }
        return rgbArrayOf(drawPoseOverlay(bgr, cam, object, pose.is_none() ? nullptr : &est,
                                          keypoints.is_none() ? nullptr : &kp, gt_pose.is_none() ? nullptr : &gt));
      },
      py::arg("rgb"), py::arg("K"), py::arg("object"), py::arg("pose") = py::none(),
      py::arg("keypoints") = py::none(), py::arg("gt_pose") = py::none(),
      "draw_overlay(rgb, K, object, pose=None, keypoints=None, gt_pose=None) -> (H, W, 3) uint8 RGB\n\n"
      "A copy of rgb with the object's outline at pose (green) and at gt_pose (red), ground-truth\n"
      "keypoints as triangles and keypoints (9x3, camera frame, e.g. Result.keypoints) as circles.");
  m.def(
      "read_image", [](py::handle path) { return rgbArrayOf(io::readColor(pathFrom(path, "read_image: path"))); },
      py::arg("path"), "read_image(path) -> (H, W, 3) uint8 RGB  (PNG, JPEG, ...; grey is expanded)");
  m.def(
      "read_depth",
      [](py::handle path, double depth_scale) {
        return arrayOf(io::readDepth(pathFrom(path, "read_depth: path"), checkedDepthScale(depth_scale, "read_depth")));
      },
      py::arg("path"), py::arg("depth_scale") = 1.0,
      "read_depth(path, depth_scale=1.0) -> (H, W) float32 metres\n\n"
      "A 16-bit depth PNG of raw units of depth_scale millimetres (BOP's scene_camera depth_scale).");
  m.def(
      "write_image",
      [](py::handle path, py::handle image) {
        const std::string where = "write_image: image";
        cv::Mat out;
        if (py::isinstance<py::array>(image) && py::reinterpret_borrow<py::array>(image).ndim() == 2) {
          const auto a = py::reinterpret_borrow<py::array>(image);
          py::object keep;
          out = maskImage(image, where, static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), &keep).clone();
          if (a.dtype().kind() == 'b') out *= 255;
        } else {
          out = bgrFromRgb(image, where);
        }
        io::writeImage(pathFrom(path, "write_image: path"), out);
      },
      py::arg("path"), py::arg("image"),
      "write_image(path, image) -> None\n\n"
      "Writes (H, W, 3) uint8 RGB, (H, W) uint8 grey or (H, W) bool (as 0 / 255), atomically; the\n"
      "extension chooses the format (.png, .jpg, ...).");

  // ---- synth ----
  m.def("synth", &runSynth, py::arg("out"), py::kw_only(), py::arg("preset") = "pbr", py::arg("categories") = "train",
        py::arg("objects_per_category") = 30, py::arg("images_per_object") = 50, py::arg("split") = "train",
        py::arg("seed") = 0, py::arg("threads") = 0, py::arg("mesh_dir") = "", py::arg("mesh_unit") = "m",
        py::arg("near_distractors") = 0, py::arg("camera") = "crop", py::arg("object_size") = py::none(),
        py::arg("distractors") = 4, py::arg("depth_model") = "auto", py::arg("noise") = true, py::arg("sequence") = 0,
        py::arg("sequence_degrees") = 90.0,
        "synth(out, *, preset='pbr', categories='train', objects_per_category=30, images_per_object=50,\n"
        "      split='train', seed=0, threads=0, mesh_dir='', mesh_unit='m', near_distractors=0,\n"
        "      camera='crop', object_size=None, distractors=4, depth_model='auto', noise=True,\n"
        "      sequence=0, sequence_degrees=90.0) -> dict\n\n"
        "Generates an MCMS-style synthetic BOP dataset in `out` (what `gaml synth` does, same options):\n"
        "one scene per object (scene_id = obj_id), rendered on the CPU, deterministic in seed; a\n"
        "re-run skips complete scenes. Open it with open_dataset(out, split).\n"
        "  preset: 'toy' | 'pbr' | 'occlusion'\n"
        "  categories: names (list or comma str); keywords 'train' / 'novel' (the preset's paper split),\n"
        "    'all'; procedural_categories() lists them. '' or [] with mesh_dir: only your meshes\n"
        "  split: BOP split folder; test objects differ from train objects\n"
        "  mesh_dir, mesh_unit: a folder of your meshes (one category, or one per sub-folder); 'm' | 'mm'\n"
        "  camera: 'crop' (240x240, the training crops) | 'linemod' (640x480) | (fx, fy, cx, cy, w, h)\n"
        "  object_size: (min, max) object diameter in pixels (default (60, 200) unless camera='crop')\n"
        "  distractors, near_distractors: other objects in the room, and how many stand beside it\n"
        "  depth_model: 'simple' | 'sensor' | 'auto' (simple for crop); noise: depth noise on/off\n"
        "  sequence, sequence_degrees: tracking data, this many more images per scene after the random\n"
        "    ones, a camera sweeping sequence_degrees around the object in one room\n"
        "Returns {'objects', 'scenes_written', 'scenes_skipped', 'images', 'out'}. Releases the GIL.");
  m.def(
      "procedural_categories",
      [] {
        std::vector<std::string> names;
        for (const auto& c : synth::proceduralCategories()) names.push_back(c.name);
        return names;
      },
      "procedural_categories() -> list of str: every procedural category synth() can render.");
  m.def("category_split", &synth::categorySplit, py::arg("preset"), py::arg("novel") = false,
        "category_split(preset, novel=False) -> list of str: the paper's train (or novel) categories.");
}

}  // namespace pcl_gaml::python
