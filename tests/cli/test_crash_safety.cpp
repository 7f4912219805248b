// Crash safety of gaml train, synth and eval: each is killed with SIGKILL at seeded random
// moments and run again (train with --resume). After every kill, each file there is complete:
// byte-identical to the uninterrupted run's, or a temporary nothing reads; the run that
// finishes leaves exactly the uninterrupted run's files (eval: apart from timing columns).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pcl_gaml/io/atomic_file.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::string tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("gaml_crash_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

/// When a run began writing (a file new to the folder watched appeared, often a temporary)
/// and when it ended, from its start.
struct Timing {
  double first_write_s = -1, total_s = 0;
};

/// A kill: `delay_s` after the start, or with `after_first_write` after the run began
/// writing (so that start-up time, which varies with the machine's load, does not move it
/// out of the writing).
struct Kill {
  double delay_s;
  bool after_first_write;
};

std::set<std::string> names(const std::string& dir) {
  std::set<std::string> out;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    out.insert(it->path().string());
  return out;
}

bool hasNewName(const std::string& dir, const std::set<std::string>& before) {
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (!before.count(it->path().string())) return true;
  return false;
}

/// Runs `gaml args` (output to `log`), watching the folder `watch`, and kills it with SIGKILL
/// as `kill` says (never without one). Returns its exit code, or -1 when it was killed.
int runGaml(const std::string& args, const std::string& log, const std::string& watch = "",
            const Kill* kill = nullptr, Timing* timing = nullptr) {
  const std::string cmd = "exec " + std::string(GAML_BINARY) + " " + args + " > " + log + " 2>&1";
  const std::set<std::string> before = watch.empty() ? std::set<std::string>{} : names(watch);
  const Clock::time_point start = Clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  auto since = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  double first_write = -1;
  int status = 0;
  for (;;) {
    if (first_write < 0 && !watch.empty() && hasNewName(watch, before)) first_write = since();
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      if (timing) *timing = {first_write, since()};
      return WIFEXITED(status) ? WEXITSTATUS(status) : -2;
    }
    if (kill && !kill->after_first_write && since() >= kill->delay_s) break;
    if (kill && kill->after_first_write && first_write >= 0 && since() >= first_write + kill->delay_s) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  // It may have exited on its own between the last look and the kill.
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Every regular file below `root`, by path relative to it.
std::map<std::string, std::string> files(const std::string& root) {
  std::map<std::string, std::string> out;
  if (!fs::exists(root)) return out;  // killed before it made its folder
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) out[fs::relative(e.path(), root).string()] = pcl_gaml::io::readFile(e.path().string());
  return out;
}

/// True when a part of `rel` is an atomic writer's temporary (a file or a staging folder).
bool isTemporary(const std::string& rel) {
  for (const auto& part : fs::path(rel))
    if (pcl_gaml::io::isAtomicTemporary(part.string())) return true;
  return false;
}

/// Seeded kills over a run like `ref`: one while it starts up (before its first write), the
/// other n - 1 in equal slices of the time it writes in, counted from its first write.
std::vector<Kill> kills(const Timing& ref, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double first = std::max(0.0, ref.first_write_s), span = ref.total_s - first;
  std::vector<Kill> k = {{first * u(rng), false}};
  for (int i = 0; i < n - 1; ++i) k.push_back({span * (i + u(rng)) / (n - 1), true});
  return k;
}

/// `text` with column `column` (0-based) of each CSV line after the header emptied.
std::string withoutColumn(const std::string& text, int column) {
  std::istringstream in(text);
  std::string line, out;
  bool header = true;
  while (std::getline(in, line)) {
    if (!header) {
      size_t begin = 0;
      for (int c = 0; c < column && begin != std::string::npos; ++c) begin = line.find(',', begin) + 1;
      if (begin != 0 && begin <= line.size()) {
        const size_t end = line.find(',', begin);
        line.erase(begin, end == std::string::npos ? std::string::npos : end - begin);
      }
    }
    header = false;
    out += line + "\n";
  }
  return out;
}

int columnOf(const std::string& csv, const std::string& name) {
  std::istringstream header(csv.substr(0, csv.find('\n')));
  std::string field;
  for (int i = 0; std::getline(header, field, ','); ++i)
    if (field == name) return i;
  return -1;
}

/// One line per kill on stdout (where it landed), for the record; nothing is asserted on it.
void report(const std::string& command, const Kill& k, int code, const std::map<std::string, std::string>& left) {
  int temporaries = 0;
  for (const auto& [rel, bytes] : left) temporaries += isTemporary(rel);
  std::printf("%s: kill %.2f s after its %s: %s, %zu files, %d temporaries\n", command.c_str(), k.delay_s,
              k.after_first_write ? "first write" : "start", code == -1 ? "killed" : "had finished", left.size(),
              temporaries);
}

}  // namespace

// gaml train with a checkpoint every iteration, killed 6 times and resumed: the model, the
// log and the curve are the uninterrupted run's, bit for bit, and so is the model trained on
// from the checkpoint; the log a kill leaves is always a prefix of the uninterrupted one.
TEST(CrashSafety, TrainKilledAndResumedGivesTheUninterruptedModel) {
  const std::string dir = tempDir("train");
  ASSERT_EQ(runGaml("synth --preset toy --categories mug,laptop --objects-per-category 2 --images-per-object 4 "
                    "--split train --seed 1 --threads 1 --out " + dir + "/data", dir + "/synth.log"), 0);
  const std::string train = "train --data " + dir + "/data --iterations 16 --objects 2 --images 3 --min-context 1 "
                            "--max-context 2 --seeds 64 --half-cycle 3 --threads 1 --checkpoint-every 1 --seed 2";
  fs::create_directories(dir + "/ref");
  Timing timing;
  ASSERT_EQ(runGaml(train + " --out " + dir + "/ref/m.gaml", dir + "/ref.log", dir + "/ref", nullptr, &timing), 0);
  const auto ref = files(dir + "/ref");
  ASSERT_EQ(ref.size(), 4u);  // m.gaml, .ckpt, .csv, .png
  const std::string ref_log = ref.at("m.gaml.csv");

  const std::string out = dir + "/run";
  fs::create_directories(out);
  int killed = 0;
  for (const Kill& k : kills(timing, 6, 16)) {
    const bool resume = fs::exists(out + "/m.gaml.ckpt");
    const int code = runGaml(train + " --out " + out + "/m.gaml" + (resume ? " --resume" : ""), dir + "/run.log", out, &k);
    ASSERT_TRUE(code == 0 || code == -1) << code << ": " << pcl_gaml::io::readFile(dir + "/run.log");
    killed += code == -1;
    const auto left = files(out);
    report("train", k, code, left);
    if (left.count("m.gaml.csv")) std::printf("  log rows: %d\n", static_cast<int>(std::count(left.at("m.gaml.csv").begin(), left.at("m.gaml.csv").end(), '\n')) - 1);
    for (const auto& [rel, bytes] : left) {
      if (isTemporary(rel)) continue;  // a write the kill cut short: never read
      if (rel == "m.gaml.csv") {
        EXPECT_EQ(ref_log.compare(0, bytes.size(), bytes), 0) << "after a kill " << k.delay_s << " s in: " << bytes;
      } else if (rel != "m.gaml.ckpt" && rel != "m.gaml.png") {  // those change as it goes
        EXPECT_TRUE(bytes == ref.at(rel)) << rel << " after a kill " << k.delay_s << " s in";
      }
    }
  }
  EXPECT_GT(killed, 0);
  ASSERT_EQ(runGaml(train + " --out " + out + "/m.gaml" + (fs::exists(out + "/m.gaml.ckpt") ? " --resume" : ""),
                    dir + "/run.log"), 0) << pcl_gaml::io::readFile(dir + "/run.log");
  const auto got = files(out);
  for (const auto& [rel, bytes] : got) EXPECT_FALSE(isTemporary(rel)) << rel << " was left behind";
  ASSERT_EQ(got.size(), ref.size());
  for (const auto& [rel, bytes] : ref) {
    if (rel != "m.gaml.ckpt") {
      EXPECT_TRUE(got.at(rel) == bytes) << rel << " differs from the uninterrupted run's";
    }
  }
  // LibTorch keys the optimizer's state by tensor address, so no two runs write the same
  // checkpoint bytes (two uninterrupted ones neither). Its state is compared by what it does:
  // both runs trained on from their checkpoints give the same model.
  for (const char* run : {"ref", "run"}) {
    const std::string more = train + " --iterations 18 --resume --out " + dir + "/" + run + "/m.gaml";
    ASSERT_EQ(runGaml(more, dir + "/more.log"), 0) << pcl_gaml::io::readFile(dir + "/more.log");
  }
  EXPECT_TRUE(pcl_gaml::io::readFile(out + "/m.gaml") == pcl_gaml::io::readFile(dir + "/ref/m.gaml"));
  EXPECT_EQ(pcl_gaml::io::readFile(out + "/m.gaml.csv"), pcl_gaml::io::readFile(dir + "/ref/m.gaml.csv"));
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);  // kept to look at otherwise
}

// gaml synth killed 6 times and run again: the dataset is the uninterrupted one, file for
// file; every file a kill leaves (but a temporary) is already the final one.
TEST(CrashSafety, SynthKilledAndRerunCompletesTheSameDataset) {
  const std::string dir = tempDir("synth");
  const std::string synth = "synth --preset toy --categories mug,laptop,camera --objects-per-category 2 "
                            "--images-per-object 3 --split test --seed 3 --threads 1 --out ";
  Timing timing;
  ASSERT_EQ(runGaml(synth + dir + "/ref", dir + "/ref.log", dir + "/ref", nullptr, &timing), 0);
  const auto ref = files(dir + "/ref");
  ASSERT_GT(ref.size(), 6u * 3 * 3);  // rgb, depth, masks of 18 images and more

  int killed = 0;
  for (const Kill& k : kills(timing, 6, 17)) {
    const int code = runGaml(synth + dir + "/run", dir + "/run.log", dir + "/run", &k);
    ASSERT_TRUE(code == 0 || code == -1) << code << ": " << pcl_gaml::io::readFile(dir + "/run.log");
    killed += code == -1;
    const auto left = files(dir + "/run");
    report("synth", k, code, left);
    for (const auto& [rel, bytes] : left) {
      if (isTemporary(rel)) continue;
      ASSERT_TRUE(ref.count(rel)) << rel;
      EXPECT_TRUE(bytes == ref.at(rel)) << rel << " after a kill " << k.delay_s << " s in";
    }
    // A re-run skips the scenes already complete and is soon done: one that finished starts
    // over, so that the next kill lands in a run's writing again.
    if (code == 0) fs::remove_all(dir + "/run");
  }
  EXPECT_GT(killed, 0);
  ASSERT_EQ(runGaml(synth + dir + "/run", dir + "/run.log"), 0);
  const auto got = files(dir + "/run");
  for (const auto& [rel, bytes] : got) EXPECT_FALSE(isTemporary(rel)) << rel << " was left behind";
  ASSERT_EQ(got.size(), ref.size());
  for (const auto& [rel, bytes] : ref) EXPECT_TRUE(got.at(rel) == bytes) << rel << " differs from the uninterrupted run's";
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);  // kept to look at otherwise
}

namespace {
/// An eval output file without what depends on the clock: the timing line of results.md,
/// the ms column of frames.csv, the time column of results_bop.csv.
std::string untimed(const std::string& rel, const std::string& bytes) {
  if (rel == "results.md") {
    std::istringstream in(bytes);
    std::string line, out;
    while (std::getline(in, line))
      if (line.rfind("Per target frame:", 0) != 0) out += line + "\n";
    return out;
  }
  if (rel == "frames.csv") return withoutColumn(bytes, columnOf(bytes, "ms"));
  if (rel == "results_bop.csv") return withoutColumn(bytes, columnOf(bytes, "time"));
  return bytes;
}
}  // namespace

// gaml eval killed 5 times and run again: a kill leaves no results or the complete ones of a
// run that finished; the last run's files are the uninterrupted run's but for timing.
TEST(CrashSafety, EvalKilledLeavesNoResultsOrCompleteOnes) {
  const std::string dir = tempDir("eval");
  ASSERT_EQ(runGaml("synth --preset pbr --categories mug --objects-per-category 1 --images-per-object 6 --split test "
                    "--seed 5 --threads 1 --out " + dir + "/data", dir + "/synth.log"), 0);
  const std::string eval = "eval --data " + dir + "/data --context-views 4 --threads 1 --out ";
  Timing timing;
  ASSERT_EQ(runGaml(eval + dir + "/ref", dir + "/ref.log", dir + "/ref", nullptr, &timing), 0)
      << pcl_gaml::io::readFile(dir + "/ref.log");
  const auto ref = files(dir + "/ref");
  for (const char* f : {"results.md", "results.csv", "frames.csv", "results_bop.csv", "results.png"})
    ASSERT_TRUE(ref.count(f)) << f;
  ASSERT_GE(columnOf(ref.at("frames.csv"), "ms"), 0);
  ASSERT_GE(columnOf(ref.at("results_bop.csv"), "time"), 0);

  auto sameAsReference = [&](const std::map<std::string, std::string>& got, const std::string& when) {
    ASSERT_EQ(got.size(), ref.size()) << when;
    for (const auto& [rel, bytes] : ref) {
      ASSERT_TRUE(got.count(rel)) << rel << " " << when;
      EXPECT_EQ(untimed(rel, got.at(rel)), untimed(rel, bytes)) << rel << " " << when;
    }
  };
  int killed = 0;
  for (const Kill& k : kills(timing, 5, 18)) {
    const int code = runGaml(eval + dir + "/run", dir + "/run.log", dir + "/run", &k);
    ASSERT_TRUE(code == 0 || code == -1) << code << ": " << pcl_gaml::io::readFile(dir + "/run.log");
    killed += code == -1;
    const auto all = files(dir + "/run");
    report("eval", k, code, all);
    std::map<std::string, std::string> left;
    for (const auto& [rel, bytes] : all)
      if (!isTemporary(rel)) left[rel] = bytes;
    if (!left.empty()) sameAsReference(left, "after a kill " + std::to_string(k.delay_s) + " s in");
  }
  EXPECT_GT(killed, 0);
  ASSERT_EQ(runGaml(eval + dir + "/run", dir + "/run.log"), 0);
  const auto got = files(dir + "/run");
  for (const auto& [rel, bytes] : got) EXPECT_FALSE(isTemporary(rel)) << rel << " was left behind";
  sameAsReference(got, "after the last run");
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);  // kept to look at otherwise
}
