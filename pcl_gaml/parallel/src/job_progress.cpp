#include "pcl_gaml/parallel/job_progress.h"

#include <numeric>

namespace pcl_gaml::parallel {

namespace {
constexpr int kCount = 0, kFinal = 1;
}

JobProgress::JobProgress(const Communicator& comm, int total, Show show)
    : comm_(comm), total_(total), show_(std::move(show)), counts_(static_cast<size_t>(comm.size()), 0) {}

void JobProgress::drain(bool wait) {
  int from = 0, tag = 0;
  long value = 0;
  while (wait ? (comm_.receive(from, tag, value), true) : comm_.poll(from, tag, value)) {
    const bool moved = counts_[static_cast<size_t>(from)] != value;
    counts_[static_cast<size_t>(from)] = value;
    if (tag == kFinal) ++finished_;
    if (show_ && moved) show_(static_cast<int>(std::accumulate(counts_.begin(), counts_.end(), 0L)), total_);
    if (wait) break;
  }
}

void JobProgress::add(int units) {
  std::lock_guard<std::mutex> lock(mutex_);
  mine_ += units;
  if (!comm_.root()) {
    comm_.post(kCount, mine_);
    return;
  }
  counts_[0] = mine_;
  if (comm_.distributed()) drain(false);
  if (show_) show_(static_cast<int>(std::accumulate(counts_.begin(), counts_.end(), 0L)), total_);
}

void JobProgress::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!comm_.root()) {
    comm_.post(kFinal, mine_);
    return;
  }
  drain(false);
  while (finished_ < comm_.size() - 1) drain(true);
}

}  // namespace pcl_gaml::parallel
