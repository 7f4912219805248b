#pragma once
/// \file shared_surface.h
/// Several objects' answers in one frame that claim the same surface. A pixel's depth shows
/// one surface, so two objects whose posed models the depth confirms on the same pixels
/// cannot both be there. An object that is not in the frame still gets a pose, fitted to
/// the seeds its segmentation took (mostly another object's), and with colours alike it
/// passes the colour rule; its pose then lies on the other object's surface, with a lower
/// confidence than that object's own answer.
#include <vector>

#include "pcl_gaml/pipeline/claimed_surface.h"
#include "pcl_gaml/pipeline/gaml_pose_estimation.h"

namespace pcl_gaml {

/// The share of `b`'s pixels that lie in a cell (of `a`'s size) holding one of `a`'s pixels;
/// 0 when `b` has none.
///
///   if (shareOn(laptop, mug) > 0.5) ...  // the laptop's pose sits on the mug's surface
double shareOn(const ClaimedSurface& b, const ClaimedSurface& a);

/// In order of confidence (ties: the earlier first), each answer keeps its surface unless at
/// least `min_share` of it lies on a kept answer's of another owner (owner[i]: which object
/// answer i belongs to; one owner's answers, its instances, are never compared). Returns for
/// each answer the index of the kept answer whose surface took it, or -1 (kept). min_share
/// <= 0: every answer is kept.
std::vector<int> claimSurfaces(const std::vector<ClaimedSurface>& surfaces, const std::vector<double>& confidence,
                               const std::vector<int>& owner, double min_share);

/// The found answers of several objects in one frame (answers[i] by estimators[i], each with
/// that frame as its input; one estimator may give several, its instances, and answers of
/// one object id, e.g. two embeddings of it, are never compared): each answer taken
/// by a more confident other object's (claimSurfaces at `min_share`; MultiObjectPoseEstimation
/// passes config taken_surface_share) becomes "not here", its reason naming that object. Answers not found are
/// left as they are; a share of 0 changes nothing.
///
///   resolveSharedSurfaces({&mug_est, &laptop_est}, {&mug, &laptop}, 0.5);
void resolveSharedSurfaces(const std::vector<const GamlPoseEstimation*>& estimators,
                           const std::vector<GamlPoseResult*>& answers, double min_share);

/// What `answers` (by `est`, with the frame as its input) pass to the objects estimated after
/// them in one call (config taken_seeds_share): the claimed surfaces of those found with a
/// confidence of at least taken_seeds_min_confidence; none when the rule is off.
///
///   laptop_est.setTakenSurfaces(takenSurfaces(mug_est, {mug}));
std::vector<TakenSurface> takenSurfaces(const GamlPoseEstimation& est, const std::vector<GamlPoseResult>& answers);

}  // namespace pcl_gaml
