#pragma once
/// \file job_progress.h
/// The progress of a job split over processes, shown by rank 0 for the whole job.
///
///   JobProgress progress(world, total, [&](int done, int total) { bar(done, total); });
///   for (item : my_share) { work(item); progress.add(1); }
///   progress.finish();  // rank 0: until every rank's share is done
#include <functional>
#include <mutex>
#include <vector>

#include "pcl_gaml/parallel/communicator.h"

namespace pcl_gaml::parallel {

class JobProgress {
 public:
  using Show = std::function<void(int done, int total)>;
  /// `total` counts the whole job's units; `show` runs on rank 0 only.
  JobProgress(const Communicator& comm, int total, Show show);

  /// This process finished `units` more. Thread-safe. On rank 0 it also takes in what the
  /// other ranks posted and shows the job's sum; elsewhere it posts to rank 0.
  void add(int units = 1);
  /// Every rank calls it once, after its share: the others post their final count, rank 0
  /// shows progress until each of them has.
  void finish();

 private:
  void drain(bool wait);  // rank 0, under the mutex
  const Communicator& comm_;
  int total_;
  Show show_;
  std::mutex mutex_;
  int mine_ = 0;
  std::vector<long> counts_;  // rank 0: each rank's latest count
  int finished_ = 0;          // rank 0: other ranks that posted their final count
};

}  // namespace pcl_gaml::parallel
