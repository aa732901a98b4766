// Where jobs live between requests and across restarts. Every call returns once its change is durable,
// or throws StoreUnwritable when it cannot be written,
// so that the service can acknowledge a job (202) only after it is safe. An interface, so that a shared
// store (Redis, say) can serve several replicas later; FileJobStore is the one there is.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "server/jobs/job.h"

namespace flatcut::jobs {

// A finished job's outputs by kind: "json" and "pb" when it finishes, the pattern files ("svg", "obj",
// "dxf", ...) when first asked for.
using ResultFiles = std::map<std::string, std::string>;

// What the store found damaged when it opened, and skipped: one stretch of a segment (or its like).
struct StoreDamage {
  std::string where;          // the segment file's name
  std::uint64_t offset = 0;   // of the first byte skipped
  std::uint64_t bytes = 0;    // skipped, up to the next whole entry
  std::string reason;
  bool torn_tail = false;     // a segment's end with no whole entry: what a crash while appending leaves,
                              // never acknowledged, so not a loss
};

// The store could not write (disk full, an I/O error). what() is for clients and names no path;
// where() says which file and call, for the log.
class StoreUnwritable : public std::runtime_error {
 public:
  StoreUnwritable(const std::string& detail, std::string where) : std::runtime_error(detail), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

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
  // An output made after the job finished (a pattern file rendered when first asked for), kept beside
  // the others. Not durable (a crash may lose it, and it is rendered again); a job no longer kept (it
  // expired meanwhile) keeps nothing.
  virtual void keep_result(const std::string& id, const std::string& kind, const std::string& bytes) = 0;
  virtual std::optional<std::string> result(const std::string& id, const std::string& kind) const = 0;
  virtual JobInput input(const std::string& id) const = 0;
  // Every job kept; drops what a crash left half-written. A job that lost its final record to damage
  // comes back as its last whole record has it; a succeeded job that lost a result comes back queued,
  // to run again; a job that lost what it still needs (its input) comes back failed, saying so.
  virtual std::vector<JobRecord> load_all() = 0;
  virtual void remove(const std::string& id) = 0;
  // Writes and flushes an entry that changes nothing, as large as a small job's; throws StoreUnwritable
  // if the store cannot.
  virtual void check_writable() = 0;
  // The damaged stretches skipped when the store was opened, for the log and /metrics.
  virtual std::vector<StoreDamage> damage() const { return {}; }
};

}  // namespace flatcut::jobs
