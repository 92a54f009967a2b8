#include "progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace acsmesh::cli {

ProgressBar::ProgressBar(bool enabled) : active_(enabled && isatty(STDERR_FILENO) == 1) {}

ProgressBar::~ProgressBar() {
  finish();
}

void ProgressBar::update(const std::string& stage, double fraction) {
  if (!active_) return;
  const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0);
  if (stage != stage_) {
    if (!stage_.empty()) {
      last_percent_ = 99;
      update(stage_, 1.0);
      std::fputc('\n', stderr);
    }
    stage_ = stage;
    last_percent_ = -1;
  }
  if (percent == last_percent_) return;  // redraw only when the figure changes
  last_percent_ = percent;
  constexpr int kWidth = 30;
  const int filled = percent * kWidth / 100;
  std::fprintf(stderr, "\r%-14s [%.*s%.*s] %3d%%", stage_.c_str(), filled,
               "##############################", kWidth - filled, "..............................",
               percent);
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!active_ || stage_.empty()) return;
  update(stage_, 1.0);
  std::fputc('\n', stderr);
  stage_.clear();
}

}  // namespace acsmesh::cli
