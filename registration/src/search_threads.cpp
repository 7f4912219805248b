// DensePoseSearch's refinements of one position's starts on several threads, with the answer
// of one thread (dense_pose_search.h, DensePoseSearchConfig::threads).
//
// With one thread the starts are taken in order: each runs abandon_check_round ICP rounds,
// is abandoned when it explains too little of the scene against the best so far, and is
// otherwise refined to the end and scored against the best. Only the abandon decision and
// the score depend on the starts before; the ICP of a start depends on the start alone. So:
//  1. every start's rounds up to the check run side by side (a shared cursor: a thread that
//     loses its core holds back one start, not a share fixed in advance);
//  2. the calling thread then takes the starts in order and decides each as one thread
//     would, while the others finish, ahead of it, the refinements of starts that the best
//     so far would keep. A start the calling thread keeps is finished by whoever claimed it
//     first; while another thread finishes it, the calling thread finishes later starts
//     ahead too. A refinement finished ahead for a start it then abandons is wasted work,
//     never a different answer.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "pcl_gaml/registration/dense_pose_search.h"

namespace pcl_gaml {
namespace registration {

namespace {

// fn(k) for k in [0, n) on `threads` threads (the calling one among them), each taking the
// next k from a shared cursor.
template <typename Fn>
void forEachShared(size_t n, int threads, const Fn& fn) {
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t k; (k = next.fetch_add(1)) < n;) fn(k);
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < threads && static_cast<size_t>(t) < n; ++t) helpers.emplace_back(work);
  work();
  for (std::thread& h : helpers) h.join();
}

}  // namespace

void DensePoseSearch::refineInParallel(const std::vector<Pose>& poses, const std::vector<size_t>& refine,
                                       size_t first, const Cloud& fine, double stop_at,
                                       DensePoseSearchResult& best) const {
  const size_t n = refine.size();
  const int iterations = config_.iterations;
  std::vector<IcpRun> runs(n);
  forEachShared(n, config_.threads, [&](size_t k) {
    runs[k].pose = poses[refine[k]];
    icpRounds(runs[k], fine, iterations, true);
  });

  // `runs` stays as step 1 left it (read by every thread); a finished refinement goes to
  // `refined`, read by the calling thread after seeing its state 2 under the mutex.
  // States: 0 not claimed, 1 being finished, 2 finished.
  std::vector<Pose> refined(n);
  std::vector<int> state(n, 0);
  std::mutex mutex;
  std::condition_variable finished;
  std::atomic<size_t> decided{0};  // the calling thread's position: starts before it need nothing
  std::atomic<double> guess_below{-1.0};  // abandonBelow of the best so far, for the guesses
  std::atomic<bool> stop{false};
  auto claim = [&](size_t k) {
    std::lock_guard<std::mutex> lock(mutex);
    if (state[k] != 0) return false;
    state[k] = 1;
    return true;
  };
  auto finish = [&](size_t k) {
    IcpRun run = runs[k];
    icpRounds(run, fine, iterations, false);
    refined[k] = run.pose;
    {
      std::lock_guard<std::mutex> lock(mutex);
      state[k] = 2;
    }
    finished.notify_all();
  };
  auto ahead = [&] {
    for (size_t k = 1; k < n && !stop.load(); ++k) {
      if (k <= decided.load() || runs[k].finished) continue;
      if (abandonedAtCheck(runs[k], guess_below.load(), fine.size())) continue;  // a guess: the best may change
      if (claim(k)) finish(k);
    }
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < config_.threads; ++t) helpers.emplace_back(ahead);

  for (size_t k = 0; k < n; ++k) {
    decided.store(k);
    if (best.score >= stop_at) break;
    const size_t i = first + refine[k];
    if (abandonedAtCheck(runs[k], abandonBelow(i, best), fine.size())) {
      ++best.abandoned;
      continue;
    }
    if (runs[k].finished) {
      refined[k] = runs[k].pose;
    } else if (claim(k)) {
      finish(k);
    } else {
      // Another thread is finishing it: finish a later start the best so far would keep
      // meanwhile, as the helpers do, and wait only when none is left. (Waiting here was
      // most of this step's time: the helpers finished nearly every kept start.)
      for (;;) {
        {
          std::lock_guard<std::mutex> lock(mutex);
          if (state[k] == 2) break;
        }
        bool worked = false;
        for (size_t j = k + 1; j < n && !worked; ++j) {
          if (runs[j].finished || abandonedAtCheck(runs[j], guess_below.load(), fine.size())) continue;
          if (claim(j)) {
            finish(j);
            worked = true;
          }
        }
        if (!worked) {
          std::unique_lock<std::mutex> lock(mutex);
          finished.wait(lock, [&] { return state[k] == 2; });
          break;
        }
      }
    }
    consider(refined[k], i, best);
    guess_below.store(abandonBelow(i + 1, best));
  }
  stop.store(true);
  for (std::thread& h : helpers) h.join();
}

}  // namespace registration
}  // namespace pcl_gaml
