#pragma once

// Progress of a long stage on stderr: a redrawn bar when stderr is a terminal, plain lines
// (about every 10%) otherwise, so logs of batch runs stay readable. Thread-safe.

#include <mutex>
#include <string>

namespace vfa::experiments {

class ProgressReporter {
 public:
  /// `label` names the stage; `total` is the number of items (>= 0).
  ProgressReporter(std::string label, int total);
  ~ProgressReporter();  ///< Ends the bar's line if one was drawn.
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// One more item done (any thread).
  void Tick();

 private:
  std::mutex mutex_;
  std::string label_;
  int total_ = 0;
  int done_ = 0;
  int report_every_ = 1;
  bool terminal_ = false;
  bool drawn_ = false;
};

}  // namespace vfa::experiments
