#pragma once
// A progress bar with ETA on a terminal; one plain line per 10% when stderr is a log file.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace gaml_cli {

class ProgressPrinter {
 public:
  /// `what` names the command in log lines, `unit` the things counted ("scenes").
  ProgressPrinter(std::string what, std::string unit)
      : what_(std::move(what)), unit_(std::move(unit)), tty_(isatty(fileno(stderr)) != 0),
        start_(std::chrono::steady_clock::now()) {}

  /// A resumed job: `done` units were finished before this run, so they do not count towards
  /// the rate the ETA is computed from.
  void resumeFrom(int done) { first_ = done; }

  /// Thread-safe. `extra` is appended (e.g. "loss 0.42").
  void operator()(int done, int total, const std::string& extra = "") {
    std::lock_guard<std::mutex> lock(mutex_);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = done > first_ ? elapsed * (total - done) / (done - first_) : 0.0;
    if (tty_) {
      const int width = 30, filled = total > 0 ? width * done / total : width;
      std::fprintf(stderr, "\r[%s%s] %d/%d %s  %.0fs elapsed  ETA %.0fs  %s ", std::string(filled, '#').c_str(),
                   std::string(width - filled, '.').c_str(), done, total, unit_.c_str(), elapsed, eta, extra.c_str());
      if (done == total) std::fprintf(stderr, "\n");
    } else if (total > 0 && (done == total || done * 10 / total != (done - 1) * 10 / total)) {
      std::fprintf(stderr, "%s: %d/%d %s, %.0fs elapsed, ETA %.0fs %s\n", what_.c_str(), done, total, unit_.c_str(),
                   elapsed, eta, extra.c_str());
    }
  }

 private:
  std::string what_, unit_;
  bool tty_;
  int first_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace gaml_cli
