// How a caller watches and stops a running job: the pipeline reports each stage (and each flip-cut
// round) as it starts, and stops there once asked, by throwing JobStopped.
#pragma once

#include <functional>
#include <string_view>

#include "core/errors.h"

namespace flatcut {

class JobStopped : public Error {
 public:
  JobStopped() : Error(ErrorCode::job_stopped, "the job was stopped at its next stage, as asked") {}
};

struct JobControl {
  // Called at each checkpoint with the stage's name ("cut", "flatten", "remove-flips", "split-overlaps",
  // "layout") and the job's estimated fraction done, in [0, 1]. May be empty.
  std::function<void(std::string_view stage, double fraction)> on_progress;
  // Polled at each checkpoint; true stops the job. May be empty.
  std::function<bool()> stop_requested;

  void checkpoint(std::string_view stage, double fraction) const {
    if (stop_requested && stop_requested()) throw JobStopped();
    if (on_progress) on_progress(stage, fraction);
  }
};

}  // namespace flatcut
