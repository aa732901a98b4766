#include "server/jobs/job_attempt.h"

namespace flatcut::jobs {

AttemptEnd run_attempt(const JobRunner& runner, const std::function<JobInput()>& read_input,
                       std::function<void(std::string_view, double)> on_progress, std::function<bool()> stop,
                       std::chrono::seconds time_limit) {
  AttemptEnd end;
  const auto deadline = std::chrono::steady_clock::now() + time_limit;
  bool timed_out = false;
  JobControl control;
  control.on_progress = std::move(on_progress);
  control.stop_requested = [&] {
    if (std::chrono::steady_clock::now() > deadline) return timed_out = true;
    return stop();
  };
  try {
    end.outcome = runner(read_input(), control);
    end.state = JobState::succeeded;
  } catch (const JobStopped&) {
    end.stopped = true;
    if (timed_out) {
      end.error = JobError{ErrorCode::deadline_exceeded, "the job ran past its limit of " + std::to_string(time_limit.count()) + " s"};
    } else {
      end.state = JobState::cancelled;
    }
  } catch (const StoreUnwritable& failure) {
    end.unreadable = failure;
  } catch (const Error& failure) {
    end.error = JobError{failure.code(), failure.what()};
  } catch (const std::exception& failure) {
    end.error = JobError{ErrorCode::internal_error, failure.what()};
  }
  return end;
}

void add_stage_times(std::map<std::string, std::pair<double, std::uint64_t>>& totals, const RunOutcome& outcome) {
  for (const auto& [stage, ms] : outcome.stage_ms) {
    auto& [sum, count] = totals[stage];
    sum += ms / 1000.0;
    ++count;
  }
}

}  // namespace flatcut::jobs
