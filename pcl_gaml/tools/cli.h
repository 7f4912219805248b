#pragma once
/// \file cli.h
/// The small argument parser and command table behind the `gaml` tool.
///
/// Exit codes, the same for every subcommand:
///   0  success
///   1  bad input or a runtime failure (message on stderr names the file and field)
///   2  usage error (unknown flag, missing value)
///   3  the object was not found (estimate on a single frame)
#include <functional>
#include <stdexcept>
#include <map>
#include <string>
#include <vector>

#include "pcl_gaml/camera.h"

namespace gaml_cli {

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitUsage = 2;
constexpr int kExitNotFound = 3;

/// Thrown for usage errors; main() turns it into exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Declarative flags: declare, then parse(), then read. `--name value` and `--name=value`.
class Args {
 public:
  /// `program` is what help and errors call it: "gaml" for subcommands, or an example's name
  /// with an empty `command`.
  Args(std::string command, std::string summary, std::string program = "gaml");
  Args& option(const std::string& name, const std::string& default_value, const std::string& help);
  Args& required(const std::string& name, const std::string& help);
  Args& flag(const std::string& name, const std::string& help);
  /// Returns false when --help was given (help already printed).
  bool parse(const std::vector<std::string>& argv);

  std::string str(const std::string& name) const;
  int integer(const std::string& name) const;
  double real(const std::string& name) const;
  bool on(const std::string& name) const;
  /// Comma-separated list; empty when the value is empty.
  std::vector<std::string> list(const std::string& name) const;
  /// Comma-separated integers ("13,14,15"); UsageError on anything else.
  std::vector<int> integers(const std::string& name) const;
  /// Comma-separated finite numbers ("0.1,-2"); UsageError on anything else.
  std::vector<double> reals(const std::string& name) const;
  std::string help() const;

 private:
  struct Spec {
    std::string default_value, help;
    bool is_flag = false, is_required = false;
  };
  std::string command_, summary_, program_;
  std::string who() const { return command_.empty() ? program_ : program_ + " " + command_; }
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::map<std::string, std::string> values_;
  const Spec& spec(const std::string& name) const;
};

struct Command {
  std::string name;
  std::string summary;
  std::function<int(const std::vector<std::string>&)> run;
  /// Under mpirun -np N the command splits its work over the ranks; the others run on rank 0
  /// alone while the rest exit at once.
  bool splits_over_ranks = false;
};

/// Threads for this process: `requested`, but at most this machine's cores divided among the
/// job's processes on it when started by mpirun (2 ranks on 2 cores: 1 thread each, so that
/// no rank's OpenMP team waits for a core another rank holds). 0 = that share.
int threadsPerProcess(int requested);

/// Runs `body` and maps the project's exceptions to the exit codes above, printing the
/// message prefixed by `program` on stderr. Used by gaml's main() and the examples.
int runGuarded(const std::string& program, const std::function<int()>& body);

/// A camera by name, for `--camera` flags: "crop" (the training crops: 240x240, fx = fy = 375,
/// centred), "linemod" (LineMOD's Kinect: 640x480, fx 572.41, fy 573.57, cx 325.26, cy 242.05)
/// or "fx,fy,cx,cy,width,height". UsageError naming `flag` otherwise.
pcl_gaml::CameraIntrinsics cameraFromSpec(const std::string& spec, const std::string& flag);

/// Every subcommand, in the order `gaml --help` lists them.
const std::vector<Command>& commands();

}  // namespace gaml_cli
