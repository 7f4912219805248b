#include "linemod_fewshot.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "example_common.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/eval/metrics.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/io/linemod_preprocessed.h"

namespace gaml_examples {

namespace {
// LineMOD names for ids 1..15; a generated stand-in dataset names objects by category.
std::string objectName(const pcl_gaml::io::PoseDataset& dataset, const pcl_gaml::ObjectModel& model) {
  const auto categories = dataset.categories();
  if (categories.count(model.id)) return categories.at(model.id);
  if (model.id >= 1 && model.id <= 15) return pcl_gaml::io::linemodObjectName(model.id);
  return model.name;
}
}  // namespace

double LinemodFewshotReport::mean() const {
  if (objects.empty()) return 0.0;
  double sum = 0;
  for (const auto& o : objects) sum += o.accuracy;
  return sum / static_cast<double>(objects.size());
}

std::string LinemodFewshotReport::table() const {
  std::ostringstream os;
  os << std::fixed << std::setprecision(1);
  os << "| object | name | metric | targets | found | ADD(-S)-0.1d |\n|---|---|---|---|---|---|\n";
  for (const auto& o : objects)
    os << "| " << o.obj_id << " | " << o.name << " | " << (o.symmetric ? "ADD-S" : "ADD") << " | " << o.targets
       << " | " << o.found << " | " << o.accuracy << " |\n";
  os << "| mean | | | | | " << mean() << " |\n";
  return os.str();
}

LinemodFewshotReport runLinemodFewshot(const LinemodFewshotOptions& options, pcl_gaml::GamlPoseEstimation& estimator,
                                       std::ostream* log) {
  if (options.objects.empty()) throw pcl_gaml::InvalidInput("linemod_fewshot: no objects to evaluate");
  const auto context_set = pcl_gaml::io::openDataset(options.data, options.context_split);
  const auto target_set = pcl_gaml::io::openDataset(options.data, options.target_split);
  const bool same_split = options.context_split == options.target_split;
  // Check every object up front: a typo in --objects should fail before minutes of work.
  for (int id : options.objects) {
    requireObject(*context_set, id, options.data + " split '" + options.context_split + "'");
    requireObject(*target_set, id, options.data + " split '" + options.target_split + "'");
  }

  LinemodFewshotReport report;
  for (int id : options.objects) {
    const pcl_gaml::ObjectModel model = target_set->loadModel(id);
    std::vector<pcl_gaml::io::ImageKey> context_keys;
    estimator.setContext(contextViews(*context_set, id, options.views, {}, &context_keys), model);

    // Within one split the context images are not targets (they would be scored on themselves).
    std::vector<pcl_gaml::io::ImageKey> targets;
    for (const auto& k : target_set->imagesOf(id))
      if (!same_split || std::find(context_keys.begin(), context_keys.end(), k) == context_keys.end())
        targets.push_back(k);
    if (options.max_targets > 0 && static_cast<int>(targets.size()) > options.max_targets)
      targets.resize(static_cast<size_t>(options.max_targets));
    if (targets.empty())
      throw pcl_gaml::InvalidInput(options.data + " split '" + options.target_split + "': object " +
                                   std::to_string(id) + " has no target image");

    const pcl_gaml::eval::AddsEvaluator metric(pcl_gaml::evaluationPoints(model.mesh));
    LinemodObjectScore score{id, objectName(*target_set, model), model.symmetric, 0, 0, 0.0};
    std::vector<pcl_gaml::eval::ImageResult> results;
    for (const auto& key : targets) {
      const pcl_gaml::AnnotatedView target = target_set->loadView(key, id);
      estimator.setInputFrame(target.frame);
      estimator.setSegmentationMask(options.gt_segmentation ? target.visible_mask : cv::Mat());
      const pcl_gaml::GamlPoseResult r = estimator.estimate();
      const pcl_gaml::eval::ImageResult ir =
          pcl_gaml::scoreEstimate(model, metric, r, target.object_to_camera, score.name, false);
      score.found += r.found;
      results.push_back(ir);
      report.summary.add(ir);
      ++score.targets;
    }
    score.accuracy = pcl_gaml::eval::ResultSummary::statsOf(score.name, results).add_s_01d;
    if (log)
      *log << "object " << id << " (" << score.name << "): " << score.found << "/" << score.targets << " found, "
           << (score.symmetric ? "ADD-S" : "ADD") << "-0.1d " << score.accuracy << " %\n";
    report.objects.push_back(score);
  }
  return report;
}

}  // namespace gaml_examples
