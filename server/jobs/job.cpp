#include "server/jobs/job.h"

namespace flatcut::jobs {

const char* to_string(JobState state) {
  switch (state) {
    case JobState::queued: return "queued";
    case JobState::running: return "running";
    case JobState::succeeded: return "succeeded";
    case JobState::failed: return "failed";
    case JobState::cancelled: return "cancelled";
  }
  return "unknown";
}

std::optional<JobState> parse_job_state(std::string_view name) {
  for (JobState state : {JobState::queued, JobState::running, JobState::succeeded, JobState::failed, JobState::cancelled}) {
    if (name == to_string(state)) return state;
  }
  return std::nullopt;
}

std::optional<std::int64_t> created_at_of_id(const std::string& id) {
  if (id.size() != 29 || id[12] != '-') return std::nullopt;
  std::int64_t created = 0;
  for (std::size_t i = 0; i < id.size(); ++i) {
    if (i == 12) continue;
    const char c = id[i];
    const int digit = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
    if (digit < 0) return std::nullopt;
    if (i < 12) created = created * 16 + digit;
  }
  return created;
}

}  // namespace flatcut::jobs
