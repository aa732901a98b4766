// Where jobs live between requests and across restarts. Every call returns once its change is durable,
// so that the service can acknowledge a job (202) only after it is safe. An interface, so that a shared
// store (Redis, say) can serve several replicas later; FileJobStore is the one there is.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "server/jobs/job.h"

namespace flatcut::jobs {

// A finished job's outputs by kind: "json", "pb", "svg", "obj", "dxf".
using ResultFiles = std::map<std::string, std::string>;

class JobStore {
 public:
  virtual ~JobStore() = default;
  virtual void create(const JobRecord& record, const JobInput& input) = 0;
  // durable = false: the change may be lost in a crash, for changes whose loss is harmless (a job
  // marked running that is lost comes back queued and runs again).
  virtual void update(const JobRecord& record, bool durable = true) = 0;
  // A job that succeeded: its outputs and its final record, written together (durable as update()).
  virtual void finish(const JobRecord& record, const ResultFiles& files, bool durable = true) = 0;
  // Makes every change written so far durable, the ones written with durable = false included.
  virtual void sync() = 0;
  virtual std::optional<std::string> result(const std::string& id, const std::string& kind) const = 0;
  virtual JobInput input(const std::string& id) const = 0;
  virtual std::vector<JobRecord> load_all() = 0;  // every job kept; drops what a crash left half-written
  virtual void remove(const std::string& id) = 0;
};

}  // namespace flatcut::jobs
