// One attempt at a job, as both queues (JobService, RedisJobQueue) run it: the runner on the job's
// input, stopped at its next stage once the queue asks or the job's time limit has passed, and how
// the attempt ended. What a stop means (a cancel, a shutdown, a job another replica took over) and
// where the final state is written are the queue's.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "server/jobs/job_queue.h"

namespace flatcut::jobs {

struct AttemptEnd {
  JobState state = JobState::failed;  // succeeded, failed (with `error`), or cancelled
  std::optional<JobError> error;
  std::optional<RunOutcome> outcome;  // when succeeded: the result files and the stages' times
  // The job stopped at a checkpoint: by the time limit (failed, deadline-exceeded) or because `stop`
  // said so (cancelled, unless the queue knows it was a shutdown or a takeover, and abandons it).
  bool stopped = false;
  // The input could not be read from the store: no verdict on the job, which must run again.
  std::optional<StoreUnwritable> unreadable;
};

// read_input: the job's input (may throw StoreUnwritable); on_progress: each checkpoint's stage and
// share done; stop: whether the queue wants the job stopped.
AttemptEnd run_attempt(const JobRunner& runner, const std::function<JobInput()>& read_input,
                       std::function<void(std::string_view, double)> on_progress, std::function<bool()> stop,
                       std::chrono::seconds time_limit);

// Adds an outcome's stage times to per-stage totals (sum in seconds, count), as /metrics reports them.
void add_stage_times(std::map<std::string, std::pair<double, std::uint64_t>>& totals, const RunOutcome& outcome);

}  // namespace flatcut::jobs
