// A job as the service keeps it: what was asked (verbatim, so that a restarted server parses it again
// exactly as the first time) and how far it got.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "core/errors.h"

namespace flatcut::jobs {

enum class JobState { queued, running, succeeded, failed, cancelled };

const char* to_string(JobState state);
std::optional<JobState> parse_job_state(std::string_view name);
// The creation time an id carries (ids start with it), so that an unknown id can be told "expired"
// (410) from "never existed" (404) without keeping tombstones; nullopt if it is not an id's shape.
std::optional<std::int64_t> created_at_of_id(const std::string& id);

inline bool is_final(JobState state) { return state != JobState::queued && state != JobState::running; }

struct JobInput {
  std::string content_type;                  // media type of the body, parameters stripped
  std::map<std::string, std::string> query;  // the request's query parameters
  std::string body;
  std::string job_id{};                      // set by the service when it runs a queued job (not stored)
};

struct JobError {
  ErrorCode code;
  std::string detail;
};

struct JobRecord {
  std::string id;
  JobState state = JobState::queued;
  double progress = 0.0;             // 0..1
  std::string stage = "queued";
  std::int64_t created_at_ms = 0;    // Unix time in milliseconds
  std::int64_t started_at_ms = 0;    // 0: not yet
  std::int64_t finished_at_ms = 0;   // 0: not yet
  std::optional<JobError> error;     // failed jobs
  std::string owner;                 // who made it: a digest of its API key; empty without keys
  std::string idempotency_key;       // empty: none given; each owner has keys of its own
  std::string body_digest;           // of the request, to tell a retry from another request
  int attempts = 0;                  // times started; above 1 after a restart re-ran it
};

// A new job's id: its creation time and 64 random bits (ids sort by age; one says nothing of the next).
std::string new_job_id(std::int64_t created_at_ms);
// The record of a job accepted now: queued, with a new id.
JobRecord new_job_record(const std::string& owner, const std::string& idempotency_key, const std::string& body_digest);

// The error of a job the service stopped during (a crash, a kill, a restart) on each of its attempts,
// the most it runs one: a job that crashes the service must not loop for good.
JobError stopped_during_every_attempt(int attempts);

// A record as the stores keep it, and back; record_from throws nlohmann::json's exceptions (and
// std::bad_optional_access for an unknown state) on a record that is not one.
nlohmann::json record_json(const JobRecord& record);
JobRecord record_from(const nlohmann::json& stored);

}  // namespace flatcut::jobs
