#include "server/jobs/redis_job_queue.h"

#include <pthread.h>
#include <sys/random.h>
#include <sys/resource.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "server/jobs/hex.h"
#include "server/jobs/job_attempt.h"

namespace flatcut::jobs {

namespace {

const std::string stream = "flatcut:queue";
const std::string group = "workers";

std::string job_key(const std::string& id) { return "flatcut:job:" + id; }
std::string result_key(const std::string& id) { return "flatcut:result:" + id; }
std::string owner_key(const std::string& owner) { return "flatcut:owner:" + owner; }
std::string idempotency_key_of(const std::string& owner, const std::string& key) { return "flatcut:idem:" + owner + '\n' + key; }

std::string default_consumer() {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  std::uint32_t random = 0;
  if (::getrandom(&random, sizeof random, 0) != static_cast<ssize_t>(sizeof random)) random = 0;
  std::string name = std::string(host) + "-" + std::to_string(::getpid()) + "-";
  append_hex(name, random, 8);
  return name;
}

// A transaction's EXEC reply (the pipeline's last): nil when a WATCHed key changed.
bool committed(const std::vector<RedisReply>& replies) {
  const redisReply* exec = replies.back().get();
  if (is_error(exec)) throw StoreUnwritable("the job store answered EXEC: " + text_of(exec), "redis EXEC");
  for (const RedisReply& reply : replies) {
    if (is_error(reply.get())) throw StoreUnwritable("the job store refused a write: " + text_of(reply.get()), "redis MULTI");
  }
  return !is_nil(exec);
}

// The stream entries of an XREADGROUP or XAUTOCLAIM reply: (entry id, job id).
std::vector<std::pair<std::string, std::string>> entries_of(const redisReply* entries) {
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t i = 0; i < size_of(entries); ++i) {
    const redisReply* entry = element(entries, i);
    const redisReply* fields = element(entry, 1);
    std::string job;
    for (std::size_t f = 0; f + 1 < size_of(fields); f += 2) {
      if (text_of(element(fields, f)) == "job") job = text_of(element(fields, f + 1));
    }
    if (size_of(entry) >= 1) out.emplace_back(text_of(element(entry, 0)), job);
  }
  return out;
}

// Writes `bytes` to `path` so that a reader sees the whole file or none: a temporary, fsynced, renamed.
void write_whole_file(const std::filesystem::path& path, const std::string& bytes) {
  const std::filesystem::path temporary = path.string() + ".partial";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw StoreUnwritable("the shared results folder cannot be written (disk full?)", temporary.string());
  }
  const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  if (fd >= 0) ::close(fd);
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (!synced || error) throw StoreUnwritable("the shared results folder cannot be written", path.string());
}

// WATCHes `key` and reads it in one round trip: the read, for a MULTI ... EXEC that follows.
RedisReply watch_and_read(RedisConnection& redis, const std::string& key, const std::vector<std::string>& read) {
  const std::vector<RedisReply> replies = redis.pipeline({{"WATCH", key}, read});
  for (const RedisReply& reply : replies) {
    if (is_error(reply.get())) throw StoreUnwritable("the job store answered " + read.front() + ": " + text_of(reply.get()), "redis " + read.front());
  }
  return replies.back();
}

}  // namespace

RedisJobQueue::RedisJobQueue(RedisAddress address, JobRunner runner, ServiceOptions options, RedisQueueOptions redis_options, JsonLog& log)
    : pool_(std::move(address), std::chrono::milliseconds(2000)),
      runner_(std::move(runner)),
      options_(options),
      redis_options_(std::move(redis_options)),
      log_(log),
      consumer_(redis_options_.consumer.empty() ? default_consumer() : redis_options_.consumer) {
  for (JobState state : {JobState::succeeded, JobState::failed, JobState::cancelled}) finished_here_[to_string(state)] = 0;
}

RedisJobQueue::~RedisJobQueue() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
  if (heartbeat_.joinable()) heartbeat_.join();
}

void RedisJobQueue::start() {
  if (!redis_options_.results_dir.empty()) std::filesystem::create_directories(redis_options_.results_dir);
  try {
    const RedisPool::Lease redis = pool_.lease();
    create_group(*redis);
  } catch (const StoreUnwritable& error) {  // the workers create it once Redis answers
    reachable_.store(false);
    log_.write({{"event", "store-error"}, {"detail", error.what()}, {"where", error.where()}});
  }
  log_.write({{"event", "start"}, {"store", "redis://" + pool_.address().text()}, {"consumer", consumer_}});
  heartbeat_ = std::thread([this] { heartbeat(); });
  for (int i = 0; i < options_.workers; ++i) workers_.emplace_back([this] { work(); });
}

void RedisJobQueue::create_group(RedisConnection& redis) {
  try {
    // From the stream's start: entries added before the group (a Redis that lost the group) still run.
    redis.command({"XGROUP", "CREATE", stream, group, "0", "MKSTREAM"});
  } catch (const StoreUnwritable& error) {
    if (std::string(error.what()).find("BUSYGROUP") == std::string::npos) throw;
  }
}

RedisJobQueue::Submission RedisJobQueue::submit(const JobInput& input, const std::string& owner, const std::string& idempotency_key,
                                                const std::string& body_digest) {
  if (draining_) throw SubmitRefused(Refusal::shutting_down, "the service is shutting down");
  const RedisPool::Lease redis = pool_.lease();
  const std::string slot = idempotency_key.empty() ? std::string() : idempotency_key_of(owner, idempotency_key);
  for (;;) {
    if (!slot.empty()) {
      const std::string first = text_of(watch_and_read(*redis, slot, {"GET", slot}).get());
      if (!first.empty()) {
        const RedisReply stored = redis->command({"HGET", job_key(first), "record"});
        if (!is_nil(stored.get())) {
          redis->command({"UNWATCH"});
          const JobRecord record = record_from(nlohmann::json::parse(text_of(stored.get())));
          if (record.body_digest != body_digest) {
            throw SubmitRefused(Refusal::key_reused, "Idempotency-Key '" + idempotency_key + "' was used for another request (job " + record.id + ")");
          }
          return {record, true};
        }
      }  // no job under the key, or its job expired: the key is free
    }
    // Entries not yet acknowledged, less those a worker has taken: the jobs waiting in every replica's queue.
    const std::vector<RedisReply> depth = redis->pipeline({{"XLEN", stream}, {"XPENDING", stream, group}});
    const long long waiting = integer_of(depth[0].get()) - (is_error(depth[1].get()) ? 0 : integer_of(element(depth[1].get(), 0)));
    if (waiting >= static_cast<long long>(options_.queue_max)) {
      if (!slot.empty()) redis->command({"UNWATCH"});
      throw SubmitRefused(Refusal::queue_full, "the queue holds " + std::to_string(waiting) + " jobs, its limit");
    }
    const JobRecord record = new_job_record(owner, idempotency_key, body_digest);
    std::vector<std::vector<std::string>> transaction = {
        {"MULTI"},
        {"HSET", job_key(record.id), "record", record_json(record).dump(), "content_type", input.content_type, "query",
         nlohmann::json(input.query).dump(), "body", input.body, "runner", "", "cancel", ""},
        {"ZADD", owner_key(owner), std::to_string(record.created_at_ms), record.id},
        // The index forgets what expired long ago (a job's keys expire by themselves, its place here not).
        {"ZREMRANGEBYSCORE", owner_key(owner), "-inf", "(" + std::to_string(record.created_at_ms - index_horizon_ms())}};
    if (!slot.empty()) transaction.push_back({"SET", slot, record.id});
    transaction.push_back({"XADD", stream, "*", "job", record.id});
    transaction.push_back({"EXEC"});
    if (committed(redis->pipeline(transaction))) {
      log_transition(record);
      return {record, false};
    }
    // Another request took the key meanwhile: look again, and answer with its job.
  }
}

std::optional<JobRecord> RedisJobQueue::find(const std::string& id) const {
  const RedisPool::Lease redis = pool_.lease();
  const RedisReply stored = redis->command({"HGET", job_key(id), "record"});
  if (is_nil(stored.get())) return std::nullopt;
  return record_from(nlohmann::json::parse(text_of(stored.get())));
}

std::vector<JobRecord> RedisJobQueue::list(const std::string& owner, std::optional<JobState> state, std::size_t limit,
                                           const std::string& after) const {
  const RedisPool::Lease redis = pool_.lease();
  std::vector<JobRecord> page;
  // By creation time, and ids of the same millisecond by their text, as Redis orders equal scores: the
  // order of the ids.
  std::string from = after.empty() ? "-inf" : std::to_string(created_at_of_id(after).value_or(0));
  std::string last_seen = after;
  while (page.size() < limit) {
    const RedisReply ids = redis->command({"ZRANGEBYSCORE", owner_key(owner), from, "+inf", "LIMIT", "0", "200"});
    std::vector<std::string> batch;
    for (std::size_t i = 0; i < size_of(ids.get()); ++i) {
      std::string id = text_of(element(ids.get(), i));
      if (last_seen.empty() || id > last_seen) batch.push_back(std::move(id));
    }
    if (batch.empty()) break;
    std::vector<std::vector<std::string>> reads;
    for (const std::string& id : batch) reads.push_back({"HGET", job_key(id), "record"});
    const std::vector<RedisReply> records = redis->pipeline(reads);
    for (std::size_t i = 0; i < records.size() && page.size() < limit; ++i) {
      if (is_nil(records[i].get())) {  // expired: its key is gone, so its place in the index goes too
        redis->command({"ZREM", owner_key(owner), batch[i]});
        continue;
      }
      JobRecord record = record_from(nlohmann::json::parse(text_of(records[i].get())));
      if (!state || record.state == *state) page.push_back(std::move(record));
    }
    last_seen = batch.back();
    from = std::to_string(created_at_of_id(last_seen).value_or(0));
  }
  return page;
}

std::optional<JobRecord> RedisJobQueue::cancel(const std::string& id) {
  const RedisPool::Lease redis = pool_.lease();
  for (;;) {
    const RedisReply stored = watch_and_read(*redis, job_key(id), {"HGET", job_key(id), "record"});
    if (is_nil(stored.get())) {
      redis->command({"UNWATCH"});
      return std::nullopt;
    }
    JobRecord record = record_from(nlohmann::json::parse(text_of(stored.get())));
    if (record.state == JobState::running) {
      // The replica running it reads the flag within half a second and stops the job at its next stage.
      redis->command({"UNWATCH"});
      redis->command({"HSET", job_key(id), "cancel", "1"});
      return record;
    }
    if (record.state != JobState::queued) {
      redis->command({"UNWATCH"});
      return record;
    }
    record.state = JobState::cancelled;
    record.stage = "cancelled";
    record.finished_at_ms = unix_ms();
    const std::string ttl = std::to_string(options_.result_ttl.count());
    std::vector<std::vector<std::string>> transaction = {{"MULTI"}, {"HSET", job_key(id), "record", record_json(record).dump()},
                                                         {"EXPIRE", job_key(id), ttl}};
    if (!record.idempotency_key.empty()) transaction.push_back({"EXPIRE", idempotency_key_of(record.owner, record.idempotency_key), ttl});
    transaction.push_back({"EXEC"});
    // Its stream entry stays until a worker takes it, sees the job final and acknowledges it.
    if (committed(redis->pipeline(transaction))) {
      log_transition(record);
      return record;
    }
  }
}

std::optional<std::string> RedisJobQueue::result(const std::string& id, const std::string& kind) const {
  const RedisPool::Lease redis = pool_.lease();
  const RedisReply fields = redis->command({"HMGET", result_key(id), kind, "file:" + kind});
  if (!is_nil(element(fields.get(), 0))) return text_of(element(fields.get(), 0));
  if (is_nil(element(fields.get(), 1))) return std::nullopt;
  std::ifstream in(redis_options_.results_dir / text_of(element(fields.get(), 1)), std::ios::binary);
  if (!in) return std::nullopt;  // expired from the shared folder meanwhile
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void RedisJobQueue::keep_result(const std::string& id, const std::string& kind, const std::string& bytes) {
  const RedisPool::Lease redis = pool_.lease();
  // Only while the results are kept, so that the file keeps their expiry and outlives them by nothing.
  redis->command({"EVAL", "if redis.call('EXISTS', KEYS[1]) == 1 then redis.call('HSET', KEYS[1], ARGV[1], ARGV[2]) end", "1",
                  result_key(id), kind, bytes});
}

JobInput RedisJobQueue::input(const std::string& id) const {
  const RedisPool::Lease redis = pool_.lease();
  const RedisReply fields = redis->command({"HMGET", job_key(id), "content_type", "query", "body"});
  if (is_nil(element(fields.get(), 2))) throw std::runtime_error("the job store holds no input of job " + id);
  JobInput input;
  input.content_type = text_of(element(fields.get(), 0));
  input.query = nlohmann::json::parse(text_of(element(fields.get(), 1))).get<std::map<std::string, std::string>>();
  input.body = text_of(element(fields.get(), 2));
  return input;
}

void RedisJobQueue::drain(std::chrono::milliseconds grace) {
  draining_ = true;
  std::unique_lock lock(mutex_);
  wake_.wait_for(lock, grace, [this] { return running_.empty(); });
}

bool RedisJobQueue::store_writable() {
  const std::lock_guard probing(probe_mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (now - last_probe_ < std::chrono::seconds(1)) return reachable_.load();
  last_probe_ = now;
  try {
    const RedisPool::Lease redis = pool_.lease();
    redis->command({"PING"});
    if (!reachable_.exchange(true)) log_.write({{"event", "store-writable"}});
  } catch (const StoreUnwritable&) {
    reachable_.store(false);
  }
  return reachable_.load();
}

ServiceMetrics RedisJobQueue::metrics() const {
  ServiceMetrics m;
  {
    const std::lock_guard lock(mutex_);
    m.shared = true;
    m.running = running_.size();
    m.stage_seconds = stage_seconds_;
    m.finished_here = finished_here_;
    m.claimed_here = claimed_here_;
  }
  try {
    const RedisPool::Lease redis = pool_.lease();
    const std::vector<RedisReply> depth = redis->pipeline({{"XLEN", stream}, {"XPENDING", stream, group}});
    const long long pending = is_error(depth[1].get()) ? 0 : integer_of(element(depth[1].get(), 0));
    m.queue_depth = static_cast<std::size_t>(std::max(0LL, integer_of(depth[0].get()) - pending));
    m.jobs_by_state["queued"] = m.queue_depth;
    m.jobs_by_state["running"] = static_cast<std::size_t>(pending);
  } catch (const StoreUnwritable&) {  // this replica's own figures still answer
  }
  return m;
}

void RedisJobQueue::work() {
  ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 10);  // as JobService's workers, below the HTTP threads
  ::pthread_setname_np(::pthread_self(), "flatcut-worker");
  std::unique_ptr<RedisConnection> redis;
  auto next_claim = std::chrono::steady_clock::now();
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      if (stopping_) return;
      if (draining_) {
        wake_.wait_for(lock, std::chrono::seconds(1), [this] { return stopping_; });
        continue;
      }
    }
    try {
      // Longer than the blocking read's second, so that a read that waits is no failure.
      if (!redis || redis->broken()) redis = std::make_unique<RedisConnection>(pool_.address(), std::chrono::milliseconds(5000));
      if (const std::optional<Taken> taken = take(*redis, next_claim)) run(*redis, *taken);
    } catch (const StoreUnwritable& error) {
      reachable_.store(false);
      log_.write({{"event", "store-error"}, {"detail", error.what()}, {"where", error.where()}});
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, std::chrono::seconds(1), [this] { return stopping_; });
    }
  }
}

std::optional<RedisJobQueue::Taken> RedisJobQueue::take(RedisConnection& redis, std::chrono::steady_clock::time_point& next_claim) {
  // First an entry whose replica stopped heartbeating (looked for as often as a heartbeat beats), then
  // a new one, waiting up to a second.
  if (std::chrono::steady_clock::now() >= next_claim) {
    next_claim = std::chrono::steady_clock::now() + heartbeat_interval();
    const RedisReply claimed = [&] {
      try {
        return redis.command({"XAUTOCLAIM", stream, group, consumer_, std::to_string(redis_options_.claim_idle.count()), "0-0", "COUNT", "1"});
      } catch (const StoreUnwritable& error) {
        if (std::string(error.what()).find("NOGROUP") == std::string::npos) throw;
        create_group(redis);  // Redis lost the stream (restarted without its AOF): the group comes back
        return RedisReply();
      }
    }();
    for (const auto& [entry, id] : entries_of(element(claimed.get(), 1))) {
      {
        const std::lock_guard lock(mutex_);
        ++claimed_here_;
      }
      log_.write({{"event", "job-claimed"}, {"id", id}, {"entry", entry}, {"consumer", consumer_}});
      next_claim = std::chrono::steady_clock::now();  // there may be more
      return Taken{entry, id, true};
    }
  }
  const RedisReply read = redis.command({"XREADGROUP", "GROUP", group, consumer_, "COUNT", "1", "BLOCK", "1000", "STREAMS", stream, ">"});
  for (const auto& [entry, id] : entries_of(element(element(read.get(), 0), 1))) return Taken{entry, id, false};
  return std::nullopt;
}

void RedisJobQueue::acknowledge(RedisConnection& redis, const std::string& entry) {
  redis.pipeline({{"XACK", stream, group, entry}, {"XDEL", stream, entry}});
}

bool RedisJobQueue::begin(RedisConnection& redis, const Taken& taken, std::string& token) {
  for (;;) {
    const RedisReply fields = watch_and_read(redis, job_key(taken.id), {"HMGET", job_key(taken.id), "record", "cancel", "runner"});
    if (is_nil(element(fields.get(), 0))) {  // expired, or never whole
      redis.command({"UNWATCH"});
      acknowledge(redis, taken.entry);
      return false;
    }
    JobRecord record = record_from(nlohmann::json::parse(text_of(element(fields.get(), 0))));
    if (is_final(record.state)) {  // cancelled while queued, or finished by an attempt that lost its heartbeat
      redis.command({"UNWATCH"});
      acknowledge(redis, taken.entry);
      return false;
    }
    if (record.attempts >= options_.max_attempts) {
      // Every attempt ended with its replica (a crash the job causes would otherwise go round the replicas for good).
      record.state = JobState::failed;
      record.stage = "failed";
      record.finished_at_ms = unix_ms();
      record.error = stopped_during_every_attempt(record.attempts);
      redis.command({"UNWATCH"});
      if (finish(taken.id, text_of(element(fields.get(), 2)), taken.entry, record, nullptr)) log_transition(record);
      return false;
    }
    record.state = JobState::running;
    record.stage = "starting";
    record.progress = 0.0;
    record.started_at_ms = unix_ms();
    ++record.attempts;
    token = consumer_ + "/" + taken.entry + "/" + std::to_string(record.attempts);
    const std::vector<RedisReply> replies =
        redis.pipeline({{"MULTI"}, {"HSET", job_key(taken.id), "record", record_json(record).dump(), "runner", token}, {"EXEC"}});
    if (!committed(replies)) continue;  // cancelled meanwhile: look again
    const std::lock_guard lock(mutex_);
    running_[taken.id] = Running{taken.entry, token, record, text_of(element(fields.get(), 1)) == "1", false, false};
    log_transition(record);
    return true;
  }
}

void RedisJobQueue::run(RedisConnection& redis, const Taken& taken) {
  std::string token;
  if (!begin(redis, taken, token)) return;
  const std::string& id = taken.id;
  AttemptEnd end = run_attempt(
      runner_,
      [this, &id] {
        JobInput job_input = input(id);
        job_input.job_id = id;
        return job_input;
      },
      [this, &id](std::string_view stage, double fraction) {
        const std::lock_guard lock(mutex_);
        Running& job = running_.at(id);
        job.progressed = job.progressed || job.record.stage != stage || job.record.progress != fraction;
        job.record.stage = std::string(stage);
        job.record.progress = fraction;
      },
      [this, &id] {
        const std::lock_guard lock(mutex_);
        const Running& job = running_.at(id);
        return job.cancel_requested || job.lost || stopping_;
      },
      options_.job_timeout);
  // Nothing to write when stopping, when another replica has the job, or when its input could not be
  // read (the entry stays pending, and is taken over once Redis answers).
  bool abandoned = end.unreadable.has_value();
  JobRecord record;
  {
    const std::lock_guard lock(mutex_);
    const Running& job = running_.at(id);
    if (end.stopped && (job.lost || (stopping_ && !job.cancel_requested))) abandoned = true;
    record = job.record;
    if (end.outcome) add_stage_times(stage_seconds_, *end.outcome);
  }
  if (abandoned && !record_lost(id)) hand_over(taken.entry);
  if (!abandoned) {
    record.state = end.state;
    record.stage = to_string(end.state);
    if (end.state == JobState::succeeded) record.progress = 1.0;
    record.finished_at_ms = unix_ms();
    record.error = std::move(end.error);
    // Redis down: try again each second, for as long as this attempt holds the job.
    for (;;) {
      try {
        if (finish(id, token, taken.entry, record, end.outcome ? &end.outcome->files : nullptr)) log_transition(record);
        break;
      } catch (const StoreUnwritable& failure) {
        reachable_.store(false);
        log_.write({{"event", "store-error"}, {"id", id}, {"detail", failure.what()}, {"where", failure.where()}});
        std::unique_lock lock(mutex_);
        if (wake_.wait_for(lock, std::chrono::seconds(1), [this] { return stopping_; })) break;
      }
    }
  }
  {
    const std::lock_guard lock(mutex_);
    running_.erase(id);
  }
  wake_.notify_all();
}

bool RedisJobQueue::finish(const std::string& id, const std::string& token, const std::string& entry, const JobRecord& record,
                           const ResultFiles* files) {
  // Large results go to the shared folder first: a crash between leaves a file that expires unread.
  std::vector<std::string> result_fields = {"HSET", result_key(id)};
  if (files) {
    for (const auto& [kind, bytes] : *files) {
      if (!redis_options_.results_dir.empty() && bytes.size() > redis_options_.large_result_bytes) {
        const std::string name = id + "." + kind;
        write_whole_file(redis_options_.results_dir / name, bytes);
        result_fields.insert(result_fields.end(), {"file:" + kind, name});
      } else {
        result_fields.insert(result_fields.end(), {kind, bytes});
      }
    }
  }
  const RedisPool::Lease redis = pool_.lease();
  for (;;) {
    if (text_of(watch_and_read(*redis, job_key(id), {"HGET", job_key(id), "runner"}).get()) != token) {
      // Another replica took the job over (this one's heartbeat stopped long enough): its attempt writes it.
      redis->command({"UNWATCH"});
      log_.write({{"event", "job-lost"}, {"id", id}, {"consumer", consumer_}});
      return false;
    }
    const std::string ttl = std::to_string(options_.result_ttl.count());
    std::vector<std::vector<std::string>> transaction = {{"MULTI"}, {"HSET", job_key(id), "record", record_json(record).dump(), "runner", ""}};
    if (result_fields.size() > 2) transaction.push_back(result_fields);
    transaction.push_back({"EXPIRE", job_key(id), ttl});
    if (result_fields.size() > 2) transaction.push_back({"EXPIRE", result_key(id), ttl});
    if (!record.idempotency_key.empty()) transaction.push_back({"EXPIRE", idempotency_key_of(record.owner, record.idempotency_key), ttl});
    transaction.push_back({"XACK", stream, group, entry});
    transaction.push_back({"XDEL", stream, entry});
    transaction.push_back({"EXEC"});
    if (committed(redis->pipeline(transaction))) break;
    // The job's hash changed (a cancel request): look again.
  }
  const std::lock_guard lock(mutex_);
  ++finished_here_[to_string(record.state)];
  return true;
}

std::int64_t RedisJobQueue::index_horizon_ms() const {
  // The result lifetime, and a week for the job to wait and run before it.
  return std::chrono::duration_cast<std::chrono::milliseconds>(options_.result_ttl + std::chrono::hours(24 * 7)).count();
}

bool RedisJobQueue::record_lost(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  return running_.at(id).lost;
}

void RedisJobQueue::hand_over(const std::string& entry) {
  // A replica stopping before its job ends: the entry is made as idle as a dead replica's, so that
  // another replica takes it at its next look instead of after claim_idle.
  try {
    const RedisPool::Lease redis = pool_.lease();
    redis->command({"XCLAIM", stream, group, consumer_, "0", entry, "IDLE", std::to_string(redis_options_.claim_idle.count()), "JUSTID"});
  } catch (const StoreUnwritable&) {  // Redis down: the entry is taken over after claim_idle all the same
  }
}

std::chrono::milliseconds RedisJobQueue::heartbeat_interval() const {
  // Four beats in each claim_idle: one late beat never lets another replica take a job that still runs.
  return std::max(std::chrono::milliseconds(50), redis_options_.claim_idle / 4);
}

void RedisJobQueue::heartbeat() {
  ::pthread_setname_np(::pthread_self(), "flatcut-beat");
  // Progress and cancel requests are passed on twice a second; the beat itself comes less often.
  const auto tick = std::min(std::chrono::milliseconds(500), heartbeat_interval());
  auto last_cleanup = std::chrono::steady_clock::now();
  auto next_beat = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, tick, [this] { return stopping_; })) {
    lock.unlock();
    const bool beat = std::chrono::steady_clock::now() >= next_beat;
    if (beat) next_beat = std::chrono::steady_clock::now() + heartbeat_interval();
    try {
      const RedisPool::Lease redis = pool_.lease();
      heartbeat_once(*redis, beat);
    } catch (const StoreUnwritable& error) {
      reachable_.store(false);
      log_.write({{"event", "store-error"}, {"detail", error.what()}, {"where", error.where()}});
    }
    if (std::chrono::steady_clock::now() - last_cleanup > std::chrono::minutes(1)) {
      last_cleanup = std::chrono::steady_clock::now();
      remove_expired_result_files();
    }
    lock.lock();
  }
}

void RedisJobQueue::heartbeat_once(RedisConnection& redis, bool beat) {
  std::vector<std::pair<std::string, Running>> jobs;
  {
    const std::lock_guard lock(mutex_);
    jobs.assign(running_.begin(), running_.end());
  }
  for (const auto& [id, job] : jobs) {
    const RedisReply fields = watch_and_read(redis, job_key(id), {"HMGET", job_key(id), "runner", "cancel"});
    const bool ours = text_of(element(fields.get(), 0)) == job.token;
    const bool cancel = text_of(element(fields.get(), 1)) == "1";
    if (ours && (beat || job.progressed)) {
      // XCLAIM by its own consumer resets the entry's idle time; the record shows the stage reached.
      std::vector<std::vector<std::string>> transaction = {{"MULTI"}, {"HSET", job_key(id), "record", record_json(job.record).dump()}};
      if (beat) transaction.push_back({"XCLAIM", stream, group, consumer_, "0", job.entry, "JUSTID"});
      transaction.push_back({"EXEC"});
      committed(redis.pipeline(transaction));
    } else {
      redis.command({"UNWATCH"});
    }
    const std::lock_guard lock(mutex_);
    const auto it = running_.find(id);
    if (it == running_.end() || it->second.token != job.token) continue;  // ended meanwhile
    it->second.lost = !ours;
    it->second.cancel_requested = it->second.cancel_requested || cancel;
    if (it->second.record.stage == job.record.stage && it->second.record.progress == job.record.progress) it->second.progressed = false;
  }
}

void RedisJobQueue::remove_expired_result_files() {
  if (redis_options_.results_dir.empty()) return;
  // A file outlives its job's keys by at most a minute; one whose keys are gone is never read again.
  const auto oldest = std::filesystem::file_time_type::clock::now() - options_.result_ttl;
  std::error_code error;
  for (const auto& file : std::filesystem::directory_iterator(redis_options_.results_dir, error)) {
    std::error_code ignored;
    if (file.last_write_time(ignored) < oldest) std::filesystem::remove(file.path(), ignored);
  }
}

void RedisJobQueue::log_transition(const JobRecord& record) {
  nlohmann::json line = {{"event", "job"}, {"id", record.id}, {"state", to_string(record.state)}, {"attempts", record.attempts}};
  if (record.error) line["error"] = to_string(record.error->code);
  log_.write(line);
}

}  // namespace flatcut::jobs
