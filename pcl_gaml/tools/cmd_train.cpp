// gaml train: episodic meta-training of a GAML model on a BOP dataset.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <thread>

#include "cli.h"
#include "commands.h"
#include "cpu_load.h"
#include "pcl_gaml/io/atomic_file.h"
#include "pcl_gaml/learn/episode_sampler.h"
#include "pcl_gaml/learn/runtime.h"
#include "pcl_gaml/parallel/communicator.h"
#include "pcl_gaml/pipeline/dataset_evaluation.h"
#include "plot.h"
#include "progress.h"

namespace gaml_cli {
namespace {

using namespace pcl_gaml;
using namespace pcl_gaml::learn;

// Episode i draws from its own generator, so a resumed run sees the same episodes as an
// uninterrupted one without the sampler's state in the checkpoint.
std::mt19937_64 episodeRng(unsigned seed, int iteration) {
  return std::mt19937_64(static_cast<uint64_t>(seed) * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(iteration));
}

struct LogRow {
  int iteration;
  double loss, seg, offset, l1, lr, val_l1;
  double val_add = -1;  ///< ADD(-S)-0.1d % through the whole pipeline, at checkpoints
};

std::string csv(const std::vector<LogRow>& rows) {
  std::ostringstream os;
  os << "iteration,loss,segmentation_loss,offset_loss,offset_l1_m,learning_rate,val_offset_l1_m,val_add_s_01d\n";
  for (const auto& r : rows)
    os << r.iteration << ',' << r.loss << ',' << r.seg << ',' << r.offset << ',' << r.l1 << ',' << r.lr << ','
       << (r.val_l1 >= 0 ? std::to_string(r.val_l1) : "") << ','
       << (r.val_add >= 0 ? std::to_string(r.val_add) : "") << '\n';
  return os.str();
}

// Rows of a log's text up to (excluding) `iteration`.
std::vector<LogRow> parseLog(const std::string& text, int iteration) {
  std::vector<LogRow> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    LogRow r{};
    r.val_l1 = -1;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ls(line);
    if (!(ls >> r.iteration >> r.loss >> r.seg >> r.offset >> r.l1 >> r.lr)) continue;
    if (!(ls >> r.val_l1)) r.val_l1 = -1;
    if (!(ls >> r.val_add)) r.val_add = -1;
    if (r.iteration < iteration) rows.push_back(r);
  }
  return rows;
}

// An earlier run's log up to (excluding) `iteration`, for --resume (none: no rows).
std::vector<LogRow> readLog(const std::string& path, int iteration) {
  return std::filesystem::exists(path) ? parseLog(io::readFile(path), iteration) : std::vector<LogRow>{};
}

void plotCurves(const std::string& path, const std::vector<LogRow>& logged) {
  // From the log's text, not the values in memory: a resumed run has only the text of the
  // rows before its checkpoint, and its curve must be the uninterrupted run's.
  const std::vector<LogRow> rows = parseLog(csv(logged), std::numeric_limits<int>::max());
  // Per-iteration losses of random episodes are noisy: plot means over 25 iterations.
  constexpr size_t kWindow = 25;
  Series loss{"loss (avg 25)", {}, {}}, l1{"L1 x10 m (avg 25)", {}, {}}, val{"val L1 x10 m", {}, {}};
  double loss_sum = 0, l1_sum = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    loss_sum += r.loss, l1_sum += r.l1;
    if (i >= kWindow) loss_sum -= rows[i - kWindow].loss, l1_sum -= rows[i - kWindow].l1;
    const double n = static_cast<double>(std::min(i + 1, kWindow));
    loss.x.push_back(r.iteration), loss.y.push_back(loss_sum / n);
    l1.x.push_back(r.iteration), l1.y.push_back(10 * l1_sum / n);
    if (r.val_l1 >= 0) val.x.push_back(r.iteration), val.y.push_back(10 * r.val_l1);
  }
  writeLinePlot(path, "gaml train", "iteration", {loss, l1, val});
}

// ADD(-S)-0.1d of the model so far through the whole pipeline (segmentation, voting, pose) on
// a fixed few held-out objects: 4 context views, 2 targets each. The L1 error alone can fall
// while poses stay wrong.
double validationAdd(const GamlModel& model, const io::PoseDataset& data, unsigned seed) {
  // Non-owning: the trainer keeps the model alive, and the estimator lives only in here.
  const std::shared_ptr<const GamlModel> view(&model, [](const GamlModel*) {});
  GamlPoseEstimation estimator(view);
  DatasetEvaluationConfig c;
  c.context_views = 4;
  c.max_targets_per_object = 2;
  c.seed = seed;
  const std::vector<int> ids = data.objectIds();
  c.object_ids.assign(ids.begin(), ids.begin() + std::min<size_t>(ids.size(), 12));
  return evaluateDataset(data, estimator, c).summary.overall().add_s_01d;
}

// Fresh weights from `seed`, or (fine-tuning) the weights of the model file `init`, whose
// architecture must be `config`: UsageError naming the file and the first line of the
// config that differs.
GamlModel initialModel(const std::string& init, const ModelConfig& config, unsigned seed) {
  if (init.empty()) return GamlModel(config, seed);
  GamlModel model = GamlModel::load(init);
  const std::string have = toJson(model.config()), want = toJson(config);
  if (have == want) return model;
  std::istringstream h(have), w(want);
  std::string hl, wl;
  while (std::getline(h, hl) && std::getline(w, wl) && hl == wl) {
  }
  auto trim = [](std::string s) {
    s.erase(0, s.find_first_not_of(' '));
    if (!s.empty() && s.back() == ',') s.pop_back();
    return s;
  };
  throw UsageError("gaml train: --init-model " + init + " is another architecture than the flags ask for: it has " +
                   trim(hl) + " where they give " + trim(wl));
}

}  // namespace

int runTrain(const std::vector<std::string>& argv) {
  Args args("train",
            "Meta-train a GAML model on a BOP dataset (e.g. from gaml synth). Each iteration samples\n"
            "objects x images; 2..max-context of them are context, the rest targets.");
  args.required("data", "BOP dataset root (or Linemod_preprocessed root)")
      .option("split", "train", "split folder")
      .option("val-data", "", "held-out objects for validation (BOP root); empty: none")
      .option("val-split", "test", "split of --val-data")
      .required("out", "model file to write")
      .option("decoder", "gnn", "gnn (GAML) | mlp (Vanilla-ML)")
      .option("backbone", "learned", "learned (CNN + edge convolutions) | fpfh (FPFH + colour + normal, a baseline)")
      .option("k", "8", "keypoint graph neighbours besides itself (gnn)")
      .flag("object-context", "give the decoder each point's position relative to the object's centroid")
      .flag("global-context", "also give it a descriptor of the whole segmented object (needs --object-context)")
      .option("image-context", "", "coarse image branch channels, e.g. 96,128 (empty: off)")
      .flag("no-context", "instance-level baseline: zero latents, the context views are ignored")
      .option("iterations", "2000", "training iterations")
      .option("objects", "4", "objects per episode")
      .option("images", "6", "images per object")
      .option("min-context", "2", "fewest context views")
      .option("max-context", "4", "most context views")
      .option("seeds", "1024", "seed points per frame")
      .option("lr-min", "1e-5", "cyclic learning rate, low end")
      .option("lr-max", "5e-4", "cyclic learning rate, high end")
      .option("half-cycle", "500", "iterations from low to high learning rate")
      .option("clip", "5", "gradient norm clip")
      .option("checkpoint-every", "100", "write a checkpoint (and validate) every N iterations")
      .flag("resume", "continue from OUT.ckpt")
      .option("init-model", "", "fine-tune: start from this model's weights (a fresh optimiser and learning-rate\n"
                                "cycle); its architecture must be the one the flags give. Empty: fresh weights from --seed")
      .option("seed", "0", "seed of initialisation and sampling")
      .option("threads", "2", "LibTorch threads (under mpirun at most the cores / ranks on this machine)");
  if (!args.parse(argv)) return kExitOk;
  const std::string out = args.str("out"), ckpt = out + ".ckpt", log = out + ".csv", curve = out + ".png";
  const std::string backbone = args.str("backbone");
  if (backbone != "learned" && backbone != "fpfh") throw UsageError("gaml train: --backbone must be learned or fpfh");
  const std::string decoder = args.str("decoder");
  if (decoder != "gnn" && decoder != "mlp") throw UsageError("gaml train: --decoder must be gnn or mlp");
  const unsigned seed = static_cast<unsigned>(args.integer("seed"));
  configureRuntime(threadsPerProcess(args.integer("threads")));
  const std::string busy = busyMachineWarning("gaml train", loadAverage(),
                                              static_cast<int>(std::max(1u, std::thread::hardware_concurrency())),
                                              threadsPerProcess(args.integer("threads")));
  if (!busy.empty() && pcl_gaml::parallel::Communicator::world().root()) std::cerr << busy << std::endl;

  ModelConfig mc;
  mc.meta.decoder = decoder == "gnn" ? KeypointDecoderType::kGnn : KeypointDecoderType::kMlp;
  mc.meta.graph_neighbours = args.integer("k");
  mc.meta.object_context = args.on("object-context");
  mc.meta.global_context = args.on("global-context");
  mc.meta.context_free = args.on("no-context");
  mc.backbone.image_context_channels = args.integers("image-context");
  mc.name = std::string(mc.meta.context_free ? "instance-" : "gaml-") + decoder + "-" + backbone;
  if (backbone == "fpfh") mc.backbone.type = BackboneType::kPrecomputed;
  FrameSeedsConfig fc;
  fc.num_seeds = args.integer("seeds");
  fc.neighbours = mc.backbone.point_neighbours;
  fc.fpfh_features = backbone == "fpfh";
  EpisodeConfig ec;
  ec.objects_per_episode = args.integer("objects");
  ec.images_per_object = args.integer("images");
  ec.min_context = args.integer("min-context");
  ec.max_context = args.integer("max-context");
  TrainerConfig tc;
  tc.lr_min = args.real("lr-min");
  tc.lr_max = args.real("lr-max");
  tc.lr_half_cycle = args.integer("half-cycle");
  tc.grad_clip = args.real("clip");
  tc.seed = seed;
  // Under mpirun: data-parallel. Each rank loads its share of every episode (task k on rank
  // k mod N), the gradients are summed over the ranks, and rank 0 validates and writes the
  // checkpoints, the log and the model. The episodes and their randomness are the same for
  // any number of ranks, so -np N follows the -np 1 curve and resumes with any N.
  const pcl_gaml::parallel::Communicator& world = pcl_gaml::parallel::Communicator::world();
  tc.communicator = &world;

  const EpisodeSampler sampler(io::openDataset(args.str("data"), args.str("split")), FrameSeeds(fc), ec);
  std::vector<ObjectTask> validation;
  io::PoseDataset::Ptr val_data;
  if (!args.str("val-data").empty() && world.root()) {
    val_data = io::openDataset(args.str("val-data"), args.str("val-split"));
    const EpisodeSampler val(val_data, FrameSeeds(fc), ec);
    std::mt19937_64 vrng(seed + 1);
    for (int id : val.objectIds()) {
      validation.push_back(val.task(id, ec.max_context, vrng));
      if (validation.size() >= 8) break;  // a fixed, small set: validation must stay cheap
    }
  }
  if (world.root())
    std::cerr << "train: " << sampler.objectIds().size() << " objects, " << validation.size()
              << " validation objects, decoder " << decoder
              << (world.distributed() ? ", " + std::to_string(world.size()) + " processes" : std::string()) << "\n";

  // A run killed mid-write left a temporary beside its target (never read): removed.
  // Rank 0 alone writes these, so it alone cleans them (another rank may run elsewhere).
  if (world.root())
    for (const std::string& f : {out, ckpt, log, curve}) io::removeStaleTemporaries(f);
  GamlModel model = initialModel(args.str("init-model"), mc, seed);
  if (!args.str("init-model").empty() && world.root() && !args.on("resume"))
    std::cerr << "train: starting from the weights of " << args.str("init-model") << "\n";
  MetaTrainer trainer(model, tc);
  std::vector<LogRow> rows;
  if (args.on("resume")) {
    trainer.loadCheckpoint(ckpt);
    rows = readLog(log, trainer.iteration());
    if (world.root()) std::cerr << "train: resumed at iteration " << trainer.iteration() << " from " << ckpt << "\n";
  }
  const int iterations = args.integer("iterations"), every = std::max(1, args.integer("checkpoint-every"));
  ProgressPrinter progress("train", "iterations");
  const int first_iteration = trainer.iteration();  // > 0 when resumed
  progress.resumeFrom(first_iteration);
  double data_s = 0, step_s = 0, reduce_ms = 0, wait_ms = 0;  // where the time goes, shown with the progress
  while (trainer.iteration() < iterations) {
    const int it = trainer.iteration();
    std::mt19937_64 rng = episodeRng(seed, it);
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<TaskPlan> plan = sampler.plan(rng);
    Episode share;
    for (const TaskPlan& p : plan)
      if (p.episode_index % world.size() == world.rank()) share.push_back(sampler.load(p));
    const auto t1 = std::chrono::steady_clock::now();
    const StepStats s = trainer.step(share, static_cast<int>(plan.size()));
    const auto t2 = std::chrono::steady_clock::now();
    data_s += std::chrono::duration<double>(t1 - t0).count();
    step_s += std::chrono::duration<double>(t2 - t1).count();
    reduce_ms += s.reduce_ms;
    wait_ms += s.wait_ms;
    LogRow row{it, s.loss, s.segmentation_loss, s.offset_loss, s.offset_l1_m, s.learning_rate, -1};
    const bool save = world.root() && (trainer.iteration() % every == 0 || trainer.iteration() == iterations);
    if (save && !validation.empty()) {
      row.val_l1 = trainer.evaluate(validation).offset_l1_m;
      row.val_add = validationAdd(model, *val_data, seed);
    }
    rows.push_back(row);
    char extra[256];
    const int done = trainer.iteration() - first_iteration;
    char reduce[128] = "";
    if (world.distributed())
      std::snprintf(reduce, sizeof(reduce), ", of it waiting %.1f ms + summing %.2f MB %.1f ms", wait_ms / done,
                    s.reduce_bytes / 1e6, reduce_ms / done);
    std::snprintf(extra, sizeof(extra), "loss %.3f  L1 %.1f mm  (data %.2fs + step %.2fs per it%s)%s", s.loss,
                  1000 * s.offset_l1_m, data_s / done, step_s / done, reduce,
                  row.val_add >= 0 ? ("  val ADD(-S)-0.1d " + std::to_string(row.val_add).substr(0, 5) + "%").c_str() : "");
    if (world.root()) progress(trainer.iteration(), iterations, extra);
    if (save) {
      // The log first: killed before the checkpoint is written, the resumed run reads the
      // log's rows up to the previous checkpoint and drops the rest; killed after, the log
      // has every row the checkpoint's iteration needs.
      io::writeFileAtomically(log, csv(rows));
      plotCurves(curve, rows);
      trainer.saveCheckpoint(ckpt);
    }
  }
  if (!world.root()) return kExitOk;
  model.save(out);
  io::writeFileAtomically(log, csv(rows));
  plotCurves(curve, rows);
  std::cout << "wrote " << out << " (log " << log << ", curve " << curve << ")\n";
  return kExitOk;
}

}  // namespace gaml_cli
