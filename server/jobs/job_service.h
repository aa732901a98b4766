// The job queue: a bounded queue of accepted jobs and a pool of worker threads that run them, over a
// JobStore that holds every job durably. Accepting a job writes it to the store before returning, so
// the 202 that follows is never a promise the store cannot keep; at start the service resumes the
// queued jobs and runs again the ones that were running when it stopped (kill -9 included). Final
// jobs are kept until their results expire.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "core/pipeline/job_control.h"
#include "server/jobs/job_store.h"
#include "server/jobs/json_log.h"

namespace flatcut::jobs {

struct RunOutcome {
  ResultFiles files;
  std::map<std::string, double> stage_ms;  // "load", "curvature", "cut", "flatten", "render"
};

// Runs one job from its input: parse, cut, flatten, render. Throws flatcut::Error for a job that
// cannot succeed (its code and message become the job's error) and JobStopped when the control asks.
using JobRunner = std::function<RunOutcome(const JobInput& input, const JobControl& control)>;

struct ServiceOptions {
  int workers = 2;
  std::size_t queue_max = 1000;
  std::chrono::seconds job_timeout{300};
  std::chrono::seconds result_ttl{86400};
  int max_attempts = 3;  // runs of a job the service stopped during; then it fails instead of running again
};

struct ServiceMetrics {
  std::map<std::string, std::size_t> jobs_by_state;
  std::size_t queue_depth = 0;
  std::size_t running = 0;
  std::map<std::string, std::pair<double, std::uint64_t>> stage_seconds;  // stage -> (sum, count)
  std::size_t store_damage = 0;  // damaged stretches the store skipped at start (torn tails aside)
};

// Why a submission was refused: the API turns these into 429, 422 and 503.
enum class Refusal { queue_full, key_reused, shutting_down };
class SubmitRefused : public std::runtime_error {
 public:
  SubmitRefused(Refusal why, const std::string& detail) : std::runtime_error(detail), why_(why) {}
  Refusal why() const { return why_; }

 private:
  Refusal why_;
};

class JobService {
 public:
  JobService(JobStore& store, JobRunner runner, ServiceOptions options, JsonLog& log);
  ~JobService();  // stops the workers at once; running jobs stay "running" in the store and run again
  JobService(const JobService&) = delete;
  JobService& operator=(const JobService&) = delete;

  // Loads the store (queued and interrupted jobs go back on the queue) and starts the workers.
  void start();

  struct Submission {
    JobRecord record;
    bool existing = false;  // an idempotent retry: the first job, unchanged
  };
  // owner: the record's (a digest of the caller's API key, or empty); an Idempotency-Key is the
  // owner's own. body_digest: of the whole request, so that the same key with another body is refused.
  Submission submit(const JobInput& input, const std::string& owner, const std::string& idempotency_key, const std::string& body_digest);

  std::optional<JobRecord> find(const std::string& id) const;
  // The owner's jobs created after the job `after` (if given), oldest first, at most `limit`.
  std::vector<JobRecord> list(const std::string& owner, std::optional<JobState> state, std::size_t limit, const std::string& after) const;
  // Queued: cancelled at once. Running: asked to stop at its next stage. Final: returned as it is.
  std::optional<JobRecord> cancel(const std::string& id);
  std::optional<std::string> result(const std::string& id, const std::string& kind) const;
  // A file made from a finished job after it finished, kept with its results (JobStore::keep_result).
  // Throws StoreUnwritable when the store cannot write.
  void keep_result(const std::string& id, const std::string& kind, const std::string& bytes);
  // The job's input as it was submitted; throws std::runtime_error when the store lost it.
  JobInput input(const std::string& id) const;

  // Stops taking jobs from the queue and refuses new ones, then waits up to `grace` for the running
  // ones. What is still queued stays queued in the store for the next start.
  void drain(std::chrono::milliseconds grace);
  bool draining() const { return draining_.load(); }
  // Whether the store writes: false after a write it refused, until a probe (at most one a second,
  // made here) writes again. /readyz answers 503 meanwhile, and submissions are refused with 503.
  bool store_writable();
  ServiceMetrics metrics() const;
  // Drops final jobs whose results outlived the TTL (also done by the workers as they go).
  void expire_results();
  const ServiceOptions& options() const { return options_; }

 private:
  struct Entry {
    JobRecord record;
    bool cancel_requested = false;
  };
  void work();
  void run(const std::string& id);
  void wait_for_storage(const std::string& id, const StoreUnwritable& error);
  // Writes the final record (with the outputs of a job that succeeded) and hands it to the committer;
  // the worker goes on to its next job without waiting for the flush.
  void finish(const std::string& id, JobState state, std::optional<JobError> error, const ResultFiles* files = nullptr);
  // Flushes the store for every final record written since its last flush, then publishes them: a
  // job reads as final only once that is durable, and one flush serves the jobs of all workers.
  void commit();
  void log_transition(const JobRecord& record);
  static std::string new_id(std::int64_t created_at_ms);

  JobStore& store_;
  JobRunner runner_;
  ServiceOptions options_;
  JsonLog& log_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::map<std::string, Entry> jobs_;
  std::map<std::string, std::string> by_key_;  // idempotency_slot(owner, key) -> job id
  std::size_t store_damage_ = 0;
  std::size_t accepting_ = 0;                  // submissions being written to the store
  std::set<std::string> accepting_keys_;       // and their idempotency keys
  std::condition_variable settled_;            // a submission finished writing
  std::deque<std::string> queue_;
  std::size_t running_ = 0;
  std::map<std::string, std::pair<double, std::uint64_t>> stage_seconds_;
  std::atomic<bool> draining_{false};
  std::atomic<bool> store_writable_{true};
  std::mutex probe_mutex_;
  std::chrono::steady_clock::time_point last_probe_;
  std::atomic<std::int64_t> last_expiry_ms_{0};
  bool stopping_ = false;
  std::vector<std::thread> workers_;
  std::vector<JobRecord> uncommitted_;  // final records written, not yet flushed
  std::condition_variable commit_wake_;
  bool workers_stopped_ = false;  // the committer ends once they are and nothing is left to commit
  std::thread committer_;
};

}  // namespace flatcut::jobs
