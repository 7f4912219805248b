#include "pcl_gaml/synth/user_meshes.h"

#include <pcl/PolygonMesh.h>
#include <pcl/conversions.h>
#include <pcl/io/vtk_lib_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <filesystem>

#include "generators.h"
#include "pcl_gaml/error.h"

namespace pcl_gaml::synth {

TriangleMesh loadUserMesh(const std::string& path, float scale) {
  if (!std::filesystem::is_regular_file(path)) throw IoError(path, "no such mesh file");
  pcl::PolygonMesh poly;
  if (pcl::io::loadPolygonFile(path, poly) == 0 || poly.polygons.empty())
    throw IoError(path, "PCL could not read any polygon from it");
  TriangleMesh mesh;
  const bool has_rgb = std::any_of(poly.cloud.fields.begin(), poly.cloud.fields.end(),
                                   [](const pcl::PCLPointField& f) { return f.name == "rgb" || f.name == "rgba"; });
  if (has_rgb) {
    pcl::PointCloud<pcl::PointXYZRGB> cloud;
    pcl::fromPCLPointCloud2(poly.cloud, cloud);
    for (const auto& p : cloud) {
      mesh.vertices.emplace_back(p.x * scale, p.y * scale, p.z * scale);
      mesh.colors.emplace_back(p.r / 255.f, p.g / 255.f, p.b / 255.f);
    }
  } else {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    pcl::fromPCLPointCloud2(poly.cloud, cloud);
    for (const auto& p : cloud) mesh.vertices.emplace_back(p.x * scale, p.y * scale, p.z * scale);
  }
  const int n = static_cast<int>(mesh.vertices.size());
  for (size_t i = 0; i < poly.polygons.size(); ++i) {
    const auto& idx = poly.polygons[i].vertices;
    for (size_t k = 0; k + 2 < idx.size(); ++k) {
      const Eigen::Vector3i f(static_cast<int>(idx[0]), static_cast<int>(idx[k + 1]), static_cast<int>(idx[k + 2]));
      if ((f.array() < 0).any() || (f.array() >= n).any())
        throw FormatError(path, "polygons/" + std::to_string(i), "vertex index out of range");
      mesh.faces.push_back(f);
    }
  }
  if (mesh.faces.empty()) throw FormatError(path, "polygons", "no triangles");
  mesh.computeVertexNormals();
  mesh.validate(path);
  return mesh;
}

std::vector<SynthObject> loadUserCategory(const std::string& dir, float scale, int first_id, std::uint64_t seed) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw IoError(dir, "mesh folder does not exist");
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (entry.is_regular_file() && (ext == ".ply" || ext == ".obj" || ext == ".stl")) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw IoError(dir, "no .ply/.obj/.stl meshes in the folder");
  std::string category = fs::path(dir).lexically_normal().filename().string();
  if (category.empty()) category = fs::path(dir).lexically_normal().parent_path().filename().string();
  std::vector<SynthObject> out;
  for (size_t i = 0; i < files.size(); ++i) {
    TexturedMesh tm;
    tm.mesh = loadUserMesh(files[i], scale);
    Rng rng(hashSeed({seed, i}));
    Material m = detail::randomMaterial(rng);
    if (!tm.mesh.colors.empty()) m.pattern = Pattern::Vertex;
    tm.materials.push_back(m);
    tm.face_material.assign(tm.mesh.faces.size(), 0);
    tm.centerAndScale(1.f);
    const int id = first_id + static_cast<int>(i);
    out.push_back(makeSynthObject(std::move(tm), id, fs::path(files[i]).stem().string(), category));
  }
  return out;
}

}  // namespace pcl_gaml::synth
