// gaml keypoints: the 9 canonical keypoints of a mesh, or of every model of a BOP dataset
// (written into models_info.json, other fields kept), so users' own objects get keypoint
// files in one command. With --models it also writes the symmetries detectSymmetries finds
// where the entry has none (BOP's own, which may count texture, are kept).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "commands.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/atomic_file.h"
#include "pcl_gaml/io/ply.h"
#include "pcl_gaml/keypoints.h"
#include "pcl_gaml/symmetry.h"

namespace gaml_cli {

namespace {
nlohmann::json toJson(const pcl_gaml::Keypoints& kp, float scale) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& k : kp) a.push_back({k.x() * scale, k.y() * scale, k.z() * scale});
  return a;
}

double rounded(double v, double unit) { return std::round(v / unit) * unit + 0.0; }

/// BOP's form of a symmetry found on a mesh in the file's units (mm): 4x4 row-major
/// matrices, axes and offsets; rotation entries to 1e-9, lengths to 1e-5.
void writeSymmetries(const pcl_gaml::ObjectSymmetry& sym, nlohmann::json& entry) {
  entry.erase("symmetries_discrete");
  entry.erase("symmetries_continuous");
  if (!sym.discrete.empty()) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& t : sym.discrete) {
      nlohmann::json v = nlohmann::json::array();
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) v.push_back(rounded(t.matrix()(r, c), r < 3 && c == 3 ? 1e-5 : 1e-9));
      list.push_back(v);
    }
    entry["symmetries_discrete"] = list;
  }
  if (!sym.continuous.empty()) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& c : sym.continuous)
      list.push_back({{"axis", {rounded(c.axis.x(), 1e-9), rounded(c.axis.y(), 1e-9), rounded(c.axis.z(), 1e-9)}},
                      {"offset", {rounded(c.offset.x(), 1e-5), rounded(c.offset.y(), 1e-5), rounded(c.offset.z(), 1e-5)}}});
    entry["symmetries_continuous"] = list;
  }
}
}  // namespace

int runKeypoints(const std::vector<std::string>& argv) {
  Args args("keypoints",
            "Computes the 9 canonical keypoints (8 by farthest point sampling over area-weighted surface\n"
            "samples, then the bounding-box centre). --mesh prints them as JSON in the mesh's units;\n"
            "--models writes them into a BOP models folder's models_info.json (key \"keypoints\", mm).");
  args.option("mesh", "", "a PLY mesh")
      .option("models", "", "a BOP models/ folder (obj_XXXXXX.ply + models_info.json)")
      .option("seed", "0", "sampling seed (same seed, same keypoints)")
      .option("symmetries", "missing",
              "with --models: 'missing' writes the symmetries found on the mesh where the entry has\n"
              "none (geometry only), 'redetect' replaces them all, 'off' leaves them alone");
  if (!args.parse(argv)) return kExitOk;
  const unsigned seed = static_cast<unsigned>(args.integer("seed"));
  if (!args.str("mesh").empty()) {
    const auto mesh = pcl_gaml::io::readPly(args.str("mesh"));
    mesh.validate(args.str("mesh"));
    std::cout << nlohmann::json({{"keypoints", toJson(pcl_gaml::computeKeypoints(mesh, seed), 1.f)}}).dump(2) << "\n";
    return kExitOk;
  }
  if (args.str("models").empty()) throw UsageError("gaml keypoints: give --mesh or --models");
  const std::string symmetries = args.str("symmetries");
  if (symmetries != "missing" && symmetries != "redetect" && symmetries != "off")
    throw UsageError("gaml keypoints: --symmetries must be missing, redetect or off");
  namespace fs = std::filesystem;
  const fs::path dir(args.str("models"));
  const std::string info_path = (dir / "models_info.json").string();
  nlohmann::json info;
  try {
    info = nlohmann::json::parse(pcl_gaml::io::readFile(info_path));
  } catch (const nlohmann::json::exception& e) {
    throw pcl_gaml::FormatError(info_path, "json", e.what());
  }
  if (!info.is_object()) throw pcl_gaml::FormatError(info_path, "json", "expected an object keyed by obj_id");
  for (auto& [id, entry] : info.items()) {
    char name[32];
    std::snprintf(name, sizeof(name), "obj_%06d.ply", std::stoi(id));
    // BOP models are in mm; keypoints are computed and stored in the file's units.
    const auto mesh = pcl_gaml::io::readPly((dir / name).string());
    mesh.validate((dir / name).string());
    entry["keypoints"] = toJson(pcl_gaml::computeKeypoints(mesh, seed), 1.f);
    std::cout << "object " << id << ": keypoints from " << mesh.vertices.size() << " vertices";
    const bool has = entry.is_object() && (entry.contains("symmetries_discrete") || entry.contains("symmetries_continuous"));
    if (symmetries == "redetect" || (symmetries == "missing" && !has)) {
      const pcl_gaml::ObjectSymmetry sym = pcl_gaml::detectSymmetries(mesh, mesh.diameter());
      writeSymmetries(sym, entry);
      std::cout << ", symmetries: " << sym.describe();
    }
    std::cout << "\n";
  }
  pcl_gaml::io::writeFileAtomically(info_path, info.dump(2));
  std::cout << "wrote keypoints of " << info.size() << " models into " << info_path << "\n";
  return kExitOk;
}

}  // namespace gaml_cli
