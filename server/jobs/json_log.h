// One JSON object per line on standard error: a line per request and per job transition, each with a
// timestamp and, for jobs, the job id, so that a log collector can follow a job through the service.
#pragma once

#include <nlohmann/json.hpp>

#include <mutex>
#include <ostream>

namespace flatcut::jobs {

class JsonLog {
 public:
  explicit JsonLog(std::ostream& out) : out_(out) {}
  void write(nlohmann::json line);  // adds "ts" (Unix milliseconds)

 private:
  std::mutex mutex_;
  std::ostream& out_;
};

std::int64_t unix_ms();

}  // namespace flatcut::jobs
