#include "cli.h"

#include "pcl_gaml/error.h"
#include "pcl_gaml/parallel/communicator.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <thread>

#include <unistd.h>

namespace gaml_cli {

Args::Args(std::string command, std::string summary, std::string program)
    : command_(std::move(command)), summary_(std::move(summary)), program_(std::move(program)) {}

Args& Args::option(const std::string& name, const std::string& default_value, const std::string& help) {
  order_.push_back(name);
  specs_[name] = {default_value, help, false, false};
  return *this;
}
Args& Args::required(const std::string& name, const std::string& help) {
  order_.push_back(name);
  specs_[name] = {"", help, false, true};
  return *this;
}
Args& Args::flag(const std::string& name, const std::string& help) {
  order_.push_back(name);
  specs_[name] = {"", help, true, false};
  return *this;
}

const Args::Spec& Args::spec(const std::string& name) const {
  auto it = specs_.find(name);
  if (it == specs_.end()) throw std::logic_error(who() + ": undeclared option --" + name);
  return it->second;
}

bool Args::parse(const std::vector<std::string>& argv) {
  for (size_t i = 0; i < argv.size(); ++i) {
    std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::cout << help();
      return false;
    }
    if (a.rfind("--", 0) != 0) throw UsageError(who() + ": unexpected argument '" + a + "'");
    a = a.substr(2);
    std::string value;
    bool has_value = false;
    if (auto eq = a.find('='); eq != std::string::npos) {
      value = a.substr(eq + 1);
      a = a.substr(0, eq);
      has_value = true;
    }
    auto it = specs_.find(a);
    if (it == specs_.end()) throw UsageError(who() + ": unknown option --" + a + " (see --help)");
    if (it->second.is_flag) {
      if (has_value) throw UsageError(who() + ": --" + a + " takes no value");
      values_[a] = "1";
      continue;
    }
    if (!has_value) {
      if (i + 1 >= argv.size()) throw UsageError(who() + ": --" + a + " needs a value");
      value = argv[++i];
    }
    values_[a] = value;
  }
  for (const auto& [name, s] : specs_)
    if (s.is_required && !values_.count(name))
      throw UsageError(who() + ": --" + name + " is required (see --help)");
  return true;
}

std::string Args::str(const std::string& name) const {
  const Spec& s = spec(name);
  auto it = values_.find(name);
  return it != values_.end() ? it->second : s.default_value;
}
int Args::integer(const std::string& name) const {
  const std::string v = str(name);
  try {
    size_t used = 0;
    const int x = std::stoi(v, &used);
    if (used == v.size()) return x;
  } catch (const std::exception&) {
  }
  throw UsageError(who() + ": --" + name + " expects an integer, got '" + v + "'");
}
double Args::real(const std::string& name) const {
  const std::string v = str(name);
  try {
    size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size()) return x;
  } catch (const std::exception&) {
  }
  throw UsageError(who() + ": --" + name + " expects a number, got '" + v + "'");
}
bool Args::on(const std::string& name) const {
  spec(name);
  return values_.count(name) > 0;
}
std::vector<std::string> Args::list(const std::string& name) const {
  std::vector<std::string> out;
  std::stringstream ss(str(name));
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<int> Args::integers(const std::string& name) const {
  std::vector<int> out;
  for (const auto& item : list(name)) {
    size_t used = 0;
    int x = 0;
    try {
      x = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || item.empty())
      throw UsageError(who() + ": --" + name + " expects comma-separated integers, got '" + item + "'");
    out.push_back(x);
  }
  return out;
}

std::vector<double> Args::reals(const std::string& name) const {
  std::vector<double> out;
  for (const auto& item : list(name)) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x))
      throw UsageError(who() + ": --" + name + " expects comma-separated numbers, got '" + item + "'");
    out.push_back(x);
  }
  return out;
}

pcl_gaml::CameraIntrinsics cameraFromSpec(const std::string& spec, const std::string& flag) {
  if (spec == "crop") return pcl_gaml::CameraIntrinsics::mcmsDefault();
  if (spec == "linemod") return pcl_gaml::CameraIntrinsics::linemod();
  std::vector<double> v;
  std::string item;
  for (size_t i = 0; i <= spec.size(); ++i) {
    if (i < spec.size() && spec[i] != ',') {
      item += spec[i];
      continue;
    }
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x)) v.clear(), i = spec.size();
    else v.push_back(x);
    item.clear();
  }
  if (v.size() != 6 || !(v[0] > 0) || !(v[1] > 0) || v[4] < 1 || v[5] < 1 || v[4] != std::floor(v[4]) ||
      v[5] != std::floor(v[5]) || v[4] > 8192 || v[5] > 8192)
    throw UsageError("--" + flag + " must be crop, linemod or fx,fy,cx,cy,width,height (focal lengths > 0, a size of "
                     "1..8192 pixels), got '" + spec + "'");
  return pcl_gaml::CameraIntrinsics::fromFocal(v[0], v[1], v[2], v[3], static_cast<int>(v[4]), static_cast<int>(v[5]));
}

int threadsPerProcess(int requested) {
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  const int share = std::max(1, cores / std::max(1, pcl_gaml::parallel::localProcesses()));
  if (requested <= 0) return share;
  return pcl_gaml::parallel::launchedByMpi() ? std::min(requested, share) : requested;
}

namespace {

// The whole line in one write(2): under mpirun a rank's stderr is a pipe that the launcher
// forwards chunk by chunk, and the launcher's own MPI_Abort notice lands between two chunks
// of a line written piecewise (seen in CI: "rank 1 of 2<notice>: error: ...").
void writeLineToStderr(std::string line) {
  line += '\n';
  std::cerr.flush();
  const char* p = line.data();
  size_t left = line.size();
  while (left > 0) {
    const ssize_t n = ::write(STDERR_FILENO, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // stderr gone: nothing left to tell
    p += n;
    left -= static_cast<size_t>(n);
  }
}

}  // namespace

int runGuarded(const std::string& program, const std::function<int()>& body) {
  const pcl_gaml::parallel::Communicator& world = pcl_gaml::parallel::Communicator::world();
  // One of several processes: the message names the rank, and the whole job ends with the
  // code (MPI_Abort), so that no other rank waits for this one forever.
  const std::string who =
      world.distributed() ? program + ": rank " + std::to_string(world.rank()) + " of " + std::to_string(world.size()) : program;
  int code = kExitOk;
  std::string line;
  try {
    return body();
  } catch (const UsageError& e) {
    // Args' own messages already start with the program's name; a caller's may not.
    const std::string what = e.what();
    line = what.rfind(program, 0) == 0 ? who + what.substr(program.size()) : who + ": " + what;
    code = kExitUsage;
  } catch (const pcl_gaml::NotFound& e) {
    line = who + ": not found: " + e.what();
    code = kExitNotFound;
  } catch (const std::exception& e) {
    line = who + ": error: " + e.what();
    code = kExitError;
  }
  writeLineToStderr(line);
  if (world.distributed()) world.abort(code);
  return code;
}

std::string Args::help() const {
  std::ostringstream os;
  os << "usage: " << who() << " [options]\n\n" << summary_ << "\n\noptions:\n";
  for (const auto& name : order_) {
    const Spec& s = specs_.at(name);
    std::string left = "  --" + name + (s.is_flag ? "" : " VALUE");
    os << left << std::string(left.size() < 30 ? 30 - left.size() : 1, ' ') << s.help;
    if (s.is_required) os << " (required)";
    else if (!s.is_flag && !s.default_value.empty()) os << " [" << s.default_value << "]";
    os << "\n";
  }
  os << "  --help                      this text\n";
  return os.str();
}

}  // namespace gaml_cli
