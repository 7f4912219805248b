#include "mesh_view_args.h"

#include <filesystem>

#include "pcl_gaml/synth/user_meshes.h"

namespace gaml_cli {

void declareMeshViewArgs(Args& args, const std::string& prefix) {
  args.option(prefix + "camera", "crop",
              "camera the views are rendered with: crop (240x240, the training scale) | linemod | "
              "fx,fy,cx,cy,w,h (larger frames are zoomed to the training scale around the object)")
      .option(prefix + "elevation", "15,70",
              "MIN,MAX degrees: the views look from this band above the object's base plane (mesh z up)")
      .option(prefix + "depth-model", "auto", "depth noise of the views: simple | sensor | auto (simple for crop)")
      .option(prefix + "distractors", "4", "procedural objects in the rendered room")
      .option(prefix + "up", "z", "the mesh's up axis: x | y | z | -x | -y | -z (glTF and many OBJ files: y)");
}

pcl_gaml::synth::MeshViewsConfig meshViewsConfig(const Args& args, const std::string& prefix) {
  pcl_gaml::synth::MeshViewsConfig c;
  c.camera = cameraFromSpec(args.str(prefix + "camera"), prefix + "camera");
  const std::vector<double> el = args.reals(prefix + "elevation");
  if (el.size() != 2 || el[0] < 0 || el[0] > el[1] || el[1] > 85)
    throw UsageError("--" + prefix + "elevation must be MIN,MAX degrees with 0 <= MIN <= MAX <= 85");
  c.min_elevation_deg = static_cast<float>(el[0]);
  c.max_elevation_deg = static_cast<float>(el[1]);
  const std::string depth = args.str(prefix + "depth-model");
  if (depth != "auto" && depth != "simple" && depth != "sensor")
    throw UsageError("--" + prefix + "depth-model must be simple, sensor or auto, got '" + depth + "'");
  c.noise.sensor = depth == "sensor" || (depth == "auto" && args.str(prefix + "camera") != "crop");
  c.distractors = args.integer(prefix + "distractors");
  const std::string up = args.str(prefix + "up");
  const bool negative = !up.empty() && up[0] == '-';
  const std::string axis = negative ? up.substr(1) : up;
  if (axis != "x" && axis != "y" && axis != "z")
    throw UsageError("--" + prefix + "up must be x, y, z, -x, -y or -z, got '" + up + "'");
  c.up = Eigen::Vector3f::Unit(axis == "x" ? 0 : axis == "y" ? 1 : 2) * (negative ? -1.f : 1.f);
  if (c.distractors < 0) throw UsageError("--" + prefix + "distractors must be >= 0");
  return c;
}

pcl_gaml::ObjectModel loadMeshObject(const std::string& path, const std::string& unit, int id) {
  float scale = 1.f;
  if (unit == "m") scale = 1.f;
  else if (unit == "cm") scale = 0.01f;
  else if (unit == "mm") scale = 0.001f;
  else if (unit == "in") scale = 0.0254f;
  else throw UsageError("--unit must be m, cm, mm or in, got '" + unit + "'");
  pcl_gaml::ObjectModel object;
  object.id = id;
  object.name = std::filesystem::path(path).stem().string();
  object.mesh = pcl_gaml::synth::loadUserMesh(path, scale);
  object.updateFromMesh(true, 0);
  object.detectSymmetry();
  return object;
}

}  // namespace gaml_cli
