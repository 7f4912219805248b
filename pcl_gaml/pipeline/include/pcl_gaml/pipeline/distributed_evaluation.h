#pragma once
/// \file distributed_evaluation.h
/// The few-shot protocol (dataset_evaluation.h) split over the processes of a job: each rank
/// evaluates its share of the objects, balanced by their number of targets, and rank 0
/// combines every rank's outcomes in plan order, so that its result equals evaluateDataset's
/// bit for bit apart from the measured times, whatever the number of processes.
///
///   const auto& world = parallel::Communicator::world();   // inside a parallel::Session
///   DatasetEvaluation e = evaluateDatasetDistributed(dataset, estimator, config, world, bar);
///   if (world.root()) writeReport(e);                      // the other ranks get an empty one
#include "pcl_gaml/parallel/communicator.h"
#include "pcl_gaml/pipeline/dataset_evaluation.h"

namespace pcl_gaml {

/// `progress` runs on rank 0 with the whole job's count. Overlays are written by the rank
/// that evaluates their object (a folder every rank can reach); rank 0's result lists them all.
/// Alone (comm.size() == 1) this is evaluateDataset.
DatasetEvaluation evaluateDatasetDistributed(const io::PoseDataset& dataset, GamlPoseEstimation& estimator,
                                             const DatasetEvaluationConfig& config,
                                             const parallel::Communicator& comm,
                                             const EvaluationProgress& progress = {});

/// The bytes of a rank's outcomes, and back (for gathering them; the same binary on every
/// rank). Throws std::runtime_error on bytes that are not a whole archive.
std::string serializeOutcomes(const std::vector<ObjectOutcome>& objects);
std::vector<ObjectOutcome> deserializeOutcomes(const std::string& bytes);

}  // namespace pcl_gaml
