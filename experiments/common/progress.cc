#include "common/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <utility>

namespace vfa::experiments {

ProgressReporter::ProgressReporter(std::string label, int total)
    : label_(std::move(label)),
      total_(std::max(total, 0)),
      report_every_(std::max(1, total / 10)),
      terminal_(isatty(fileno(stderr)) == 1) {}

ProgressReporter::~ProgressReporter() {
  if (drawn_) std::fputc('\n', stderr);
}

void ProgressReporter::Tick() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? kWidth * std::min(done_, total_) / total_ : kWidth;
    std::fprintf(stderr, "\r  %s [%s%s] %d/%d", label_.c_str(), std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(), done_, total_);
    std::fflush(stderr);
    drawn_ = true;
  } else if (done_ % report_every_ == 0 || done_ == total_) {
    std::fprintf(stderr, "  %s: %d/%d\n", label_.c_str(), done_, total_);
  }
}

}  // namespace vfa::experiments
