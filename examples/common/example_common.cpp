#include "example_common.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "pcl_gaml/error.h"
#include "pcl_gaml/learn/runtime.h"

namespace gaml_examples {

Flags::Flags(std::string program, std::string usage) : program_(std::move(program)), usage_(std::move(usage)) {}

Flags& Flags::option(const std::string& name, const std::string& default_value, const std::string& help) {
  specs_.push_back({name, {default_value, help, false, false}});
  return *this;
}

Flags& Flags::flag(const std::string& name, const std::string& help) {
  specs_.push_back({name, {"", help, true, false}});
  return *this;
}

const Flags::Spec& Flags::spec(const std::string& name) const {
  for (const auto& [n, s] : specs_)
    if (n == name) return s;
  throw std::logic_error(program_ + ": undeclared flag --" + name);
}

bool Flags::parse(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::cout << help();
      return false;
    }
    if (a.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + a + "' (see --help)");
    a = a.substr(2);
    std::string value;
    const auto eq = a.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = a.substr(eq + 1);
      a = a.substr(0, eq);
    }
    auto it = std::find_if(specs_.begin(), specs_.end(), [&](const auto& s) { return s.first == a; });
    if (it == specs_.end()) throw UsageError("unknown flag --" + a + " (see --help)");
    Spec& s = it->second;
    if (s.is_flag) {
      if (inline_value) throw UsageError("--" + a + " takes no value");
    } else if (!inline_value) {
      if (i + 1 >= argc) throw UsageError("--" + a + " needs a value");
      value = argv[++i];
    }
    s.value = s.is_flag ? "1" : value;
    s.given = true;
  }
  return true;
}

std::string Flags::str(const std::string& name) const { return spec(name).value; }

int Flags::integer(const std::string& name) const {
  const std::string v = str(name);
  try {
    size_t used = 0;
    const int x = std::stoi(v, &used);
    if (used == v.size()) return x;
  } catch (const std::exception&) {
  }
  throw UsageError("--" + name + " expects an integer, got '" + v + "'");
}

bool Flags::on(const std::string& name) const { return spec(name).given; }

std::vector<int> Flags::integers(const std::string& name) const {
  std::vector<int> out;
  std::stringstream ss(str(name));
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    try {
      size_t used = 0;
      out.push_back(std::stoi(item, &used));
      if (used == item.size()) continue;
    } catch (const std::exception&) {
    }
    throw UsageError("--" + name + ": '" + item + "' is not an integer");
  }
  return out;
}

std::string Flags::help() const {
  std::ostringstream os;
  os << usage_ << "\n\noptions:\n";
  for (const auto& [name, s] : specs_) {
    const std::string left = "  --" + name + (s.is_flag ? "" : " VALUE");
    os << left << std::string(left.size() < 28 ? 28 - left.size() : 1, ' ') << s.help;
    if (!s.is_flag && !s.value.empty()) os << " [" << s.value << "]";
    os << "\n";
  }
  os << "exit codes: 0 ok, 1 bad input or failure, 2 usage error, 3 object not found\n";
  return os.str();
}

int runMain(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const pcl_gaml::NotFound& e) {
    std::cerr << program << ": not found: " << e.what() << "\n";
    return kExitNotFound;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return kExitError;
  }
}

std::string defaultModelPath() { return GAML_EXAMPLES_DEFAULT_MODEL; }

std::shared_ptr<pcl_gaml::GamlPoseEstimation> makeEstimator(const std::string& model_path,
                                                            const pcl_gaml::GamlPoseEstimationConfig& config) {
  const std::string path = model_path.empty() ? defaultModelPath() : model_path;
  if (!std::filesystem::is_regular_file(path))
    throw pcl_gaml::IoError(path, "no such model file (train one with `gaml train`, or pass --model)");
  pcl_gaml::learn::configureRuntime(2);
  auto model = std::make_shared<pcl_gaml::learn::GamlModel>(pcl_gaml::learn::GamlModel::load(path));
  return std::make_shared<pcl_gaml::GamlPoseEstimation>(model, config);
}

void requireObject(const pcl_gaml::io::PoseDataset& dataset, int obj_id, const std::string& what) {
  const std::vector<int> ids = dataset.objectIds();
  if (std::find(ids.begin(), ids.end(), obj_id) != ids.end()) return;
  std::string have;
  for (int id : ids) have += (have.empty() ? "" : ",") + std::to_string(id);
  throw pcl_gaml::InvalidInput(what + ": no object " + std::to_string(obj_id) + " (objects: " +
                               (have.empty() ? "none" : have) + ")");
}

std::vector<pcl_gaml::AnnotatedView> contextViews(const pcl_gaml::io::PoseDataset& dataset, int obj_id, int count,
                                                  const std::set<pcl_gaml::io::ImageKey>& exclude,
                                                  std::vector<pcl_gaml::io::ImageKey>* keys) {
  if (count < 1) throw pcl_gaml::InvalidInput("context: need at least one view, got " + std::to_string(count));
  std::vector<pcl_gaml::io::ImageKey> candidates;
  for (const auto& k : dataset.imagesOf(obj_id))
    if (!exclude.count(k)) candidates.push_back(k);
  if (static_cast<int>(candidates.size()) < count)
    throw pcl_gaml::InvalidInput("context: object " + std::to_string(obj_id) + " has " +
                                 std::to_string(candidates.size()) + " usable images, " + std::to_string(count) +
                                 " views asked");
  std::vector<pcl_gaml::AnnotatedView> views;
  for (int i = 0; i < count; ++i) {
    const auto& key = candidates[static_cast<size_t>(i) * candidates.size() / static_cast<size_t>(count)];
    views.push_back(dataset.loadView(key, obj_id));
    if (keys) keys->push_back(key);
  }
  return views;
}

std::vector<Eigen::Vector3f> metricPoints(const pcl_gaml::TriangleMesh& mesh) {
  const size_t stride = std::max<size_t>(1, mesh.vertices.size() / 2000);
  std::vector<Eigen::Vector3f> pts;
  for (size_t i = 0; i < mesh.vertices.size(); i += stride) pts.push_back(mesh.vertices[i]);
  return pts;
}

}  // namespace gaml_examples
