// The gaml tool as a user runs it: exit codes, messages naming the file, keypoint files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "pcl_gaml/eval/bop_results.h"
#include "pcl_gaml/io/atomic_file.h"
#include "pcl_gaml/io/bop.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/io/image.h"
#include "pcl_gaml/io/ply.h"
#include "pcl_gaml/keypoints.h"

namespace fs = std::filesystem;

namespace {
struct CliRun {
  int code;
  std::string output;  // stdout and stderr
};

/// Runs a shell command line, stdout and stderr together.
CliRun shell(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

CliRun gaml(const std::string& args) { return shell(std::string(GAML_BINARY) + " " + args); }

std::string tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("gaml_cli_" + std::to_string(::getpid()) + "_" + name);
  fs::create_directories(p);
  return p.string();
}
}  // namespace

// LibTorch's OpenMP team waits passively, after a short spin, unless the environment says
// otherwise: what libgomp itself took, as it prints it (GOMP_SPINCOUNT is 0 for PASSIVE
// alone; 300000 when nothing is set).
TEST(Cli, OpenMpWaitsPassivelyUnlessTheEnvironmentSaysOtherwise) {
  const std::string bin = GAML_BINARY;
  const CliRun unset = shell("env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT OMP_DISPLAY_ENV=verbose " + bin + " version");
  ASSERT_EQ(unset.code, 0) << unset.output;
  EXPECT_NE(unset.output.find("OMP_WAIT_POLICY = 'PASSIVE'"), std::string::npos) << unset.output;
  EXPECT_NE(unset.output.find("GOMP_SPINCOUNT = '10000'"), std::string::npos) << unset.output;
  const CliRun passive = shell("env -u GOMP_SPINCOUNT OMP_WAIT_POLICY=PASSIVE OMP_DISPLAY_ENV=verbose " + bin + " version");
  ASSERT_EQ(passive.code, 0) << passive.output;
  EXPECT_NE(passive.output.find("GOMP_SPINCOUNT = '0'"), std::string::npos) << passive.output;
  const CliRun active = shell("env OMP_WAIT_POLICY=ACTIVE OMP_DISPLAY_ENV=verbose " + bin + " version");
  ASSERT_EQ(active.code, 0) << active.output;
  EXPECT_NE(active.output.find("OMP_WAIT_POLICY = 'ACTIVE'"), std::string::npos) << active.output;
  EXPECT_EQ(active.output.find("GOMP_SPINCOUNT = '0'"), std::string::npos) << active.output;
}

TEST(Cli, HelpAndUsageErrors) {
  EXPECT_EQ(gaml("--help").code, 0);
  EXPECT_EQ(gaml("").code, 2);
  // A usage error exits 2 and says what was wrong.
  auto usageError = [](const std::string& args, const std::string& message) {
    const CliRun run = gaml(args);
    EXPECT_EQ(run.code, 2) << args;
    EXPECT_NE(run.output.find(message), std::string::npos) << run.output;
  };
  usageError("frobnicate", "unknown command 'frobnicate'");
  usageError("eval --data x --out y --bogus 1", "unknown option --bogus");
  usageError("eval --out y", "--data is required");
  usageError("eval --data x --out y --coarse-retry sometimes",
             "--coarse-retry: coarse retry must be off, whole-frame or resample, got 'sometimes'");
  usageError("eval --data x --out y --absent-colour-below 1.5", "--absent-colour-below must be in [0, 1]");
  usageError("bench --defer-search-below -0.1", "--defer-search-below must be in [0, 1]");
  usageError("bench --load --load-competitor threads", "--load-competitor must be fresh or fork");
  usageError("register --mesh x.ply --out y.emb --context-seeds 8", "--context-seeds 0 or at least 16");
  usageError("eval --data x --out y --region-snap second", "--region-snap must be on, first or off, got 'second'");
  usageError("eval --data x --out y --refocus twice", "--refocus: refocus must be off, better or always, got 'twice'");
  usageError("eval --data x --out y --refocus-margin -1", "--refocus-margin must be >= 0");
  usageError("eval --data x --out y --refocus-below often", "--refocus-below expects a number");
  usageError("eval --data x --out y --refocus-below nan", "--refocus-below must be a number or inf");
  usageError("eval --data x --out y --vote-starts -2", "--vote-starts must be >= 0");
  usageError("eval --data x --out y --decoded-points -1", "--decoded-points must be >= 0");
  usageError("eval --data x --out y --icp-early-points -1", "--icp-early-points must be >= 0 (0: all)");
  usageError("eval --data x --out y --heap-reserve -1", "--heap-reserve must be between 0 and 1048576 MB, got -1");
  usageError("eval --data x --out y --mesh-switch-margin inf", "--mesh-switch-margin must be a finite number");
  usageError("eval --data x --out y --with-views 2", "--with-views needs --context-from-mesh");
  usageError("eval --data x --out y --context-views 4 --context-from-mesh --with-views 5",
             "--with-views must be between 0 and --context-views (4)");
  usageError("eval --data x --out y --region-support-weight -0.5", "--region-support-weight must be >= 0");
  usageError("eval --data x --out y --surface-stride 0", "--surface-stride must be at least 1");
  usageError("eval --data x --out y --search-threads -1", "--search-threads must be >= 0");
  usageError("eval --data x --out y --network-threads -1", "--network-threads must be >= 0");
  usageError("eval --data x --out y --network-math fp16",
             "--network-math: network math must be float32, onednn, mixed or bfloat16, got 'fp16'");
  usageError("crops --data x --out y --size 4", "--size must be at least 8");
  usageError("synth --out y --mesh-textures uv", "--mesh-textures must be mapped or mean, got 'uv'");
  for (const char* cmd : {"synth", "train", "register", "estimate", "eval", "demo", "bench", "keypoints", "track", "crops"})
    EXPECT_EQ(gaml(std::string(cmd) + " --help").code, 0) << cmd;
}

TEST(Cli, BadFilesExitOneAndNameTheFile) {
  const std::string dir = tempDir("bad");
  const CliRun no_model = gaml("eval --data " + dir + " --out " + dir + "/o --model " + dir + "/none.model");
  EXPECT_EQ(no_model.code, 1);
  EXPECT_NE(no_model.output.find(dir + "/none.model"), std::string::npos) << no_model.output;
  std::FILE* f = std::fopen((dir + "/corrupt.model").c_str(), "w");
  std::fputs("PCLGAML\ngarbage", f);
  std::fclose(f);
  const CliRun corrupt = gaml("eval --data " + dir + " --out " + dir + "/o --model " + dir + "/corrupt.model");
  EXPECT_EQ(corrupt.code, 1);
  EXPECT_NE(corrupt.output.find("corrupt.model"), std::string::npos) << corrupt.output;
  const CliRun mesh = gaml("keypoints --mesh " + dir + "/missing.ply");
  EXPECT_EQ(mesh.code, 1);
  EXPECT_NE(mesh.output.find("missing.ply: file not found"), std::string::npos) << mesh.output;
}

TEST(Cli, KeypointsAreWrittenIntoModelsInfoAndReloaded) {
  const std::string dir = tempDir("kp");
  ASSERT_EQ(gaml("synth --preset toy --categories mug,laptop --objects-per-category 1 --images-per-object 1 --out " +
                 dir + " --split test --seed 4").code, 0);
  const CliRun r = gaml("keypoints --models " + dir + "/models --seed 3");
  ASSERT_EQ(r.code, 0) << r.output;
  const pcl_gaml::io::BopDataset data(dir, "test");
  for (int id : data.objectIds()) {
    const pcl_gaml::ObjectModel m = data.loadModel(id);  // metres, keypoints from the file
    char name[64];
    std::snprintf(name, sizeof(name), "/models/obj_%06d.ply", id);
    pcl_gaml::TriangleMesh mesh = pcl_gaml::io::readPly(dir + name);
    mesh.scale(0.001f);
    const pcl_gaml::Keypoints expected = pcl_gaml::computeKeypoints(mesh, 3);
    for (int k = 0; k < pcl_gaml::kNumKeypoints; ++k)
      EXPECT_LT((m.keypoints[k] - expected[k]).norm(), 1e-4f) << "object " << id << " keypoint " << k;
  }
}

TEST(Cli, KeypointsWriteDetectedSymmetriesWhereTheEntryHasNone) {
  const std::string dir = tempDir("sym");
  fs::create_directories(dir + "/models");
  pcl_gaml::TriangleMesh box;  // 100 x 60 x 40 mm, centred at (0, 0, 20): 3 half turns
  for (int i = 0; i < 8; ++i)
    box.vertices.emplace_back(i & 1 ? 50.f : -50.f, i & 2 ? 30.f : -30.f, i & 4 ? 40.f : 0.f);
  const int faces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                            {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (const auto& f : faces) box.faces.emplace_back(f[0], f[1], f[2]);
  pcl_gaml::io::writePly(dir + "/models/obj_000001.ply", box);
  pcl_gaml::io::writePly(dir + "/models/obj_000002.ply", box);
  const std::string own = R"([[-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]])";
  std::FILE* f = std::fopen((dir + "/models/models_info.json").c_str(), "w");
  std::fputs(("{\"1\": {\"diameter\": 123.3}, \"2\": {\"diameter\": 123.3, \"symmetries_discrete\": " + own + "}}").c_str(), f);
  std::fclose(f);
  const CliRun r = gaml("keypoints --models " + dir + "/models");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("object 1: keypoints from 8 vertices, symmetries: 3 discrete"), std::string::npos) << r.output;
  auto read = [&] {
    std::FILE* in = std::fopen((dir + "/models/models_info.json").c_str(), "r");
    std::string text;
    char buf[4096];
    while (size_t n = std::fread(buf, 1, sizeof(buf), in)) text.append(buf, n);
    std::fclose(in);
    return nlohmann::json::parse(text);
  };
  nlohmann::json info = read();
  ASSERT_EQ(info["1"]["symmetries_discrete"].size(), 3u);
  int lifted = 0;  // the half turns about x and y through (0, 0, 20 mm) move z by 40 mm
  for (const auto& t : info["1"]["symmetries_discrete"]) lifted += std::abs(t[11].get<double>() - 40.0) < 1e-4;
  EXPECT_EQ(lifted, 2);
  EXPECT_EQ(info["2"]["symmetries_discrete"], nlohmann::json::parse(own));  // the file's own are kept
  ASSERT_EQ(gaml("keypoints --models " + dir + "/models --symmetries redetect").code, 0);
  EXPECT_EQ(read()["2"]["symmetries_discrete"].size(), 3u);
  EXPECT_EQ(gaml("keypoints --models " + dir + "/models --symmetries sometimes").code, 2);
}

// register then estimate over a split, as a user batch-processes a folder: the shipped model,
// a BOP results CSV with a row per image the object was found in, and its scene's rows
// carry the object's id. (This path once crashed on a dangling iterator.)
TEST(Cli, RegisterThenEstimateOverASplitWritesBopResults) {
  const std::string dir = tempDir("est");
  ASSERT_EQ(gaml("synth --preset pbr --categories mug --objects-per-category 1 --images-per-object 6 --out " + dir +
                 " --split test --seed 5").code, 0);
  const CliRun reg = gaml("register --data " + dir + " --split test --object 1 --views 4 --threads 1 --out " + dir +
                          "/mug.emb");
  ASSERT_EQ(reg.code, 0) << reg.output;
  const CliRun est = gaml("estimate --embedding " + dir + "/mug.emb --data " + dir + " --split test --threads 1 --out " +
                          dir + "/results.csv");
  ASSERT_EQ(est.code, 0) << est.output;
  EXPECT_NE(est.output.find("of 6 images"), std::string::npos) << est.output;
  std::FILE* f = std::fopen((dir + "/results.csv").c_str(), "r");
  ASSERT_NE(f, nullptr);
  char line[4096];
  int rows = 0;
  ASSERT_NE(std::fgets(line, sizeof(line), f), nullptr);
  EXPECT_EQ(std::string(line).rfind("scene_id,im_id,obj_id", 0), 0u) << line;
  while (std::fgets(line, sizeof(line), f)) {
    ++rows;
    int scene = 0, im = 0, obj = 0;
    ASSERT_EQ(std::sscanf(line, "%d,%d,%d", &scene, &im, &obj), 3) << line;
    EXPECT_EQ(obj, 1);
  }
  std::fclose(f);
  EXPECT_GT(rows, 0);
  // The same object twice, or an embedding of another model: refused naming the file and field.
  const std::string emb = dir + "/mug.emb";
  const CliRun twice = gaml("estimate --embedding " + emb + "," + emb + " --data " + dir + " --threads 1 --out " + dir +
                            "/twice.csv");
  EXPECT_EQ(twice.code, 1) << twice.output;
  EXPECT_NE(twice.output.find(emb + ": field 'object_id'"), std::string::npos) << twice.output;
  const CliRun other = gaml("estimate --embedding " + emb + " --data " + dir + " --threads 1 --out " + dir +
                            "/other.csv --model " + std::string(GAML_SOURCE_DIR) + "/share/models/gaml_pbr_mlp.model");
  EXPECT_EQ(other.code, 1) << other.output;
  EXPECT_NE(other.output.find(emb + ": field 'model_id'"), std::string::npos) << other.output;
  EXPECT_FALSE(fs::exists(dir + "/twice.csv") || fs::exists(dir + "/other.csv"));
}

// One VGA frame from the command line: a region or mask that does not fit the frame, or
// intrinsics of another resolution, are refused naming the flag; a good region runs.
TEST(Cli, SingleCameraFrameChecksItsRegionMaskAndIntrinsics) {
  const std::string dir = tempDir("vga");
  ASSERT_EQ(gaml("synth --preset pbr --camera linemod --categories mug --objects-per-category 1 --images-per-object 5 "
                 "--out " + dir + " --split test --seed 5 --threads 1").code, 0);
  const CliRun reg = gaml("register --data " + dir + " --split test --object 1 --views 4 --threads 1 --out " + dir +
                          "/mug.emb");
  ASSERT_EQ(reg.code, 0) << reg.output;
  const std::string frame = " --embedding " + dir + "/mug.emb --rgb " + dir + "/test/000001/rgb/000004.png --depth " + dir +
                            "/test/000001/depth/000004.png --depth-scale 1 --threads 1";
  const std::string k = " --K 572.4114,573.57043,325.2611,242.04899";
  const CliRun outside = gaml("estimate" + frame + k + " --roi 600,400,100,100");
  EXPECT_EQ(outside.code, 1) << outside.output;
  EXPECT_NE(outside.output.find("not inside the 640x480"), std::string::npos) << outside.output;
  const CliRun empty = gaml("estimate" + frame + k + " --roi 10,10,0,5");
  EXPECT_EQ(empty.code, 2) << empty.output;
  const CliRun small = gaml("estimate" + frame + " --K 286,286,160,120");
  EXPECT_EQ(small.code, 1) << small.output;  // the principal point of a 320x240 calibration
  EXPECT_NE(small.output.find("--K"), std::string::npos) << small.output;
  pcl_gaml::io::writeImage(dir + "/small_mask.png", cv::Mat(240, 320, CV_8UC1, cv::Scalar(255)));
  const CliRun mask = gaml("estimate" + frame + k + " --mask " + dir + "/small_mask.png");
  EXPECT_EQ(mask.code, 1) << mask.output;
  EXPECT_NE(mask.output.find("small_mask.png: the mask is 320x240 but the frame is 640x480"), std::string::npos)
      << mask.output;
  const cv::Mat visible = pcl_gaml::io::readMask(dir + "/test/000001/mask_visib/000004_000000.png");
  const cv::Rect box = cv::boundingRect(visible);
  const CliRun roi = gaml("estimate" + frame + k + " --roi " + std::to_string(box.x) + "," + std::to_string(box.y) + "," +
                          std::to_string(box.width) + "," + std::to_string(box.height));
  EXPECT_TRUE(roi.code == 0 || roi.code == 3) << roi.output;  // found, or "not found": both answers
}

// gaml eval with --score-truth: frames.csv has the ground truth's score on every found
// target's row, and results.md sorts the failures by it.
TEST(Cli, EvalScoresTheTruthWhenAsked) {
  const std::string dir = tempDir("truth");
  ASSERT_EQ(gaml("synth --preset pbr --categories mug --objects-per-category 1 --images-per-object 6 --out " + dir +
                 " --split test --seed 5").code, 0);
  const CliRun run = gaml("eval --data " + dir + " --out " + dir + "/eval --context-views 4 --threads 1 --score-truth");
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("Failures (found, ADD >= 0.1 d)"), std::string::npos) << run.output;
  std::FILE* f = std::fopen((dir + "/eval/frames.csv").c_str(), "r");
  ASSERT_NE(f, nullptr);
  char line[4096];
  ASSERT_NE(std::fgets(line, sizeof(line), f), nullptr);
  const std::string header(line);
  EXPECT_NE(header.find(",gt_score,"), std::string::npos) << header;
  EXPECT_NE(header.find(",gt_keypoint_error,gt_icp_add_d,zoomed,zoom,regions_found,regions_tried,region_on_object,"
                        "chosen_region_on_object,mssd_d,gt_instances,found_instances,correct_instances,located_instances,refocused,"
                        "first_model_fallback,confidence,object_seeds,object_probability,colour_match,"
                        "visible_support,surface_share,surface_taken,seeds_share,segmented_seeds,presence,deferred,reason\n"),
            std::string::npos) << header;  // appended last
  int rows = 0, scored = 0;
  while (std::fgets(line, sizeof(line), f)) {
    ++rows;
    const std::string row(line);
    EXPECT_EQ(std::count(row.begin(), row.end(), ','), std::count(header.begin(), header.end(), ',')) << row;
    int scene = 0, im = 0, obj = 0, found = 0;
    ASSERT_EQ(std::sscanf(line, "%d,%d,%d,%d", &scene, &im, &obj, &found), 4) << line;
    // A found row ends in seven numbers, an unfound one in seven empty fields.
    const bool has_score = row.find(",,,,,,,") == std::string::npos;
    EXPECT_EQ(has_score, found == 1) << row;
    scored += has_score;
  }
  std::fclose(f);
  EXPECT_EQ(rows, 2);
  EXPECT_GT(scored, 0);
  std::FILE* md = std::fopen((dir + "/eval/results.md").c_str(), "r");
  ASSERT_NE(md, nullptr);
  std::string text;
  while (std::fgets(line, sizeof(line), md)) text += line;
  std::fclose(md);
  EXPECT_NE(text.find("| ADD-0.1d % | ADD-S-0.1d % | ADD(-S)-0.1d % | AUC ADD % | AUC ADD-S % | MSSD-0.1d % |"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("n/a"), std::string::npos) << text;  // every found target has its MSSD
  EXPECT_NE(text.find("; network math onednn)"), std::string::npos) << text;  // the default, said
}

// gaml eval --absent-targets: each object is also estimated in images that do not show it;
// absent.csv has a row per such image, none of which holds the object, and results.md counts
// the poses reported there (false positives).
TEST(Cli, EvalEstimatesObjectsInImagesWithoutThem) {
  const std::string dir = tempDir("absent");
  ASSERT_EQ(gaml("synth --preset pbr --categories mug,laptop --objects-per-category 1 --images-per-object 6 --out " +
                 dir + " --split test --seed 5").code, 0);
  const CliRun bad = gaml("eval --data " + dir + " --out " + dir + "/bad --context-views 4 --absent-targets 2 --gt-seg");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--absent-targets"), std::string::npos) << bad.output;
  const CliRun run = gaml("eval --data " + dir + " --out " + dir + "/eval --context-views 4 --threads 1 --absent-targets 2");
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("Absent objects: each object in up to 2 images without it, 4 estimates"), std::string::npos)
      << run.output;
  const auto data = pcl_gaml::io::openDataset(dir, "test");
  std::FILE* f = std::fopen((dir + "/eval/absent.csv").c_str(), "r");
  ASSERT_NE(f, nullptr);
  char line[4096];
  ASSERT_NE(std::fgets(line, sizeof(line), f), nullptr);
  EXPECT_NE(std::string(line).find(",confidence,object_seeds,object_probability,colour_match,visible_support,"
                                   "surface_share,surface_taken,seeds_share,segmented_seeds,presence,deferred,reason"),
            std::string::npos);
  std::set<std::pair<int, int>> rows;
  while (std::fgets(line, sizeof(line), f)) {
    int scene = 0, im = 0, obj = 0, found = 0;
    ASSERT_EQ(std::sscanf(line, "%d,%d,%d,%d", &scene, &im, &obj, &found), 4) << line;
    rows.insert({obj, scene * 1000 + im});
    for (const pcl_gaml::io::GtInstance& g : data->groundTruth({scene, im}))
      EXPECT_NE(g.obj_id, obj) << "object " << obj << " is in image " << scene << "/" << im;
  }
  std::fclose(f);
  EXPECT_EQ(rows.size(), 4u);  // two distinct images for each of the two objects

  // --joint: the same images, each estimated for its own object too, in one call with the
  // absent one. joint.csv: a row per absent row, in its order, of an object that is in the
  // image, scored against its truth; with --taken-surface-share 0.3 the absent objects' poses
  // on its surface are taken, and only those.
  const CliRun lone = gaml("eval --data " + dir + " --out " + dir + "/lone --context-views 4 --joint");
  EXPECT_EQ(lone.code, 2) << lone.output;
  EXPECT_NE(lone.output.find("--joint needs --absent-targets"), std::string::npos) << lone.output;
  const CliRun joint = gaml("eval --data " + dir + " --out " + dir + "/joint --context-views 4 --threads 1 "
                            "--absent-targets 2 --joint --taken-surface-share 0.3 --taken-seeds-share 0");
  ASSERT_EQ(joint.code, 0) << joint.output;
  EXPECT_NE(joint.output.find("Jointly with the image's own object (one call, --taken-surface-share 0.30)"),
            std::string::npos)
      << joint.output;
  auto table = [](const std::string& path) {
    std::vector<std::map<std::string, std::string>> out;
    std::ifstream in(path);
    std::string header, row;
    std::getline(in, header);
    std::vector<std::string> names;
    for (std::stringstream h(header); std::getline(h, row, ',');) names.push_back(row);
    while (std::getline(in, row)) {
      std::map<std::string, std::string> cells;
      std::stringstream r(row);
      for (const std::string& name : names) std::getline(r, cells[name], ',');
      out.push_back(cells);
    }
    return out;
  };
  const auto own = table(dir + "/joint/joint.csv"), absent = table(dir + "/joint/absent.csv");
  ASSERT_EQ(own.size(), 4u);
  ASSERT_EQ(absent.size(), 4u);
  int taken = 0;
  for (size_t i = 0; i < own.size(); ++i) {
    const int scene = std::stoi(own[i].at("scene_id")), im = std::stoi(own[i].at("im_id"));
    EXPECT_EQ(scene, std::stoi(absent[i].at("scene_id")));
    EXPECT_EQ(im, std::stoi(absent[i].at("im_id")));
    const int obj = std::stoi(own[i].at("obj_id"));
    EXPECT_NE(obj, std::stoi(absent[i].at("obj_id")));
    bool in_image = false;
    for (const pcl_gaml::io::GtInstance& g : data->groundTruth({scene, im})) in_image = in_image || g.obj_id == obj;
    EXPECT_TRUE(in_image) << "object " << obj << " in image " << scene << "/" << im;
    const bool absent_taken = absent[i].at("surface_taken") == "1";
    taken += absent_taken;
    // Without the seeds rule nothing waits (--defer-search-below needs it); the presence that
    // ordered the two is recorded for both (a crop: never -1).
    EXPECT_EQ(own[i].at("deferred"), "0");
    EXPECT_EQ(absent[i].at("deferred"), "0");
    EXPECT_GE(std::stod(own[i].at("presence")), 0.0);
    EXPECT_GE(std::stod(absent[i].at("presence")), 0.0);
    if (absent_taken) {
      EXPECT_EQ(absent[i].at("found"), "0");
      EXPECT_GE(std::stod(absent[i].at("surface_share")), 0.3);
      EXPECT_NE(absent[i].at("reason").find("surface is object " + std::to_string(obj) + "'s"), std::string::npos)
          << absent[i].at("reason");
    } else if (absent[i].at("found") == "1" && own[i].at("found") == "1" &&
               std::stod(own[i].at("confidence")) > std::stod(absent[i].at("confidence"))) {
      EXPECT_LT(std::stod(absent[i].at("surface_share")), 0.3);
    }
    if (own[i].at("found") == "1") EXPECT_GE(std::stod(own[i].at("add_d")), 0.0);
  }
  RecordProperty("absent_taken", taken);

  // --taken-seeds-share with the own object first: an absent object whose seeds (seeds_share,
  // measured above where the absent object went first and nothing was skipped) lie on the own
  // object's confident answer is not searched; every other absent answer is as it was.
  const CliRun bad_order = gaml("eval --data " + dir + " --out " + dir + "/bad --context-views 4 --absent-targets 2 "
                                "--joint --joint-order first");
  EXPECT_EQ(bad_order.code, 2) << bad_order.output;
  EXPECT_NE(bad_order.output.find("--joint-order"), std::string::npos) << bad_order.output;
  const CliRun spared = gaml("eval --data " + dir + " --out " + dir + "/spared --context-views 4 --threads 1 "
                             "--absent-targets 2 --joint --taken-surface-share 0.3 --joint-order own-first "
                             "--taken-seeds-share 0.5 --taken-seeds-confidence 0.5");
  ASSERT_EQ(spared.code, 0) << spared.output;
  const auto own_first = table(dir + "/spared/joint.csv"), spared_absent = table(dir + "/spared/absent.csv");
  ASSERT_EQ(spared_absent.size(), absent.size());
  int skipped = 0;
  for (size_t i = 0; i < absent.size(); ++i) {
    EXPECT_EQ(own_first[i].at("found"), own[i].at("found"));
    EXPECT_EQ(own_first[i].at("add_d"), own[i].at("add_d"));
    const bool own_claims = (own[i].at("found") == "1" || own[i].at("surface_taken") == "1") &&
                            std::stod(own[i].at("confidence")) >= 0.5;
    if (own_claims && std::stod(absent[i].at("seeds_share")) >= 0.5) {
      ++skipped;
      EXPECT_EQ(spared_absent[i].at("found"), "0");
      EXPECT_EQ(spared_absent[i].at("search_starts"), "0");
      EXPECT_NE(spared_absent[i].at("reason").find("lie on object " + own[i].at("obj_id") + "'s answer"),
                std::string::npos)
          << spared_absent[i].at("reason");
    } else {
      EXPECT_EQ(spared_absent[i].at("found"), absent[i].at("found")) << i;
      EXPECT_EQ(spared_absent[i].at("search_starts"), absent[i].at("search_starts")) << i;
    }
  }
  RecordProperty("absent_skipped", skipped);

  // From the mesh alone, the own object is registered from its mesh too, and still found.
  const CliRun mesh = gaml("eval --data " + dir + " --out " + dir + "/joint_mesh --context-views 4 --threads 1 "
                           "--absent-targets 2 --joint --context-from-mesh");
  ASSERT_EQ(mesh.code, 0) << mesh.output;
  const auto own_mesh = table(dir + "/joint_mesh/joint.csv");
  ASSERT_EQ(own_mesh.size(), 4u);
  int right_from_mesh = 0, other_answers = 0;  // registered otherwise, the same images answer otherwise
  for (size_t i = 0; i < own_mesh.size(); ++i) {
    EXPECT_EQ(own_mesh[i].at("im_id"), own[i].at("im_id"));
    right_from_mesh += own_mesh[i].at("found") == "1" && std::stod(own_mesh[i].at("add_d")) < 0.1;
    other_answers += own_mesh[i].at("confidence") != own[i].at("confidence");
  }
  EXPECT_GE(right_from_mesh, 2);
  EXPECT_GE(other_answers, 1);

  // --mesh-views: another count of rendered views, the targets the same; only from the mesh.
  const CliRun no_mesh = gaml("eval --data " + dir + " --out " + dir + "/bad --context-views 4 --mesh-views 2");
  EXPECT_EQ(no_mesh.code, 2) << no_mesh.output;
  EXPECT_NE(no_mesh.output.find("--mesh-views needs --context-from-mesh"), std::string::npos) << no_mesh.output;
  const CliRun two = gaml("eval --data " + dir + " --out " + dir + "/two_views --context-views 4 --threads 1 "
                          "--context-from-mesh --mesh-views 2");
  ASSERT_EQ(two.code, 0) << two.output;
  EXPECT_NE(two.output.find("per object (2 views rendered from its mesh)"), std::string::npos) << two.output;
  const auto four_rows = table(dir + "/joint_mesh/frames.csv"), two_rows = table(dir + "/two_views/frames.csv");
  ASSERT_EQ(two_rows.size(), four_rows.size());
  for (size_t i = 0; i < two_rows.size(); ++i) EXPECT_EQ(two_rows[i].at("im_id"), four_rows[i].at("im_id"));

  // --with-views: the mesh's views and the first of the object's context images together; the
  // targets the same (its usage errors: Cli.HelpAndUsageErrors).
  const CliRun mixed = gaml("eval --data " + dir + " --out " + dir + "/mixed --context-views 4 --threads 1 "
                            "--context-from-mesh --mesh-views 2 --with-views 2");
  ASSERT_EQ(mixed.code, 0) << mixed.output;
  EXPECT_NE(mixed.output.find("per object (4 views: 2 rendered from its mesh, 2 of its images)"), std::string::npos)
      << mixed.output;
  const auto mixed_rows = table(dir + "/mixed/frames.csv");
  ASSERT_EQ(mixed_rows.size(), two_rows.size());
  int other = 0;  // the two images change the embedding, so some answer's confidence moves
  for (size_t i = 0; i < mixed_rows.size(); ++i) {
    EXPECT_EQ(mixed_rows[i].at("im_id"), two_rows[i].at("im_id"));
    other += mixed_rows[i].at("confidence") != two_rows[i].at("confidence");
  }
  EXPECT_GE(other, 1);
}

namespace {
/// The pose `gaml estimate` prints for a single frame (R rows, then t in metres).
bool parsePrintedPose(const std::string& out, pcl_gaml::Pose& pose) {
  const size_t r = out.find("R =\n"), t = out.find("t (m) = ");
  if (r == std::string::npos || t == std::string::npos) return false;
  std::istringstream rs(out.substr(r + 4)), ts(out.substr(t + 8));
  for (int i = 0; i < 9; ++i) rs >> pose.R(i / 3, i % 3);
  ts >> pose.t.x() >> pose.t.y() >> pose.t.z();
  return static_cast<bool>(rs) && static_cast<bool>(ts);
}

/// ADD (mean distance of the model's vertices) in object diameters.
double addInDiameters(const pcl_gaml::ObjectModel& m, const pcl_gaml::Pose& a, const pcl_gaml::Pose& b) {
  double sum = 0;
  for (const auto& v : m.mesh.vertices) sum += (a * v.cast<double>() - b * v.cast<double>()).norm();
  return sum / m.mesh.vertices.size() / m.diameter;
}
}  // namespace

// A new user's path: register, then one frame with --rgb --depth --K and nothing else. The
// embedding carries the model points, so this is the whole pipeline (the dense search): the
// same pose as the batch path over the dataset, and the true pose in most targets (3 of the 4
// images the context did not use; a camera, a category the shipped model does well on); so does
// an object registered from its mesh alone (gaml register --mesh), in half of them at least. Several embeddings at once give each the pose it gets alone.
TEST(Cli, OneFrameFromTheEmbeddingAloneRunsTheWholePipeline) {
  const std::string dir = tempDir("oneframe");
  ASSERT_EQ(gaml("synth --preset pbr --categories camera --objects-per-category 1 --images-per-object 12 --out " + dir +
                 " --split test --seed 5 --threads 1").code, 0);
  const CliRun reg = gaml("register --data " + dir + " --split test --object 1 --views 8 --threads 1 --out " + dir +
                          "/obj.emb");
  ASSERT_EQ(reg.code, 0) << reg.output;
  const CliRun mesh = gaml("register --mesh " + dir + "/models/obj_000001.ply --unit mm --threads 1 --out " + dir +
                           "/mesh.emb");  // BOP models are in millimetres
  ASSERT_EQ(mesh.code, 0) << mesh.output;
  EXPECT_NE(mesh.output.find("from 8 views (8 rendered from"), std::string::npos) << mesh.output;
  EXPECT_NE(mesh.output.find("(context: mesh)"), std::string::npos) << mesh.output;
  EXPECT_NE(reg.output.find("(context: views)"), std::string::npos) << reg.output;
  ASSERT_EQ(gaml("estimate --embedding " + dir + "/obj.emb --data " + dir + " --split test --threads 1 --out " + dir +
                 "/results.csv").code, 0);
  const auto rows = pcl_gaml::eval::readBopResults(dir + "/results.csv");

  const pcl_gaml::io::BopDataset dataset(dir, "test");
  const pcl_gaml::ObjectModel model = dataset.loadModel(1);
  int targets = 0, right = 0, right_from_mesh = 0;
  for (const auto& k : dataset.imagesOf(1)) {
    const std::string key = " " + std::to_string(k.scene_id) + "/" + std::to_string(k.im_id);
    if (reg.output.find(key + " ") != std::string::npos || reg.output.find(key + "\n") != std::string::npos) continue;
    ++targets;  // not a context view
    const pcl_gaml::AnnotatedView truth = dataset.loadView(k, 1);
    char name[128];
    std::snprintf(name, sizeof(name), "/test/%06d/%%s/%06d.png", k.scene_id, k.im_id);
    auto file = [&](const char* kind) {
      char buf[160];
      std::snprintf(buf, sizeof(buf), name, kind);
      return dir + buf;
    };
    const auto& cam = truth.frame.camera;
    const std::string frame = " --rgb " + file("rgb") + " --depth " + file("depth") + " --depth-scale " +
                              std::to_string(cam.depth_scale) + " --K " + std::to_string(cam.fx()) + "," +
                              std::to_string(cam.fy()) + "," + std::to_string(cam.cx()) + "," +
                              std::to_string(cam.cy()) + " --threads 1";
    const CliRun one = gaml("estimate --embedding " + dir + "/obj.emb" + frame);
    ASSERT_EQ(one.code, 0) << one.output;
    EXPECT_EQ(one.output.find("keypoint pose only"), std::string::npos) << one.output;
    pcl_gaml::Pose pose;
    ASSERT_TRUE(parsePrintedPose(one.output, pose)) << one.output;
    right += addInDiameters(model, pose, truth.object_to_camera) < 0.1;
    // The batch path (which has the dataset's mesh) gave the same pose for that image.
    int compared = 0;
    for (const auto& row : rows)
      if (row.scene_id == k.scene_id && row.im_id == k.im_id) {
        EXPECT_LT(addInDiameters(model, row.object_to_camera, pose), 1e-4);
        ++compared;
      }
    EXPECT_EQ(compared, 1);

    const CliRun from_mesh = gaml("estimate --embedding " + dir + "/mesh.emb" + frame);
    ASSERT_EQ(from_mesh.code, 0) << from_mesh.output;
    pcl_gaml::Pose mesh_pose;
    ASSERT_TRUE(parsePrintedPose(from_mesh.output, mesh_pose)) << from_mesh.output;
    right_from_mesh += addInDiameters(model, mesh_pose, truth.object_to_camera) < 0.1;

    if (targets == 1) {  // both embeddings at once: each object's pose as alone
      const CliRun both = gaml("estimate --embedding " + dir + "/obj.emb," + dir + "/mesh.emb" + frame);
      ASSERT_EQ(both.code, 0) << both.output;
      const size_t a = both.output.find("object 1 (" + dir + "/obj.emb): found");
      const size_t b = both.output.find("object 1 (" + dir + "/mesh.emb): found");
      ASSERT_NE(a, std::string::npos) << both.output;
      ASSERT_NE(b, std::string::npos) << both.output;
      pcl_gaml::Pose first, second;
      ASSERT_TRUE(parsePrintedPose(both.output.substr(a), first));
      ASSERT_TRUE(parsePrintedPose(both.output.substr(b), second));
      EXPECT_LT(addInDiameters(model, first, pose), 1e-5);
      EXPECT_LT(addInDiameters(model, second, mesh_pose), 1e-5);
    }
  }
  ASSERT_EQ(targets, 4);
  EXPECT_GE(right, 3);
  // From the mesh alone, at least half: on the whole PBR test set it is within a point of the
  // annotated views (RESULTS.md), but one object's four targets are a noisy sample of that.
  EXPECT_GE(right_from_mesh, 2);

  // In metres the object would be over 100 m wide: refused, naming the file, nothing written.
  const CliRun unit = gaml("register --mesh " + dir + "/models/obj_000001.ply --threads 1 --out " + dir + "/bad.emb");
  EXPECT_EQ(unit.code, 1) << unit.output;
  EXPECT_NE(unit.output.find("obj_000001.ply"), std::string::npos) << unit.output;
  EXPECT_FALSE(fs::exists(dir + "/bad.emb"));
}

// Context views from another split of the same dataset (BOP's train / test): the same
// targets, the registration from the other split's images; two context sources at once, or
// a split that is not there, are refused.
TEST(Cli, EvalTakesContextViewsFromAnotherSplit) {
  const std::string dir = tempDir("ctxsplit");
  fs::create_directories(dir + "/meshes/box");
  std::FILE* f = std::fopen((dir + "/meshes/box/box.obj").c_str(), "w");
  std::fputs("v -0.05 -0.04 0\nv 0.05 -0.04 0\nv 0.05 0.04 0\nv -0.05 0.04 0\n"
             "v -0.05 -0.04 0.06\nv 0.05 -0.04 0.06\nv 0.05 0.04 0.06\nv -0.05 0.04 0.06\n"
             "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n",
             f);
  std::fclose(f);
  const std::string synth = "synth --preset pbr --mesh-dir " + dir + "/meshes --categories '' --objects-per-category 1 "
                            "--threads 1 --out " + dir + "/data";
  ASSERT_EQ(gaml(synth + " --images-per-object 4 --split test --seed 5").code, 0);
  ASSERT_EQ(gaml(synth + " --images-per-object 3 --split train --seed 6").code, 0);
  const std::string eval = "eval --data " + dir + "/data --context-views 2 --threads 1 --out " + dir + "/eval";
  const CliRun run = gaml(eval + " --context-split train");
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("(2 annotated views of split 'train')"), std::string::npos) << run.output;
  std::FILE* csv = std::fopen((dir + "/eval/frames.csv").c_str(), "r");
  ASSERT_NE(csv, nullptr);
  char line[4096];
  int rows = 0;
  while (std::fgets(line, sizeof(line), csv)) ++rows;
  std::fclose(csv);
  EXPECT_EQ(rows, 1 + 2);  // header + the 4 test images less 2 (the protocol's targets stay the same)
  EXPECT_EQ(gaml(eval + " --context-split train --context-from-mesh").code, 2);
  const CliRun missing = gaml(eval + " --context-split nowhere");
  EXPECT_EQ(missing.code, 1) << missing.output;
  EXPECT_NE(missing.output.find("nowhere"), std::string::npos) << missing.output;
}

TEST(Cli, EvalCountsInstancesAgainstEveryCopyInTheImage) {
  // Two or three mugs per camera frame; the shipped model looks for up to three.
  const std::string dir = tempDir("copies");
  ASSERT_EQ(gaml("synth --preset pbr --camera linemod --object-size 90,140 --copies 2,3 --categories mug "
                 "--objects-per-category 1 --images-per-object 7 --split test --seed 4 --threads 1 --out " + dir + "/data")
                .code,
            0);
  const CliRun run = gaml("eval --data " + dir + "/data --context-views 4 --instances 3 --threads 1 --out " + dir + "/eval");
  ASSERT_EQ(run.code, 0) << run.output;
  // frames.csv: per target the copies in the image, those reported, those right.
  std::FILE* csv = std::fopen((dir + "/eval/frames.csv").c_str(), "r");
  ASSERT_NE(csv, nullptr);
  char line[4096];
  ASSERT_TRUE(std::fgets(line, sizeof(line), csv));
  ASSERT_NE(std::string(line).find("gt_instances,found_instances,correct_instances,located_instances"), std::string::npos);
  auto cellsOf = [](const std::string& text) {
    std::vector<std::string> cells;
    std::stringstream ss(text);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    return cells;
  };
  const std::vector<std::string> header = cellsOf(line);
  const auto column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const size_t gi = column("gt_instances");
  ASSERT_LT(gi + 3, header.size());
  EXPECT_EQ(column("found_instances"), gi + 1);
  EXPECT_EQ(column("located_instances"), gi + 3);
  int targets = 0, gt = 0, found = 0, correct = 0, located = 0;
  while (std::fgets(line, sizeof(line), csv)) {
    const std::vector<std::string> cells = cellsOf(line);
    ASSERT_GT(cells.size(), gi + 3);
    const int g = std::stoi(cells[gi]), f = std::stoi(cells[gi + 1]), c = std::stoi(cells[gi + 2]),
              l = std::stoi(cells[gi + 3]);
    EXPECT_GE(g, 2);
    EXPECT_LE(g, 3);
    EXPECT_LE(f, 3);
    EXPECT_LE(c, std::min(f, g));
    EXPECT_LE(l, std::min(f, g));
    ++targets, gt += g, found += f, correct += c, located += l;
  }
  std::fclose(csv);
  EXPECT_EQ(targets, 3);
  // Copies besides the first were found where they stand (one-to-one, so not the first again).
  EXPECT_GT(located, targets) << run.output;
  EXPECT_GT(correct, 0) << run.output;
  char expect[128];
  std::snprintf(expect, sizeof(expect), "%d reported, %d in the images; %d of them right", found, gt, correct);
  EXPECT_NE(run.output.find(expect), std::string::npos) << run.output;
  EXPECT_EQ(gaml("synth --preset toy --copies 2 --categories mug --out " + dir + "/toy").code, 2);
}

// gaml track on a generated sequence: one row per frame, the first estimated and the rest
// tracked at poses the ground truth confirms; an embedding of another object is refused.
TEST(Cli, TrackFollowsAGeneratedSequence) {
  const std::string dir = tempDir("track");
  const CliRun synth = gaml("synth --preset pbr --categories camera,mug --objects-per-category 1 --images-per-object 4 "
                            "--sequence 6 --sequence-degrees 20 --split test --seed 11 --out " + dir + "/data");
  ASSERT_EQ(synth.code, 0) << synth.output;
  const CliRun r = gaml("track --data " + dir + "/data --object 1 --context-views 4 --threads 1 --out " + dir +
                        "/track.csv");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("6 frames of 1 object(s): 5 tracked"), std::string::npos) << r.output;
  std::ifstream in(dir + "/track.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("scene_id,im_id,obj_id,mode,found,score,lost_score,scene_points,ms,add_d", 0), 0u) << header;
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    ASSERT_GE(f.size(), 22u) << line;
    EXPECT_EQ(std::stoi(f[1]), 4 + rows) << "image order";
    EXPECT_EQ(f[3], rows == 0 ? "estimated" : "tracked") << line;
    EXPECT_LT(std::stod(f[9]), 0.1) << "ADD in diameters: " << line;
    ++rows;
  }
  EXPECT_EQ(rows, 6);
  // An embedding of object 1 does not track object 2; no --object is a usage error.
  ASSERT_EQ(gaml("register --data " + dir + "/data --split test --object 1 --views 4 --threads 1 --out " + dir +
                 "/one.emb").code, 0);
  const CliRun other = gaml("track --data " + dir + "/data --object 2 --embedding " + dir + "/one.emb --out " + dir + "/x.csv");
  EXPECT_EQ(other.code, 1) << other.output;
  EXPECT_EQ(gaml("track --data " + dir + "/data --out " + dir + "/x.csv").code, 2);
  EXPECT_FALSE(fs::exists(dir + "/x.csv"));

  // The same frames as a plain folder (rgb/, depth/), tracked from the embedding.
  const std::string frames = dir + "/frames", scene = dir + "/data/test/000001";
  fs::create_directories(frames + "/rgb");
  fs::create_directories(frames + "/depth");
  for (int im = 4; im < 10; ++im) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d.png", im);
    fs::copy_file(scene + "/rgb/" + name, frames + "/rgb/" + name);
    fs::copy_file(scene + "/depth/" + name, frames + "/depth/" + name);
  }
  const std::string folder_args = "track --frames " + frames + " --embedding " + dir +
                                  "/one.emb --K 375,375,120,120 --depth-scale 0.1 --threads 1 --out " + dir + "/f.csv";
  const CliRun f = gaml(folder_args);
  ASSERT_EQ(f.code, 0) << f.output;
  EXPECT_NE(f.output.find("6 frames of 1 object(s): 5 tracked"), std::string::npos) << f.output;
  EXPECT_NE(f.output.find("no ground truth"), std::string::npos) << f.output;
  EXPECT_EQ(gaml("track --frames " + frames + " --embedding " + dir + "/one.emb --out " + dir + "/y.csv").code, 2)
      << "--frames needs --K";
  fs::remove(frames + "/depth/000007.png");
  const CliRun missing = gaml(folder_args);
  EXPECT_EQ(missing.code, 1) << missing.output;
  EXPECT_NE(missing.output.find("depth/000007.png: missing"), std::string::npos) << missing.output;
  fs::remove_all(dir);
}

// gaml crops: every annotated view of a camera-frame dataset becomes a training-scale crop
// with the object's centre in the middle at the training fill (no jitter), the same pose and
// a mask on the object; with jitter, the same seed gives the same files; a finished scene is
// skipped; a missing dataset exits 1 naming it.
TEST(Cli, CropsCutCameraFramesToTheTrainingScale) {
  const std::string dir = tempDir("crops");
  ASSERT_EQ(gaml("synth --preset pbr --camera linemod --categories mug --objects-per-category 1 --images-per-object 3 "
                 "--split train --seed 4 --threads 1 --out " + dir + "/vga").code, 0);
  const CliRun run = gaml("crops --data " + dir + "/vga --out " + dir + "/exact --centre-jitter 0 --scale-jitter 0 "
                          "--scene-offset 100");
  ASSERT_EQ(run.code, 0) << run.output;
  const auto source = pcl_gaml::io::openDataset(dir + "/vga", "train");
  const auto crops = pcl_gaml::io::openDataset(dir + "/exact", "train");
  ASSERT_EQ(crops->images().size(), source->images().size());
  const pcl_gaml::ObjectModel model = crops->loadModel(1);
  for (const auto& key : source->images()) {
    const auto gt = source->groundTruth(key);
    ASSERT_EQ(gt.size(), 1u);
    const pcl_gaml::io::ImageKey out{key.scene_id + 100, key.im_id};
    const auto cgt = crops->groundTruth(out);
    ASSERT_EQ(cgt.size(), 1u);
    EXPECT_TRUE(cgt[0].object_to_camera.R.isApprox(gt[0].object_to_camera.R, 1e-6));
    EXPECT_TRUE(cgt[0].object_to_camera.t.isApprox(gt[0].object_to_camera.t, 1e-6));
    const pcl_gaml::RgbdFrame frame = crops->loadFrame(out);
    ASSERT_EQ(frame.rgb.cols, 240);
    ASSERT_EQ(frame.rgb.rows, 240);
    const Eigen::Vector3d centre = cgt[0].object_to_camera * model.keypoints[pcl_gaml::kCenterKeypoint].cast<double>();
    const Eigen::Vector2d uv = frame.camera.project(centre);
    EXPECT_NEAR(uv.x(), 119.5, 0.05);
    EXPECT_NEAR(uv.y(), 119.5, 0.05);
    EXPECT_NEAR(0.5 * (frame.camera.fx() + frame.camera.fy()) * model.diameter / centre.z(), 0.76 * 240, 0.5);
    // The mask covers the object's pixels, and they have the object's depth.
    const cv::Mat mask = crops->loadVisibleMask(out, 0);
    ASSERT_GT(cv::countNonZero(mask), 1000);
    const cv::Moments m = cv::moments(mask, true);
    EXPECT_NEAR(m.m10 / m.m00, 119.5, 40.0);
    EXPECT_NEAR(m.m01 / m.m00, 119.5, 40.0);
    int near = 0, depth = 0;
    for (int v = 0; v < 240; ++v)
      for (int u = 0; u < 240; ++u)
        if (mask.at<uchar>(v, u) && frame.depth.at<float>(v, u) > 0) {
          ++depth;
          near += std::abs(frame.depth.at<float>(v, u) - centre.z()) < model.diameter;
        }
    EXPECT_GT(near, 0.95 * depth);
  }
  // Jitter: the same seed, the same files; another seed moves the windows.
  const std::string crop = "crops --data " + dir + "/vga --out ";
  ASSERT_EQ(gaml(crop + dir + "/a --seed 3").code, 0);
  ASSERT_EQ(gaml(crop + dir + "/b --seed 3").code, 0);
  ASSERT_EQ(gaml(crop + dir + "/c --seed 4").code, 0);
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string cam = "/train/000001/scene_camera.json";
  EXPECT_EQ(bytes(dir + "/a" + cam), bytes(dir + "/b" + cam));
  EXPECT_EQ(bytes(dir + "/a/train/000001/rgb/000000.png"), bytes(dir + "/b/train/000001/rgb/000000.png"));
  EXPECT_NE(bytes(dir + "/a" + cam), bytes(dir + "/c" + cam));
  const CliRun again = gaml(crop + dir + "/a --seed 3");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("0 scenes written, 1 already complete"), std::string::npos) << again.output;
  const CliRun missing = gaml(crop + dir + "/d --data " + dir + "/nowhere");
  EXPECT_EQ(missing.code, 1) << missing.output;
  EXPECT_NE(missing.output.find("nowhere"), std::string::npos) << missing.output;
}

// gaml train --init-model: the weights come from the file (no iterations: the same model,
// byte for byte; a fresh model is another), training goes on from them (its first episode's
// loss is not a fresh model's), and a file of another architecture, or none, is refused.
TEST(Cli, TrainFineTunesFromAModelOfTheSameArchitecture) {
  const std::string dir = tempDir("finetune");
  ASSERT_EQ(gaml("synth --preset toy --categories mug,laptop --objects-per-category 2 --images-per-object 4 "
                 "--split train --seed 1 --threads 1 --out " + dir + "/data").code, 0);
  const std::string train = "train --data " + dir + "/data --objects 2 --images 3 --min-context 1 --max-context 2 "
                            "--seeds 64 --half-cycle 3 --threads 1 --seed 2 ";
  const std::string base = dir + "/base.gaml";
  CliRun run = gaml(train + "--iterations 3 --out " + base);
  ASSERT_EQ(run.code, 0) << run.output;
  run = gaml(train + "--iterations 0 --init-model " + base + " --out " + dir + "/zero.gaml");
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("starting from the weights of " + base), std::string::npos) << run.output;
  const std::string base_bytes = pcl_gaml::io::readFile(base);
  EXPECT_TRUE(pcl_gaml::io::readFile(dir + "/zero.gaml") == base_bytes);
  ASSERT_EQ(gaml(train + "--iterations 0 --out " + dir + "/fresh0.gaml").code, 0);
  EXPECT_FALSE(pcl_gaml::io::readFile(dir + "/fresh0.gaml") == base_bytes);

  ASSERT_EQ(gaml(train + "--iterations 2 --init-model " + base + " --out " + dir + "/tuned.gaml").code, 0);
  ASSERT_EQ(gaml(train + "--iterations 2 --out " + dir + "/fresh.gaml").code, 0);
  EXPECT_FALSE(pcl_gaml::io::readFile(dir + "/tuned.gaml") == base_bytes);
  auto firstLoss = [](const std::string& log) {
    std::istringstream in(pcl_gaml::io::readFile(log));
    std::string header, row;
    std::getline(in, header);
    std::getline(in, row);
    return row.substr(0, row.find(',', row.find(',') + 1));  // "iteration,loss"
  };
  EXPECT_EQ(firstLoss(dir + "/tuned.gaml.csv").substr(0, 2), "0,");
  EXPECT_NE(firstLoss(dir + "/tuned.gaml.csv"), firstLoss(dir + "/fresh.gaml.csv"));

  run = gaml(train + "--iterations 0 --decoder mlp --init-model " + base + " --out " + dir + "/x.gaml");
  EXPECT_EQ(run.code, 2) << run.output;
  EXPECT_NE(run.output.find(base + " is another architecture"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("\"decoder\": \"gnn\" where they give \"decoder\": \"mlp\""), std::string::npos) << run.output;
  run = gaml(train + "--iterations 0 --init-model " + dir + "/data/categories.json --out " + dir + "/x.gaml");
  EXPECT_EQ(run.code, 1) << run.output;
  EXPECT_NE(run.output.find(dir + "/data/categories.json"), std::string::npos) << run.output;
  run = gaml(train + "--iterations 0 --init-model " + dir + "/none.gaml --out " + dir + "/x.gaml");
  EXPECT_EQ(run.code, 1) << run.output;
  EXPECT_NE(run.output.find(dir + "/none.gaml"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(dir + "/x.gaml"));
  fs::remove_all(dir);
}
