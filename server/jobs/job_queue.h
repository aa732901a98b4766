// What the API asks of the service's jobs, whichever store holds them: JobService keeps them in one
// replica's data folder (FileJobStore), RedisJobQueue in a Redis that several replicas share. Both
// accept a job only once it is durable, run it on worker threads (the JobRunner), and keep final jobs
// and their results until the result lifetime ends.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/pipeline/job_control.h"
#include "server/jobs/job.h"
#include "server/jobs/job_store.h"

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
  // The file store: every job it keeps, by state. Redis: the shared queue's "queued" (waiting for a
  // worker of any replica) and "running" (taken by one, not yet acknowledged).
  std::map<std::string, std::size_t> jobs_by_state;
  std::size_t queue_depth = 0;   // jobs waiting for a worker (Redis: of any replica)
  std::size_t running = 0;       // this replica's workers running a job
  std::map<std::string, std::pair<double, std::uint64_t>> stage_seconds;  // stage -> (sum, count)
  std::size_t store_damage = 0;  // damaged stretches the store skipped at start (torn tails aside)
  // A queue that replicas share (Redis): the final states this replica wrote, and the jobs it took over
  // from a replica that stopped heartbeating.
  bool shared = false;
  std::map<std::string, std::uint64_t> finished_here;
  std::uint64_t claimed_here = 0;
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

// Every call may throw StoreUnwritable when the store cannot be written or reached; the API answers
// 503 with Retry-After.
class JobQueue {
 public:
  virtual ~JobQueue() = default;

  struct Submission {
    JobRecord record;
    bool existing = false;  // an idempotent retry: the first job, unchanged
  };
  // owner: the record's (a digest of the caller's API key, or empty); an Idempotency-Key is the
  // owner's own. body_digest: of the whole request, so that the same key with another body is refused.
  virtual Submission submit(const JobInput& input, const std::string& owner, const std::string& idempotency_key,
                            const std::string& body_digest) = 0;
  virtual std::optional<JobRecord> find(const std::string& id) const = 0;
  // The owner's jobs created after the job `after` (if given), oldest first, at most `limit`.
  virtual std::vector<JobRecord> list(const std::string& owner, std::optional<JobState> state, std::size_t limit,
                                      const std::string& after) const = 0;
  // Queued: cancelled at once. Running: asked to stop at its next stage. Final: returned as it is.
  virtual std::optional<JobRecord> cancel(const std::string& id) = 0;
  virtual std::optional<std::string> result(const std::string& id, const std::string& kind) const = 0;
  // A file made from a finished job after it finished, kept with its results (JobStore::keep_result).
  virtual void keep_result(const std::string& id, const std::string& kind, const std::string& bytes) = 0;
  // The job's input as it was submitted; throws std::runtime_error when the store lost it.
  virtual JobInput input(const std::string& id) const = 0;
  // Stops taking jobs and refuses new ones, then waits up to `grace` for the running ones. What is
  // still queued stays queued in the store.
  virtual void drain(std::chrono::milliseconds grace) = 0;
  virtual bool draining() const = 0;
  // Whether the store takes jobs now; /readyz answers 503 while it does not.
  virtual bool store_writable() = 0;
  virtual ServiceMetrics metrics() const = 0;
  virtual const ServiceOptions& options() const = 0;
};

}  // namespace flatcut::jobs
