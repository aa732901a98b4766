#include "server/jobs/job.h"

#include <sys/random.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "server/jobs/hex.h"
#include "server/jobs/json_log.h"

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

// Ids are 12 hex digits of the creation time in milliseconds, '-', 16 hex digits from the kernel's
// random source: they sort by age, and one id says nothing of the next (a seeded generator would).
std::string new_job_id(std::int64_t created_at_ms) {
  std::uint64_t random = 0;
  if (::getrandom(&random, sizeof random, 0) != static_cast<ssize_t>(sizeof random)) {
    throw std::runtime_error("the kernel gave no random bytes for a job id");
  }
  std::string id;
  append_hex(id, static_cast<std::uint64_t>(created_at_ms), 12);
  id += '-';
  append_hex(id, random, 16);
  return id;
}

JobRecord new_job_record(const std::string& owner, const std::string& idempotency_key, const std::string& body_digest) {
  JobRecord record;
  record.created_at_ms = unix_ms();
  record.id = new_job_id(record.created_at_ms);
  record.owner = owner;
  record.idempotency_key = idempotency_key;
  record.body_digest = body_digest;
  return record;
}

JobError stopped_during_every_attempt(int attempts) {
  return JobError{ErrorCode::internal_error, "the service stopped during each of the job's " + std::to_string(attempts) +
                                                 " attempts (a crash or a restart), the most it runs a job"};
}

nlohmann::json record_json(const JobRecord& r) {
  nlohmann::json out = {{"id", r.id},
                        {"state", to_string(r.state)},
                        {"progress", r.progress},
                        {"stage", r.stage},
                        {"created_at_ms", r.created_at_ms},
                        {"started_at_ms", r.started_at_ms},
                        {"finished_at_ms", r.finished_at_ms},
                        {"owner", r.owner},
                        {"idempotency_key", r.idempotency_key},
                        {"body_digest", r.body_digest},
                        {"attempts", r.attempts}};
  if (r.error) out["error"] = {{"code", to_string(r.error->code)}, {"detail", r.error->detail}};
  return out;
}

JobRecord record_from(const nlohmann::json& in) {
  JobRecord r;
  r.id = in.at("id").get<std::string>();
  r.state = parse_job_state(in.at("state").get<std::string>()).value();
  r.progress = in.at("progress").get<double>();
  r.stage = in.at("stage").get<std::string>();
  r.created_at_ms = in.at("created_at_ms").get<std::int64_t>();
  r.started_at_ms = in.at("started_at_ms").get<std::int64_t>();
  r.finished_at_ms = in.at("finished_at_ms").get<std::int64_t>();
  r.owner = in.value("owner", std::string());  // stores written before owners had none
  r.idempotency_key = in.at("idempotency_key").get<std::string>();
  r.body_digest = in.at("body_digest").get<std::string>();
  r.attempts = in.at("attempts").get<int>();
  if (in.contains("error")) {
    // A code a later release dropped from the catalog reads as internal-error; the detail keeps its words.
    const std::optional<ErrorCode> code = parse_error_code(in["error"].at("code").get<std::string>());
    r.error = JobError{code.value_or(ErrorCode::internal_error), in["error"].at("detail").get<std::string>()};
  }
  return r;
}

}  // namespace flatcut::jobs
