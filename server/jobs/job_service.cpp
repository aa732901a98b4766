#include "server/jobs/job_service.h"

#include <pthread.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <exception>
#include <stdexcept>

#include "core/platform/heap_policy.h"
#include "server/jobs/job_attempt.h"

namespace flatcut::jobs {

namespace {

// Idempotency keys are each owner's own: two API keys may use the same one for different jobs.
std::string idempotency_slot(const std::string& owner, const std::string& key) { return owner + '\n' + key; }

}  // namespace

JobService::JobService(JobStore& store, JobRunner runner, ServiceOptions options, JsonLog& log)
    : store_(store), runner_(std::move(runner)), options_(options), log_(log) {}

JobService::~JobService() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;  // running jobs stop at their next stage and stay "running" in the store, to re-run
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
  {
    const std::lock_guard lock(mutex_);
    workers_stopped_ = true;
  }
  commit_wake_.notify_all();
  if (committer_.joinable()) committer_.join();
}

void JobService::start() {
  std::vector<JobRecord> records = store_.load_all();
  // A full disk must not keep the service from starting: a record that cannot be rewritten now keeps
  // its new state in memory, and the store's older one leads to the same state at the next start.
  const auto update_if_possible = [this](const JobRecord& record) {
    try {
      store_.update(record);
    } catch (const StoreUnwritable& error) {
      store_writable_.store(false);
      log_.write({{"event", "store-error"}, {"id", record.id}, {"detail", error.what()}, {"where", error.where()}});
    }
  };
  for (const StoreDamage& damage : store_.damage()) {
    log_.write({{"event", "store-damage"}, {"segment", damage.where}, {"offset", damage.offset}, {"bytes", damage.bytes},
                {"reason", damage.reason}, {"torn_tail", damage.torn_tail}});
    if (!damage.torn_tail) ++store_damage_;
  }
  std::sort(records.begin(), records.end(), [](const JobRecord& a, const JobRecord& b) { return a.id < b.id; });
  {
    const std::lock_guard lock(mutex_);
    for (JobRecord& record : records) {
      if (record.state == JobState::running && record.attempts >= options_.max_attempts) {
        // Every attempt ended with the service (a crash it causes would otherwise loop for good).
        record.state = JobState::failed;
        record.stage = "failed";
        record.finished_at_ms = unix_ms();
        record.error = stopped_during_every_attempt(record.attempts);
        update_if_possible(record);
        log_transition(record);
      } else if (record.state == JobState::running) {
        // It was running when the service stopped: run it again (jobs are deterministic).
        record.state = JobState::queued;
        record.stage = "requeued";
        record.progress = 0.0;
        update_if_possible(record);
        log_.write({{"event", "job"}, {"id", record.id}, {"state", "queued"}, {"stage", "requeued"}});
      }
      if (record.state == JobState::queued) queue_.push_back(record.id);
      if (!record.idempotency_key.empty()) by_key_[idempotency_slot(record.owner, record.idempotency_key)] = record.id;
      jobs_[record.id] = Entry{record, false};
    }
  }
  log_.write({{"event", "start"}, {"jobs", records.size()}, {"queued", queue_.size()}});
  committer_ = std::thread([this] { commit(); });
  for (int i = 0; i < options_.workers; ++i) workers_.emplace_back([this] { work(); });
}

JobService::Submission JobService::submit(const JobInput& input, const std::string& owner, const std::string& idempotency_key,
                                          const std::string& body_digest) {
  const std::string slot = idempotency_slot(owner, idempotency_key);
  std::unique_lock lock(mutex_);
  if (!idempotency_key.empty()) {
    // A retry racing the first request waits for it to be written, then gets its job.
    settled_.wait(lock, [&] { return !accepting_keys_.count(slot); });
    const auto known = by_key_.find(slot);
    if (known != by_key_.end()) {
      const JobRecord& first = jobs_.at(known->second).record;
      if (first.body_digest != body_digest) {
        throw SubmitRefused(Refusal::key_reused, "Idempotency-Key '" + idempotency_key + "' was used for another request (job " + first.id + ")");
      }
      return {first, true};
    }
  }
  if (draining_) throw SubmitRefused(Refusal::shutting_down, "the service is shutting down");
  if (queue_.size() + accepting_ >= options_.queue_max) {
    throw SubmitRefused(Refusal::queue_full, "the queue holds " + std::to_string(queue_.size() + accepting_) + " jobs, its limit");
  }
  const JobRecord record = new_job_record(owner, idempotency_key, body_digest);
  ++accepting_;
  if (!idempotency_key.empty()) accepting_keys_.insert(slot);
  lock.unlock();
  // Durable before anyone hears of it, and outside the lock: flushing takes a millisecond or more,
  // and workers and status requests need the lock meanwhile.
  std::exception_ptr failure;
  try {
    store_.create(record, input);
  } catch (...) {
    failure = std::current_exception();
  }
  lock.lock();
  --accepting_;
  accepting_keys_.erase(slot);
  if (!failure) {
    jobs_[record.id] = Entry{record, false};
    if (!idempotency_key.empty()) by_key_[slot] = record.id;
    queue_.push_back(record.id);
  }
  lock.unlock();
  settled_.notify_all();
  if (failure) {
    try {
      std::rethrow_exception(failure);
    } catch (const StoreUnwritable&) {
      store_writable_.store(false);  // /readyz says so until a probe writes again
      throw;
    }
  }
  wake_.notify_one();
  log_transition(record);
  return {record, false};
}

std::optional<JobRecord> JobService::find(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  return it->second.record;
}

std::vector<JobRecord> JobService::list(const std::string& owner, std::optional<JobState> state, std::size_t limit,
                                        const std::string& after) const {
  const std::lock_guard lock(mutex_);
  std::vector<JobRecord> page;
  for (auto it = after.empty() ? jobs_.begin() : jobs_.upper_bound(after); it != jobs_.end() && page.size() < limit; ++it) {
    const JobRecord& record = it->second.record;
    if (record.owner == owner && (!state || record.state == *state)) page.push_back(record);
  }
  return page;
}

std::optional<JobRecord> JobService::cancel(const std::string& id) {
  std::unique_lock lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  Entry& entry = it->second;
  if (entry.record.state == JobState::running) {
    entry.cancel_requested = true;
    return entry.record;
  }
  if (entry.record.state != JobState::queued) return entry.record;
  queue_.erase(std::remove(queue_.begin(), queue_.end(), id), queue_.end());
  entry.record.state = JobState::cancelled;
  entry.record.stage = "cancelled";
  entry.record.finished_at_ms = unix_ms();
  store_.update(entry.record);
  const JobRecord record = entry.record;
  lock.unlock();
  log_transition(record);
  return record;
}

std::optional<std::string> JobService::result(const std::string& id, const std::string& kind) const {
  return store_.result(id, kind);
}

void JobService::keep_result(const std::string& id, const std::string& kind, const std::string& bytes) {
  store_.keep_result(id, kind, bytes);
}

JobInput JobService::input(const std::string& id) const { return store_.input(id); }

void JobService::work() {
  // Workers are batch work; the threads answering HTTP requests are not. A lower priority lets a status
  // request preempt a running job instead of waiting out its time slice.
  ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 10);
  ::pthread_setname_np(::pthread_self(), "flatcut-worker");  // as top -H and perf show it
  for (;;) {
    if (!store_writable()) {  // nothing could be kept: wait for the disk, probing once a second
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, std::chrono::seconds(1), [this] { return stopping_; });
      if (stopping_) return;
      continue;
    }
    std::string id;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || (!draining_ && !queue_.empty()); });
      if (stopping_) return;
      id = queue_.front();
      queue_.pop_front();
      ++running_;
    }
    run(id);
    bool out_of_work = false;
    {
      const std::lock_guard lock(mutex_);
      --running_;
      out_of_work = running_ == 0 && queue_.empty();
    }
    idle_.notify_all();
    expire_results();
    if (out_of_work) release_freed_memory();
  }
}

void JobService::run(const std::string& id) {
  JobRecord record;
  {
    const std::lock_guard lock(mutex_);
    Entry& entry = jobs_.at(id);
    entry.record.state = JobState::running;
    entry.record.stage = "starting";
    entry.record.started_at_ms = unix_ms();
    ++entry.record.attempts;
    record = entry.record;
  }
  try {
    // Not durable: lost in a crash, the job is simply queued at the next start and runs again.
    store_.update(record, false);
  } catch (const StoreUnwritable& error) {
    wait_for_storage(id, error);
    return;
  }
  log_transition(record);
  AttemptEnd end = run_attempt(
      runner_,
      [this, &id] {
        JobInput input = store_.input(id);
        input.job_id = id;
        return input;
      },
      [this, &id](std::string_view stage, double fraction) {
        const std::lock_guard lock(mutex_);
        JobRecord& r = jobs_.at(id).record;
        r.stage = std::string(stage);
        r.progress = fraction;
      },
      [this, &id] {
        const std::lock_guard lock(mutex_);
        return jobs_.at(id).cancel_requested || stopping_;
      },
      options_.job_timeout);
  if (end.unreadable) {
    wait_for_storage(id, *end.unreadable);
    return;
  }
  if (end.stopped) {
    const std::lock_guard lock(mutex_);
    // Stopped by a shutdown: it stays "running" in the store, and the next start runs it again.
    if (stopping_ && !jobs_.at(id).cancel_requested) return;
  }
  if (end.outcome) {
    const std::lock_guard lock(mutex_);
    add_stage_times(stage_seconds_, *end.outcome);
  }
  try {
    finish(id, end.state, std::move(end.error), end.outcome ? &end.outcome->files : nullptr);
  } catch (const StoreUnwritable& failure) {
    wait_for_storage(id, failure);
  }
}

// The store refused the job's progress or its result: the job goes back to the end of the queue, to
// run again (it is deterministic) once the store writes. A job the service accepted is never failed
// for the store's own faults.
void JobService::wait_for_storage(const std::string& id, const StoreUnwritable& error) {
  store_writable_.store(false);
  log_.write({{"event", "store-error"}, {"id", id}, {"detail", error.what()}, {"where", error.where()}});
  const std::lock_guard lock(mutex_);
  JobRecord& record = jobs_.at(id).record;
  record.state = JobState::queued;
  record.stage = "waiting-for-storage";
  record.progress = 0.0;
  // Not an attempt the service stopped during: it must not bring the job nearer max_attempts.
  if (record.attempts > 0) --record.attempts;
  queue_.push_back(id);
}

bool JobService::store_writable() {
  if (store_writable_.load()) return true;
  const std::lock_guard probing(probe_mutex_);
  if (store_writable_.load()) return true;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_probe_ < std::chrono::seconds(1)) return false;  // at most one probe a second
  last_probe_ = now;
  try {
    store_.check_writable();
  } catch (const StoreUnwritable&) {
    return false;
  }
  store_writable_.store(true);
  log_.write({{"event", "store-writable"}});
  wake_.notify_all();
  return true;
}

void JobService::finish(const std::string& id, JobState state, std::optional<JobError> error, const ResultFiles* files) {
  JobRecord record;
  {
    const std::lock_guard lock(mutex_);
    record = jobs_.at(id).record;
  }
  record.state = state;
  record.stage = to_string(state);
  if (state == JobState::succeeded) record.progress = 1.0;
  record.finished_at_ms = unix_ms();
  record.error = std::move(error);
  if (files) {
    store_.finish(record, *files, false);
  } else {
    store_.update(record, false);
  }
  {
    const std::lock_guard lock(mutex_);
    uncommitted_.push_back(std::move(record));
  }
  commit_wake_.notify_one();
}

void JobService::commit() {
  ::pthread_setname_np(::pthread_self(), "flatcut-commit");
  std::unique_lock lock(mutex_);
  for (;;) {
    commit_wake_.wait(lock, [this] { return workers_stopped_ || !uncommitted_.empty(); });
    if (uncommitted_.empty()) return;
    std::vector<JobRecord> batch;
    batch.swap(uncommitted_);
    lock.unlock();
    try {
      store_.sync();
    } catch (const std::exception& error) {
      // The disk refused: nothing is published, and the flush is tried again in a second.
      log_.write({{"event", "store-error"}, {"detail", error.what()}});
      std::this_thread::sleep_for(std::chrono::seconds(1));
      lock.lock();
      uncommitted_.insert(uncommitted_.begin(), batch.begin(), batch.end());
      continue;
    }
    lock.lock();
    for (const JobRecord& record : batch) jobs_.at(record.id).record = record;
    lock.unlock();
    for (const JobRecord& record : batch) log_transition(record);
    lock.lock();
  }
}

void JobService::log_transition(const JobRecord& record) {
  nlohmann::json line = {{"event", "job"}, {"id", record.id}, {"state", to_string(record.state)}, {"attempts", record.attempts}};
  if (record.error) line["error"] = to_string(record.error->code);
  log_.write(line);
}

void JobService::drain(std::chrono::milliseconds grace) {
  draining_ = true;
  std::unique_lock lock(mutex_);
  idle_.wait_for(lock, grace, [this] { return running_ == 0; });
}

void JobService::expire_results() {
  const std::int64_t now = unix_ms();
  // A pass looks at every job under the lock: once a second is enough.
  std::int64_t last = last_expiry_ms_.load();
  if (now - last < 1000 || !last_expiry_ms_.compare_exchange_strong(last, now)) return;
  const std::int64_t ttl_ms = std::chrono::duration_cast<std::chrono::milliseconds>(options_.result_ttl).count();
  std::vector<std::string> expired;
  {
    const std::lock_guard lock(mutex_);
    for (auto it = jobs_.begin(); it != jobs_.end();) {
      const JobRecord& r = it->second.record;
      if (is_final(r.state) && r.finished_at_ms + ttl_ms <= now) {
        if (!r.idempotency_key.empty()) by_key_.erase(idempotency_slot(r.owner, r.idempotency_key));
        expired.push_back(it->first);
        it = jobs_.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (const std::string& id : expired) store_.remove(id);
}

ServiceMetrics JobService::metrics() const {
  const std::lock_guard lock(mutex_);
  ServiceMetrics m;
  for (JobState state : {JobState::queued, JobState::running, JobState::succeeded, JobState::failed, JobState::cancelled}) {
    m.jobs_by_state[to_string(state)] = 0;
  }
  for (const auto& [id, entry] : jobs_) ++m.jobs_by_state[to_string(entry.record.state)];
  m.queue_depth = queue_.size();
  m.running = running_;
  m.stage_seconds = stage_seconds_;
  m.store_damage = store_damage_;
  return m;
}

}  // namespace flatcut::jobs
