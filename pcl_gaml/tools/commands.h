#pragma once
// One function per subcommand; each lives in its own cmd_<name>.cpp.
#include <string>
#include <vector>

namespace gaml_cli {
int runVersion(const std::vector<std::string>& args);
int runKeypoints(const std::vector<std::string>& args);
int runTrain(const std::vector<std::string>& args);
int runRegister(const std::vector<std::string>& args);
int runEstimate(const std::vector<std::string>& args);
int runEval(const std::vector<std::string>& args);
int runDemo(const std::vector<std::string>& args);
int runBench(const std::vector<std::string>& args);
int runTrack(const std::vector<std::string>& args);
int runSynth(const std::vector<std::string>& args);
int runCrops(const std::vector<std::string>& args);
}  // namespace gaml_cli
