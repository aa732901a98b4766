// The job queue of one replica: a bounded queue of accepted jobs and a pool of worker threads that
// run them, over a JobStore that holds every job durably. Accepting a job writes it to the store before returning, so
// the 202 that follows is never a promise the store cannot keep; at start the service resumes the
// queued jobs and runs again the ones that were running when it stopped (kill -9 included). Final
// jobs are kept until their results expire.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "server/jobs/job_queue.h"
#include "server/jobs/job_store.h"
#include "server/jobs/json_log.h"

namespace flatcut::jobs {

class JobService : public JobQueue {
 public:
  JobService(JobStore& store, JobRunner runner, ServiceOptions options, JsonLog& log);
  ~JobService();  // stops the workers at once; running jobs stay "running" in the store and run again
  JobService(const JobService&) = delete;
  JobService& operator=(const JobService&) = delete;

  // Loads the store (queued and interrupted jobs go back on the queue) and starts the workers.
  void start();

  Submission submit(const JobInput& input, const std::string& owner, const std::string& idempotency_key,
                    const std::string& body_digest) override;
  std::optional<JobRecord> find(const std::string& id) const override;
  std::vector<JobRecord> list(const std::string& owner, std::optional<JobState> state, std::size_t limit,
                              const std::string& after) const override;
  std::optional<JobRecord> cancel(const std::string& id) override;
  std::optional<std::string> result(const std::string& id, const std::string& kind) const override;
  void keep_result(const std::string& id, const std::string& kind, const std::string& bytes) override;
  JobInput input(const std::string& id) const override;
  // What is still queued stays queued in the store for the next start.
  void drain(std::chrono::milliseconds grace) override;
  bool draining() const override { return draining_.load(); }
  // False after a write the store refused, until a probe (at most one a second, made here) writes
  // again; submissions are refused with 503 meanwhile.
  bool store_writable() override;
  ServiceMetrics metrics() const override;
  // Drops final jobs whose results outlived the TTL (also done by the workers as they go).
  void expire_results();
  const ServiceOptions& options() const override { return options_; }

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
