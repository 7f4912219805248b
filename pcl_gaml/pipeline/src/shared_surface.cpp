#include "pcl_gaml/pipeline/shared_surface.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <unordered_set>

#include "pcl_gaml/error.h"

namespace pcl_gaml {

namespace {
// A pixel's cell in a grid of side `cell`, as one key.
long long cellOf(int pixel, int width, double cell) {
  const long long u = static_cast<long long>(std::floor((pixel % width) / cell));
  const long long v = static_cast<long long>(std::floor((pixel / width) / cell));
  return v * (static_cast<long long>(width) + 1) + u;
}
}  // namespace

double shareOn(const ClaimedSurface& b, const ClaimedSurface& a) {
  if (b.pixels.empty() || a.pixels.empty()) return 0.0;
  if (a.width <= 0 || a.width != b.width || !(a.cell >= 1.0))
    throw InvalidInput("shareOn: surfaces of frames " + std::to_string(a.width) + " and " + std::to_string(b.width) +
                       " pixels wide, or a cell under 1 pixel");
  std::unordered_set<long long> cells;
  for (int p : a.pixels) cells.insert(cellOf(p, a.width, a.cell));
  const auto on = std::count_if(b.pixels.begin(), b.pixels.end(),
                                [&](int p) { return cells.count(cellOf(p, a.width, a.cell)) != 0; });
  return static_cast<double>(on) / static_cast<double>(b.pixels.size());
}

std::vector<int> claimSurfaces(const std::vector<ClaimedSurface>& surfaces, const std::vector<double>& confidence,
                               const std::vector<int>& owner, double min_share) {
  const size_t n = surfaces.size();
  if (confidence.size() != n || owner.size() != n)
    throw InvalidInput("claimSurfaces: " + std::to_string(n) + " surfaces, " + std::to_string(confidence.size()) +
                       " confidences and " + std::to_string(owner.size()) + " owners");
  std::vector<int> taken_by(n, -1);
  if (!(min_share > 0)) return taken_by;
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return confidence[x] > confidence[y]; });
  std::vector<size_t> kept;
  for (size_t i : order) {
    for (size_t k : kept)
      if (owner[k] != owner[i] && shareOn(surfaces[i], surfaces[k]) >= min_share) {
        taken_by[i] = static_cast<int>(k);
        break;
      }
    if (taken_by[i] < 0) kept.push_back(i);
  }
  return taken_by;
}

void resolveSharedSurfaces(const std::vector<const GamlPoseEstimation*>& estimators,
                           const std::vector<GamlPoseResult*>& answers, double min_share) {
  if (estimators.size() != answers.size())
    throw InvalidInput("resolveSharedSurfaces: " + std::to_string(estimators.size()) + " estimators for " +
                       std::to_string(answers.size()) + " answers");
  if (!(min_share > 0)) return;
  std::vector<size_t> found;
  std::vector<ClaimedSurface> surfaces;
  std::vector<double> confidence;
  std::vector<int> owner;
  for (size_t i = 0; i < answers.size(); ++i) {
    if (!answers[i]->found) continue;
    found.push_back(i);
    surfaces.push_back(estimators[i]->claimedSurface(*answers[i]));
    confidence.push_back(answers[i]->confidence);
    owner.push_back(estimators[i]->objectId());
  }
  const std::vector<int> taken_by = claimSurfaces(surfaces, confidence, owner, min_share);
  for (size_t j = 0; j < found.size(); ++j) {
    if (taken_by[j] < 0) continue;
    const size_t k = static_cast<size_t>(taken_by[j]);
    GamlPoseResult& r = *answers[found[j]];
    char why[256];
    std::snprintf(why, sizeof(why),
                  "not here: %.0f%% of its confirmed surface is object %d's, found with confidence %.3f against its "
                  "%.3f (taken_surface_share %.2f)",
                  100.0 * shareOn(surfaces[j], surfaces[k]), estimators[found[k]]->objectId(),
                  confidence[k], r.confidence, min_share);
    r.found = false;
    r.reason = why;
  }
}

std::vector<TakenSurface> takenSurfaces(const GamlPoseEstimation& est, const std::vector<GamlPoseResult>& answers) {
  std::vector<TakenSurface> taken;
  if (!(est.config().taken_seeds_share > 0)) return taken;
  for (const GamlPoseResult& r : answers)
    if (r.found && r.confidence >= est.config().taken_seeds_min_confidence)
      taken.push_back({est.claimedSurface(r), est.objectId(), r.confidence});
  return taken;
}

}  // namespace pcl_gaml
