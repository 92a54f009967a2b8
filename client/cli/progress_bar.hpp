#pragma once
// ProgressBar: one line per pipeline stage on a terminal ("remesh    [#####.....]  50%"),
// redrawn in place; silent when stderr is not a terminal, so logs and pipes stay clean.

#include <string>

namespace acsmesh::cli {

class ProgressBar {
 public:
  // enabled = false never prints (e.g. --quiet); otherwise prints only to a terminal.
  explicit ProgressBar(bool enabled);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Shows stage at fraction (0..1); a new stage name ends the previous stage's line.
  void update(const std::string& stage, double fraction);
  // Completes the current line.
  void finish();

 private:
  bool active_ = false;
  std::string stage_;
  int last_percent_ = -1;
};

}  // namespace acsmesh::cli
