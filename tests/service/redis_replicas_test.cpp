// Three real flatcutd replicas on one real redis-server (Debian's, on loopback, AOF on), the job queue
// they share (server/jobs/redis_job_queue): 200 jobs submitted round-robin, one replica killed with -9
// while it runs a job, Redis killed with -9 and started again from its AOF, idempotent retries through
// different replicas, cancelling through a replica that does not run the job, and results over the
// threshold on the shared folder.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "redis_process.h"
#include "server_process.h"
#include "service_calls.h"
#include "temporary_folder.h"

namespace flatcut {
namespace {

using testing::call;
using testing::HeldJobs;
using testing::patch_json;
using testing::read_file;
using testing::RedisProcess;
using testing::Reply;
using testing::ServerProcess;
using testing::submit;
using testing::TemporaryFolder;
using testing::wait_for;
using testing::wait_for_status;
using testing::wait_until_held;

// A replica's flags: the shared store, one worker, and a job taken over after 2 s without a heartbeat.
std::vector<std::string> replica_flags(const RedisProcess& redis, std::vector<std::string> more = {}) {
  std::vector<std::string> flags = {"--store", redis.url(), "--workers", "1", "--claim-idle-s", "2", "--list-jobs", "1"};
  flags.insert(flags.end(), more.begin(), more.end());
  return flags;
}

// How often each job reached each final state in the replicas' logs: every accepted job must reach
// exactly one, once, whichever replicas ran it.
std::map<std::string, std::vector<std::string>> final_states_logged(const std::vector<const ServerProcess*>& replicas) {
  std::map<std::string, std::vector<std::string>> states;
  for (const ServerProcess* replica : replicas) {
    std::istringstream lines(replica->log());
    for (std::string line; std::getline(lines, line);) {
      const nlohmann::json event = nlohmann::json::parse(line, nullptr, false);
      if (!event.is_object() || event.value("event", "") != "job") continue;
      const std::string state = event.value("state", "");
      if (state == "succeeded" || state == "failed" || state == "cancelled") states[event["id"]].push_back(state);
    }
  }
  return states;
}

double metric(const ServerProcess& replica, const std::string& name) {
  std::istringstream lines(call(replica, "GET", "/metrics").body);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(name + " ", 0) == 0) return std::stod(line.substr(name.size() + 1));
  }
  return -1;
}

// The job a replica's log says it started last, or "" before it starts one.
std::string job_started_by(const ServerProcess& replica) {
  std::string id;
  std::istringstream lines(replica.log());
  for (std::string line; std::getline(lines, line);) {
    const nlohmann::json event = nlohmann::json::parse(line, nullptr, false);
    if (event.is_object() && event.value("event", "") == "job" && event.value("state", "") == "running") id = event["id"];
  }
  return id;
}

TEST(RedisReplicas, TwoHundredJobsRoundRobinAndAReplicaKilledMidJob) {
  const TemporaryFolder folder("redis-load");
  RedisProcess redis(std::filesystem::path(folder) / "redis");
  const HeldJobs held(std::filesystem::path(folder) / "hold");  // the first replica's job waits for its kill
  auto doomed = std::make_unique<ServerProcess>(std::filesystem::path(folder) / "r0", held.flags(replica_flags(redis)));
  ServerProcess second(std::filesystem::path(folder) / "r1", replica_flags(redis));
  ServerProcess third(std::filesystem::path(folder) / "r2", replica_flags(redis));
  const std::vector<const ServerProcess*> replicas = {doomed.get(), &second, &third};
  std::vector<std::string> ids;
  for (int k = 0; k < 200; ++k) ids.push_back(submit(*replicas[k % 3], patch_json(0.1 + 0.001 * k)));
  ASSERT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), 200u);

  std::string victim;
  for (int i = 0; i < 1000 && victim.empty(); ++i) {
    victim = job_started_by(*doomed);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(victim.empty()) << doomed->log();
  wait_until_held(second, victim);  // any replica answers for any job
  const std::string doomed_log_before_kill = doomed->log();
  doomed->stop(SIGKILL);

  for (std::size_t k = 0; k < ids.size(); ++k) {
    const nlohmann::json status = wait_for(k % 2 ? second : third, ids[k]);
    EXPECT_EQ(status["state"], "succeeded") << status;
  }
  // The killed replica's job was taken over once its heartbeat stopped, and run again.
  const nlohmann::json taken_over = call(third, "GET", "/v1/jobs/" + victim).json();
  EXPECT_EQ(taken_over["attempts"], 2) << taken_over;
  EXPECT_EQ(metric(second, "flatcut_jobs_claimed_total") + metric(third, "flatcut_jobs_claimed_total"), 1);

  // The killed replica, started again, reads every result as the others do.
  doomed = std::make_unique<ServerProcess>(std::filesystem::path(folder) / "r0", replica_flags(redis));
  for (std::size_t k = 0; k < ids.size(); k += 7) {
    const Reply from_second = call(second, "GET", "/v1/jobs/" + ids[k] + "/result");
    ASSERT_EQ(from_second.status, 200) << from_second.body;
    EXPECT_EQ(call(third, "GET", "/v1/jobs/" + ids[k] + "/result").body, from_second.body);
    EXPECT_EQ(call(*doomed, "GET", "/v1/jobs/" + ids[k] + "/result").body, from_second.body);
  }
  // Listed page by page, oldest first, as any replica keeps them.
  std::vector<std::string> listed;
  for (std::string next; listed.size() <= ids.size();) {
    const nlohmann::json page = call(*replicas[listed.size() % 2 + 1], "GET", "/v1/jobs?limit=64" + (next.empty() ? "" : "&after=" + next)).json();
    for (const nlohmann::json& job : page["jobs"]) listed.push_back(job["id"]);
    if (page["next"].is_null()) break;
    next = page["next"];
  }
  std::vector<std::string> by_age = ids;
  std::sort(by_age.begin(), by_age.end());
  EXPECT_EQ(listed, by_age);
  const auto states = final_states_logged({doomed.get(), &second, &third});
  for (const std::string& id : ids) EXPECT_EQ(states.count(id) ? states.at(id) : std::vector<std::string>{}, std::vector<std::string>{"succeeded"}) << id;
  EXPECT_EQ(doomed_log_before_kill.find("\"state\":\"succeeded\""), std::string::npos);  // it held its only job until killed
  EXPECT_EQ(metric(second, "flatcut_queue_depth"), 0);
}

TEST(RedisReplicas, RedisKilledAndStartedFromItsAofLosesNoAcceptedJob) {
  const TemporaryFolder folder("redis-kill");
  RedisProcess redis(std::filesystem::path(folder) / "redis");
  const HeldJobs held(std::filesystem::path(folder) / "hold");
  std::vector<std::unique_ptr<ServerProcess>> replicas;
  for (int r = 0; r < 3; ++r) {
    replicas.push_back(std::make_unique<ServerProcess>(std::filesystem::path(folder) / ("r" + std::to_string(r)), held.flags(replica_flags(redis))));
  }
  std::vector<std::string> ids;
  for (int k = 0; k < 30; ++k) ids.push_back(submit(*replicas[k % 3], patch_json(0.1 + 0.01 * k)));
  redis.stop(SIGKILL);

  // Down: nothing is accepted, and each replica says so.
  for (const auto& replica : replicas) {
    const Reply refused = call(*replica, "POST", "/v1/jobs", patch_json(0.9), "application/json");
    EXPECT_EQ(refused.status, 503) << refused.body;
    EXPECT_EQ(refused.json()["code"], "store-unwritable");
    EXPECT_TRUE(refused.headers.count("retry-after"));
    wait_for_status(*replica, "/readyz", 503);
    EXPECT_EQ(call(*replica, "GET", "/v1/jobs/" + ids[0]).status, 503);
  }

  redis.start();  // the same port and folder: it reads its AOF back
  for (const auto& replica : replicas) wait_for_status(*replica, "/readyz", 200);
  ids.push_back(submit(*replicas[0], patch_json(0.95)));
  held.release();
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const nlohmann::json status = wait_for(*replicas[k % 3], ids[k]);
    EXPECT_EQ(status["state"], "succeeded") << status;
  }
  const auto states = final_states_logged({replicas[0].get(), replicas[1].get(), replicas[2].get()});
  for (const std::string& id : ids) EXPECT_EQ(states.count(id) ? states.at(id).size() : 0u, 1u) << id;
}

TEST(RedisReplicas, IdempotentRetriesThroughDifferentReplicasGiveOneJob) {
  const TemporaryFolder folder("redis-idempotency");
  RedisProcess redis(std::filesystem::path(folder) / "redis");
  std::vector<std::unique_ptr<ServerProcess>> replicas;
  for (int r = 0; r < 3; ++r) replicas.push_back(std::make_unique<ServerProcess>(std::filesystem::path(folder) / ("r" + std::to_string(r)), replica_flags(redis)));
  // At once through all three, then once more each.
  std::mutex mutex;
  std::vector<Reply> replies;
  std::vector<std::thread> threads;
  for (int r = 0; r < 3; ++r) {
    threads.emplace_back([&, r] {
      Reply reply = call(*replicas[r], "POST", "/v1/jobs", patch_json(), "application/json", {{"Idempotency-Key", "order-17"}});
      const std::lock_guard lock(mutex);
      replies.push_back(std::move(reply));
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int r = 0; r < 3; ++r) replies.push_back(call(*replicas[r], "POST", "/v1/jobs", patch_json(), "application/json", {{"Idempotency-Key", "order-17"}}));
  std::set<std::string> ids;
  int replayed = 0;
  for (const Reply& reply : replies) {
    ASSERT_EQ(reply.status, 202) << reply.body;
    ids.insert(reply.json()["id"].get<std::string>());
    replayed += reply.headers.count("idempotent-replayed") ? 1 : 0;
  }
  EXPECT_EQ(ids.size(), 1u);
  EXPECT_EQ(replayed, 5);
  const Reply reused = call(*replicas[2], "POST", "/v1/jobs", patch_json(0.5), "application/json", {{"Idempotency-Key", "order-17"}});
  EXPECT_EQ(reused.status, 422);
  EXPECT_EQ(reused.json()["code"], "idempotency-key-reused");
  EXPECT_EQ(wait_for(*replicas[1], *ids.begin())["state"], "succeeded");
  EXPECT_EQ(call(*replicas[0], "GET", "/v1/jobs?limit=100").json()["jobs"].size(), 1u);
}

TEST(RedisReplicas, CancelThroughAReplicaThatDoesNotRunTheJob) {
  const TemporaryFolder folder("redis-cancel");
  RedisProcess redis(std::filesystem::path(folder) / "redis");
  const HeldJobs held(std::filesystem::path(folder) / "hold");
  std::vector<std::unique_ptr<ServerProcess>> replicas;
  for (int r = 0; r < 3; ++r) {
    replicas.push_back(std::make_unique<ServerProcess>(std::filesystem::path(folder) / ("r" + std::to_string(r)), held.flags(replica_flags(redis))));
  }
  const std::string running = submit(*replicas[0], patch_json());
  wait_until_held(*replicas[0], running);
  std::size_t runner = 3;
  for (std::size_t r = 0; r < 3; ++r) {
    if (job_started_by(*replicas[r]) == running) runner = r;
  }
  ASSERT_LT(runner, 3u);
  const ServerProcess& other = *replicas[(runner + 1) % 3];
  const Reply stopping = call(other, "DELETE", "/v1/jobs/" + running);
  EXPECT_EQ(stopping.status, 202) << stopping.body;
  EXPECT_EQ(wait_for(other, running, std::chrono::seconds(20))["state"], "cancelled");
  // Its worker is free again (it lets go of the job just after writing the final state).
  double runner_busy = 1;
  for (int i = 0; i < 250 && runner_busy != 0; ++i) {
    runner_busy = metric(*replicas[runner], "flatcut_workers_busy");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(runner_busy, 0);

  // Every worker held, a fourth job waits in the queue, and is cancelled at once through any replica.
  std::vector<std::string> busy;
  for (int k = 0; k < 3; ++k) busy.push_back(submit(*replicas[k], patch_json(0.2 + 0.1 * k)));
  for (const std::string& id : busy) wait_until_held(*replicas[0], id);
  const std::string queued = submit(*replicas[1], patch_json(0.9));
  const Reply cancelled = call(*replicas[2], "DELETE", "/v1/jobs/" + queued);
  EXPECT_EQ(cancelled.status, 200);
  EXPECT_EQ(cancelled.json()["state"], "cancelled");
  held.release();
  for (const std::string& id : busy) EXPECT_EQ(wait_for(*replicas[0], id)["state"], "succeeded");
  EXPECT_EQ(call(*replicas[0], "GET", "/v1/jobs/" + queued).json()["state"], "cancelled");
}

TEST(RedisReplicas, AReplicaStoppedPastItsGraceHandsItsJobOverAtOnce) {
  const TemporaryFolder folder("redis-hand-over");
  RedisProcess redis(std::filesystem::path(folder) / "redis");
  const HeldJobs held(std::filesystem::path(folder) / "hold");
  // Taken over only after 60 s of silence, were it not handed over: the test would time out.
  ServerProcess stopping(std::filesystem::path(folder) / "r0", held.flags(replica_flags(redis, {"--claim-idle-s", "60", "--shutdown-grace-s", "0"})));
  const std::string id = submit(stopping, patch_json());
  wait_until_held(stopping, id);
  EXPECT_EQ(stopping.stop(SIGTERM), 0);
  // A replica looks for abandoned entries as it starts, and then every quarter of claim_idle (15 s).
  ServerProcess staying(std::filesystem::path(folder) / "r1", replica_flags(redis, {"--claim-idle-s", "60"}));
  const nlohmann::json status = wait_for(staying, id, std::chrono::seconds(10));
  EXPECT_EQ(status["state"], "succeeded") << status;
  EXPECT_EQ(status["attempts"], 2);
}

TEST(RedisReplicas, LargeResultsLiveOnTheSharedFolderAndExpireWithTheirJob) {
  const TemporaryFolder folder("redis-results");
  RedisProcess redis(std::filesystem::path(folder) / "redis");
  const std::filesystem::path shared = std::filesystem::path(folder) / "results";
  const std::vector<std::string> flags = {"--results-dir", shared.string(), "--large-result-kb", "64", "--result-ttl-s", "3"};
  ServerProcess first(std::filesystem::path(folder) / "r0", replica_flags(redis, flags));
  ServerProcess second(std::filesystem::path(folder) / "r1", replica_flags(redis, flags));
  const std::string id = submit(first, read_file(std::string(FLATCUT_TEST_DATA) + "/cow.obj"), "model/obj");
  ASSERT_EQ(wait_for(second, id)["state"], "succeeded");
  EXPECT_TRUE(std::filesystem::exists(shared / (id + ".json")));  // the cow's document is over 64 KiB
  const Reply document = call(second, "GET", "/v1/jobs/" + id + "/result");
  ASSERT_EQ(document.status, 200);
  EXPECT_EQ(nlohmann::json::parse(document.body)["pattern"]["faces"].size(), 5804u);
  EXPECT_EQ(call(first, "GET", "/v1/jobs/" + id + "/result").body, document.body);
  // Past the result lifetime Redis has dropped the job's keys, so both replicas answer 410.
  std::this_thread::sleep_for(std::chrono::milliseconds(3500));
  EXPECT_EQ(call(first, "GET", "/v1/jobs/" + id).status, 410);
  EXPECT_EQ(call(second, "GET", "/v1/jobs/" + id + "/result").status, 410);
}

}  // namespace
}  // namespace flatcut
