// The job queue that several replicas share, on Redis (FLATCUT_STORE=redis://HOST:PORT/DB).
//
// Keys (all under "flatcut:"):
//   job:ID      hash: record (the JSON record), content_type, query, body (the input as submitted),
//               runner (the token of the attempt running it, "" when none), cancel ("1": asked to stop)
//   result:ID   hash: one field per output kind ("json", "pb", pattern files), or "file:KIND" naming a
//               file in the shared results folder for results over its threshold
//   owner:OWNER sorted set of the owner's job ids, scored by creation time (so ordered as the ids)
//   idem:OWNER\nKEY  the job id of an Idempotency-Key
//   queue       the Stream every replica reads in the consumer group "workers"
// A job is written (record, input, stream entry) in one MULTI/EXEC, so a 202 follows only a write Redis
// has made durable as its AOF is set to. A worker takes an entry with XREADGROUP, acknowledges it (XACK,
// XDEL) in the transaction that writes the final record and the results, with the key expiry as the
// result lifetime; while it runs, a heartbeat re-claims the entry (XCLAIM JUSTID resets its idle time).
// An entry idle longer than claim_idle belongs to a replica that stopped: another takes it (XAUTOCLAIM)
// and runs the job again (jobs are deterministic), its attempts counted. Each attempt writes its token
// to `runner`; only the attempt whose token is there may write the final state, so a job succeeds once.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "server/jobs/job_queue.h"
#include "server/jobs/json_log.h"
#include "server/jobs/redis_client.h"

namespace flatcut::jobs {

struct RedisQueueOptions {
  // A running job whose replica has not heartbeated for this long is taken over by another replica.
  std::chrono::milliseconds claim_idle{30000};
  // Results larger than `large_result_bytes` are written here (a volume every replica mounts) and
  // Redis keeps their names; empty: every result in Redis.
  std::filesystem::path results_dir;
  std::size_t large_result_bytes = 8u << 20;
  std::string consumer;  // this replica's name in the consumer group; empty: host, pid and random digits
};

class RedisJobQueue : public JobQueue {
 public:
  RedisJobQueue(RedisAddress address, JobRunner runner, ServiceOptions options, RedisQueueOptions redis_options, JsonLog& log);
  ~RedisJobQueue() override;  // stops at once; jobs running here are taken over by another replica
  RedisJobQueue(const RedisJobQueue&) = delete;
  RedisJobQueue& operator=(const RedisJobQueue&) = delete;

  // Starts the workers and the heartbeat; Redis need not be up yet (they wait for it).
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
  // Jobs still running after `grace` are left to another replica (or this one's next start).
  void drain(std::chrono::milliseconds grace) override;
  bool draining() const override { return draining_.load(); }
  // Whether Redis answers (a PING at most once a second).
  bool store_writable() override;
  ServiceMetrics metrics() const override;
  const ServiceOptions& options() const override { return options_; }
  const std::string& consumer() const { return consumer_; }

 private:
  // A job this replica runs, as the heartbeat sees it.
  struct Running {
    std::string entry;  // the stream entry's id
    std::string token;  // this attempt's, in the job's `runner` field
    JobRecord record;   // with the stage and progress the job reports
    bool cancel_requested = false;
    bool lost = false;  // another replica took the job over: this attempt's outcome is dropped
    bool progressed = false;  // a stage or progress the job's hash does not show yet
  };
  struct Taken {
    std::string entry;
    std::string id;
    bool claimed = false;  // from a replica that stopped heartbeating
  };
  void work();
  std::optional<Taken> take(RedisConnection& redis, std::chrono::steady_clock::time_point& next_claim);
  std::chrono::milliseconds heartbeat_interval() const;
  // How far back the owners' indexes keep ids, by creation time.
  std::int64_t index_horizon_ms() const;
  bool record_lost(const std::string& id) const;
  // Lets another replica take a job this one abandons as it stops.
  void hand_over(const std::string& entry);
  // Marks the job running under a new token; false: nothing to run (final, gone, or failed for its
  // attempts), the entry acknowledged.
  bool begin(RedisConnection& redis, const Taken& taken, std::string& token);
  void run(RedisConnection& redis, const Taken& taken);
  // Writes the final record and results and acknowledges the entry in one transaction, if the job's
  // runner is still `token`; false if another attempt holds the job.
  bool finish(const std::string& id, const std::string& token, const std::string& entry, const JobRecord& record, const ResultFiles* files);
  void heartbeat();
  // Passes each running job's progress on, reads its cancel flag and whether it is still this
  // replica's, and with `beat` resets its entry's idle time.
  void heartbeat_once(RedisConnection& redis, bool beat);
  void remove_expired_result_files();
  void create_group(RedisConnection& redis);
  void acknowledge(RedisConnection& redis, const std::string& entry);
  void log_transition(const JobRecord& record);

  mutable RedisPool pool_;  // lent to const readers too: a lease changes no job
  JobRunner runner_;
  ServiceOptions options_;
  RedisQueueOptions redis_options_;
  JsonLog& log_;
  std::string consumer_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;  // stopping, draining, a job ended
  std::map<std::string, Running> running_;  // by job id
  std::map<std::string, std::pair<double, std::uint64_t>> stage_seconds_;
  std::map<std::string, std::uint64_t> finished_here_;
  std::uint64_t claimed_here_ = 0;
  bool stopping_ = false;
  std::atomic<bool> draining_{false};
  std::atomic<bool> reachable_{true};
  std::mutex probe_mutex_;
  std::chrono::steady_clock::time_point last_probe_{};
  std::vector<std::thread> workers_;
  std::thread heartbeat_;
};

}  // namespace flatcut::jobs
