// gaml under `mpirun -np 2` against the same commands alone, on small data: the files are
// those of one process (measured times apart), training follows the one-process loss curve
// and resumes with another number of processes, and a rank that fails or dies ends the job
// with a message naming it instead of leaving the other waiting.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <thread>
#include <algorithm>

namespace fs = std::filesystem;

namespace {
struct CmdRun {
  int code;
  std::string output;
};

CmdRun shell(const std::string& cmd) {
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}
std::string mpirun(int np) { return std::string(GAML_MPIRUN) + " -np " + std::to_string(np) + " "; }
CmdRun gaml(const std::string& args) { return shell(std::string(GAML_BINARY) + " " + args); }
CmdRun gamlMpi(int np, const std::string& args) { return shell(mpirun(np) + GAML_BINARY + " " + args); }

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
// A CSV without the given columns (0-based), e.g. the measured times.
std::string withoutColumns(const std::string& csv, std::vector<int> drop) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string cell;
    int c = 0;
    while (std::getline(ls, cell, ',')) {
      if (std::find(drop.begin(), drop.end(), c++) == drop.end()) out += cell + ",";
    }
    out += "\n";
  }
  return out;
}
// Every file under a folder, relative path -> bytes.
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) files[fs::relative(e.path(), root).string()] = read(e.path());
  return files;
}
std::vector<std::vector<double>> csvRows(const fs::path& p) {
  std::istringstream in(read(p));
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream ls(line);
    std::string cell;
    for (int c = 0; c < 5 && std::getline(ls, cell, ','); ++c) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

class MpiCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("gaml_mpi_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const CmdRun r = gaml("synth --preset pbr --categories mug,camera,chair --objects-per-category 2 --images-per-object 6 "
                       "--split test --seed 1 --threads 1 --out " + (dir_ / "data").string());
    ASSERT_EQ(r.code, 0) << r.output;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
  const std::string data = (dir_ / "data").string();
  const std::string train_args = "--data " + (dir_ / "data").string() +
                                 " --split test --objects 4 --images 6 --seeds 256 --threads 1 ";
};
fs::path MpiCli::dir_;
}  // namespace

TEST_F(MpiCli, SynthWritesTheFilesOfOneProcess) {
  const std::string args = "synth --preset pbr --categories mug,camera,chair --objects-per-category 2 "
                           "--images-per-object 6 --split test --seed 1 --out ";
  const CmdRun r = gamlMpi(2, args + (dir_ / "synth2").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("6 objects, 6 scenes written (36 images)"), std::string::npos) << r.output;
  const auto one = tree(data), two = tree(dir_ / "synth2");
  EXPECT_EQ(one.size(), two.size());
  for (const auto& [path, bytes] : one) EXPECT_TRUE(two.count(path) && two.at(path) == bytes) << path;
  // Re-run: every scene is complete, whichever rank wrote it.
  const CmdRun again = gamlMpi(2, args + (dir_ / "synth2").string());
  EXPECT_NE(again.output.find("0 scenes written (0 images), 6 already complete"), std::string::npos) << again.output;
}

TEST_F(MpiCli, EvalAndEstimateWriteTheResultsOfOneProcess) {
  const std::string eval = "eval --data " + data + " --context-views 4 --max-targets 2 --threads 1 --out ";
  const CmdRun one = gaml(eval + (dir_ / "eval1").string());
  ASSERT_EQ(one.code, 0) << one.output;
  const CmdRun two = gamlMpi(2, eval + (dir_ / "eval2").string());
  ASSERT_EQ(two.code, 0) << two.output;
  EXPECT_EQ(read(dir_ / "eval1/results.csv"), read(dir_ / "eval2/results.csv"));
  // frames.csv column 18 and results_bop.csv column 6 are measured times.
  EXPECT_EQ(withoutColumns(read(dir_ / "eval1/frames.csv"), {18}), withoutColumns(read(dir_ / "eval2/frames.csv"), {18}));
  EXPECT_EQ(withoutColumns(read(dir_ / "eval1/results_bop.csv"), {6}),
            withoutColumns(read(dir_ / "eval2/results_bop.csv"), {6}));
  EXPECT_NE(read(dir_ / "eval2/results_bop.csv").find("\n6,"), std::string::npos);  // both ranks' objects are in
  EXPECT_EQ(tree(dir_ / "eval1/overlays"), tree(dir_ / "eval2/overlays"));  // each written by its object's rank
  // The tables are the same; only the line of times differs.
  const std::string md1 = read(dir_ / "eval1/results.md"), md2 = read(dir_ / "eval2/results.md");
  EXPECT_EQ(md1.substr(0, md1.find("Per target frame")), md2.substr(0, md2.find("Per target frame")));

  const std::string emb = (dir_ / "o1.emb").string();
  ASSERT_EQ(gaml("register --data " + data + " --split test --object 1 --views 4 --out " + emb).code, 0);
  const std::string estimate = "estimate --embedding " + emb + " --data " + data + " --threads 1 --out ";
  ASSERT_EQ(gaml(estimate + (dir_ / "est1.csv").string()).code, 0);
  const CmdRun est2 = gamlMpi(2, estimate + (dir_ / "est2.csv").string());
  ASSERT_EQ(est2.code, 0) << est2.output;
  const std::string e1 = withoutColumns(read(dir_ / "est1.csv"), {6}), e2 = withoutColumns(read(dir_ / "est2.csv"), {6});
  EXPECT_EQ(e1, e2);
  EXPECT_GT(std::count(e1.begin(), e1.end(), '\n'), 2);
}

TEST_F(MpiCli, TrainingFollowsTheOneProcessCurveAndResumesWithAnyNumberOfRanks) {
  const std::string one = (dir_ / "t1/m.model").string(), two = (dir_ / "t2/m.model").string(),
                    mixed = (dir_ / "t3/m.model").string();
  ASSERT_EQ(gaml("train " + train_args + "--iterations 6 --checkpoint-every 3 --out " + one).code, 0);
  const CmdRun r2 = gamlMpi(2, "train " + train_args + "--iterations 6 --checkpoint-every 3 --out " + two);
  ASSERT_EQ(r2.code, 0) << r2.output;
  EXPECT_NE(r2.output.find("2 processes"), std::string::npos) << r2.output;
  // Half the run on two ranks, the rest on one.
  ASSERT_EQ(gamlMpi(2, "train " + train_args + "--iterations 3 --checkpoint-every 3 --out " + mixed).code, 0);
  const CmdRun resumed = gaml("train " + train_args + "--iterations 6 --checkpoint-every 3 --resume --out " + mixed);
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  const auto a = csvRows(one + ".csv"), b = csvRows(two + ".csv"), c = csvRows(mixed + ".csv");
  ASSERT_EQ(a.size(), 6u);
  ASSERT_EQ(b.size(), 6u);
  ASSERT_EQ(c.size(), 6u);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t k = 1; k < 5; ++k) {  // loss, segmentation, offset, L1: the same sums in another order
      EXPECT_NEAR(a[i][k], b[i][k], 1e-4 * std::abs(a[i][k]) + 1e-7) << "iteration " << i << " column " << k;
      EXPECT_NEAR(a[i][k], c[i][k], 1e-4 * std::abs(a[i][k]) + 1e-7) << "iteration " << i << " column " << k;
    }
  EXPECT_TRUE(fs::exists(two) && fs::exists(mixed));
}

TEST_F(MpiCli, ARankThatFailsEndsTheJobWithItsName) {
  // Object 2 is rank 1's (objects of equal cost alternate over the ranks): its images go bad.
  const fs::path bad = dir_ / "bad";
  fs::copy(data, bad, fs::copy_options::recursive);
  for (const auto& e : fs::directory_iterator(bad / "test/000002/rgb")) std::ofstream(e.path()) << "not an image";
  const CmdRun r = gamlMpi(2, "eval --data " + bad.string() + " --context-views 4 --max-targets 2 --threads 1 --out " +
                               (dir_ / "bad_eval").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("gaml eval: rank 1 of 2: error:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("000002/rgb"), std::string::npos) << r.output;  // the file named
  EXPECT_FALSE(fs::exists(dir_ / "bad_eval/results.csv"));  // nothing written half
}

TEST_F(MpiCli, ARankKilledMidTrainingEndsTheJobAndTheCheckpointStaysValid) {
  const std::string out = (dir_ / "killed/m.model").string();
  const std::string cmd = mpirun(2) + GAML_BINARY + " train " + train_args + "--iterations 400 --checkpoint-every 2 --out " +
                          out + " > " + (dir_ / "killed.log").string() + " 2>&1";
  const pid_t launcher = fork();
  ASSERT_GE(launcher, 0);
  if (launcher == 0) {
    setpgid(0, 0);
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for the first checkpoint, then SIGKILL the rank-1 process (found by its environment).
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  while (!fs::exists(out + ".ckpt") && elapsed() < 120) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(fs::exists(out + ".ckpt")) << read(dir_ / "killed.log");
  pid_t victim = 0;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = read(e.path() / "cmdline"), env = read(e.path() / "environ");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.rfind(GAML_BINARY, 0) == 0 && cmdline.find(out) != std::string::npos &&
        env.find(std::string("OMPI_COMM_WORLD_RANK=1") + '\0') != std::string::npos)
      victim = std::stoi(name);
  }
  ASSERT_GT(victim, 0) << "no rank-1 process found";
  kill(victim, SIGKILL);
  int status = 0;
  pid_t done = 0;
  while ((done = waitpid(launcher, &status, WNOHANG)) == 0 && elapsed() < 240)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  if (done == 0) {
    kill(-launcher, SIGKILL);
    waitpid(launcher, &status, 0);
    FAIL() << "the job hung after rank 1 died";
  }
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  const std::string log = read(dir_ / "killed.log");
  EXPECT_NE(log.find("rank 1"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));  // no model from a broken job
  // The last checkpoint is whole: a one-process run resumes from it.
  const CmdRun resumed = gaml("train " + train_args + "--iterations 6 --checkpoint-every 2 --resume --out " + out);
  EXPECT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resumed at iteration"), std::string::npos) << resumed.output;
  EXPECT_TRUE(fs::exists(out));
}
