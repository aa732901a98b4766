#include "server/jobs/json_log.h"

#include <chrono>

namespace flatcut::jobs {

std::int64_t unix_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void JsonLog::write(nlohmann::json line) {
  line["ts"] = unix_ms();
  // The newline goes with the line: on unbuffered stderr each insertion is a write(2) of its own.
  const std::string text = line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + '\n';
  const std::lock_guard lock(mutex_);
  out_ << text;
  out_.flush();
}

}  // namespace flatcut::jobs
