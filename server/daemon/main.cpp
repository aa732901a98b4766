// flatcutd: the HTTP/JSON service. Flags override the environment, which overrides the defaults;
// --help lists them all.
#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <thread>

#include "core/platform/heap_policy.h"
#include "server/api/api.h"
#include "server/api/problem.h"
#include "server/http/beast_listener.h"
#include "server/jobs/file_job_store.h"
#include "server/jobs/job_service.h"
#include "server/jobs/redis_job_queue.h"

namespace {

using namespace flatcut;

struct Setting {
  const char* flag;
  const char* variable;
  const char* fallback;
  const char* help;
};

const Setting settings[] = {
    {"--addr", "FLATCUT_ADDR", "127.0.0.1", "address to listen on (0.0.0.0 for every interface)"},
    {"--port", "FLATCUT_PORT", "8080", "TCP port (0: one the system picks, given in the log's listening line)"},
    {"--workers", "FLATCUT_WORKERS", "0", "worker threads running jobs (0: one per core)"},
    {"--http-threads", "FLATCUT_HTTP_THREADS", "0", "threads answering requests (0: two per core, plus one per --workers)"},
    {"--max-connections", "FLATCUT_MAX_CONNECTIONS", "1000", "open connections at most (the open-file limit lowers it); at the cap the longest idle one is closed"},
    {"--header-timeout-s", "FLATCUT_HEADER_TIMEOUT_S", "10", "a request's line and headers must arrive within this (an idle keep-alive connection is closed after it)"},
    {"--body-timeout-s", "FLATCUT_BODY_TIMEOUT_S", "30", "longest pause inside a request body, and the slack of --min-body-rate"},
    {"--min-body-rate", "FLATCUT_MIN_BODY_RATE", "1024", "bytes a second a body must average after its first --body-timeout-s (408 below)"},
    {"--queue-max", "FLATCUT_QUEUE_MAX", "1000", "queued jobs at most; more are refused with 429"},
    {"--max-body-mb", "FLATCUT_MAX_BODY_MB", "64", "largest request body, in MiB (413 above)"},
    {"--max-faces", "FLATCUT_MAX_FACES", "2000000", "most faces in a mesh (413 above)"},
    {"--job-timeout-s", "FLATCUT_JOB_TIMEOUT_S", "600", "a running job fails with deadline-exceeded after this"},
    {"--result-ttl-s", "FLATCUT_RESULT_TTL_S", "86400", "finished jobs and their results are kept this long (410 after)"},
    {"--max-attempts", "FLATCUT_MAX_ATTEMPTS", "3", "a job the service stopped during this many times fails instead of running again"},
    {"--store", "FLATCUT_STORE", "", "where jobs live: empty for --data-dir, or redis://[:PASSWORD@]HOST[:PORT][/DB], a Redis every replica shares"},
    {"--data-dir", "FLATCUT_DATA_DIR", "flatcut-data", "folder holding jobs and results (created if missing), without --store"},
    {"--results-dir", "FLATCUT_RESULTS_DIR", "", "with a Redis store: a folder every replica mounts for results over --large-result-kb (empty: all in Redis)"},
    {"--large-result-kb", "FLATCUT_LARGE_RESULT_KB", "8192", "with --results-dir: results larger than this, in KiB, are kept there"},
    {"--claim-idle-s", "FLATCUT_CLAIM_IDLE_S", "30", "with a Redis store: a running job whose replica has not heartbeated for this long is run by another"},
    {"--replica-name", "FLATCUT_REPLICA_NAME", "", "with a Redis store: this replica's name in the queue's consumer group (empty: host, pid, random)"},
    {"--api-keys", "FLATCUT_API_KEYS", "", "comma-separated keys; when set, /v1/ needs Authorization: Bearer KEY"},
    {"--list-jobs", "FLATCUT_LIST_JOBS", "0", "1: GET /v1/jobs lists the jobs when there are no API keys (with keys, each key lists its own)"},
    {"--cors-origins", "FLATCUT_CORS_ORIGINS", "", "comma-separated origins browsers may call from, or *"},
    {"--sync-timeout-s", "FLATCUT_SYNC_TIMEOUT_S", "30", "time limit of POST /v1/flatten"},
    {"--shutdown-grace-s", "FLATCUT_SHUTDOWN_GRACE_S", "30", "on SIGTERM/SIGINT, how long running jobs may finish"},
    {"--test-hold-file", "FLATCUT_TEST_HOLD_FILE", "", "for tests: while this file exists, each job (and /v1/flatten) waits as it starts, at stage 'held'"},
};

// The test hook of --test-hold-file: holds a job "running" for as long as a test needs, whatever the
// job would take, and lets cancellation, the job's deadline and shutdown stop it as they stop a job.
void hold_while_file_exists(const std::filesystem::path& file, const JobControl& control) {
  std::error_code ignored;
  while (std::filesystem::exists(file, ignored)) {
    control.checkpoint("held", 0.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void print_help() {
  std::cout << "usage: flatcutd [options]\n"
               "The flatcut HTTP/JSON service: POST /v1/jobs, GET /v1/jobs/{id}, GET /v1/jobs/{id}/result,\n"
               "DELETE /v1/jobs/{id}, GET /v1/jobs, POST /v1/flatten, /healthz, /readyz, /metrics,\n"
               "/v1/openapi.json, and the web viewer at /. Each option can also be set by its environment\n"
               "variable; the flag wins.\n"
               "options:\n";
  for (const Setting& s : settings) {
    std::cout << "  " << s.flag << " VALUE";
    for (std::size_t pad = std::string(s.flag).size(); pad < 20; ++pad) std::cout << ' ';
    std::cout << s.help << "\n" << "                            env " << s.variable << ", default '" << s.fallback << "'\n";
  }
  std::cout << "  --help                    this text\n";
}

struct Config {
  std::map<std::string, std::string> values;  // by flag
  const std::string& operator[](const std::string& flag) const { return values.at(flag); }
};

Config read_config(int argc, char** argv) {
  Config config;
  for (const Setting& s : settings) {
    const char* from_env = std::getenv(s.variable);
    config.values[s.flag] = from_env != nullptr ? from_env : s.fallback;
  }
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      print_help();
      std::exit(0);
    }
    if (!config.values.count(arg)) throw std::invalid_argument("unknown option " + arg + " (see --help)");
    if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
    config.values[arg] = argv[++i];
  }
  return config;
}

std::uint64_t number(const Config& config, const std::string& flag, std::uint64_t low, std::uint64_t high) {
  const std::string& text = config[flag];
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < low || value > high) {
    throw std::invalid_argument(flag + " must be a whole number from " + std::to_string(low) + " to " + std::to_string(high) + ", not '" + text + "'");
  }
  return value;
}

std::vector<std::string> comma_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

// Raises the open-file limit to its hard limit and returns how many connections fit under it, leaving
// room for the job store's files, the log and the workers.
std::uint64_t connections_the_file_limit_allows() {
  constexpr rlim_t kept_for_the_rest = 64;
  rlimit files{};
  if (::getrlimit(RLIMIT_NOFILE, &files) != 0) return 1'000'000;
  if (files.rlim_cur < files.rlim_max) {
    files.rlim_cur = files.rlim_max;
    ::setrlimit(RLIMIT_NOFILE, &files);
    ::getrlimit(RLIMIT_NOFILE, &files);
  }
  if (files.rlim_cur == RLIM_INFINITY) return 1'000'000;
  return files.rlim_cur > 2 * kept_for_the_rest ? files.rlim_cur - kept_for_the_rest : files.rlim_cur / 2;
}

int serve(const Config& config) {
  // Signals go to the main thread only, which waits for them below.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  ReadLimits limits;
  limits.max_bytes = number(config, "--max-body-mb", 1, 4096) << 20;
  limits.max_faces = number(config, "--max-faces", 1, 100'000'000);
  limits.max_vertices = std::min<std::uint64_t>(limits.max_vertices, 3 * limits.max_faces);
  const auto workers = static_cast<int>(number(config, "--workers", 0, 256));
  jobs::ServiceOptions service_options;
  service_options.workers = workers > 0 ? workers : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  service_options.queue_max = number(config, "--queue-max", 1, 1'000'000);
  service_options.job_timeout = std::chrono::seconds(number(config, "--job-timeout-s", 1, 86400 * 7));
  service_options.result_ttl = std::chrono::seconds(number(config, "--result-ttl-s", 1, 86400 * 365));
  service_options.max_attempts = static_cast<int>(number(config, "--max-attempts", 1, 100));
  api::ApiOptions api_options;
  api_options.limits = limits;
  api_options.api_keys = comma_list(config["--api-keys"]);
  api_options.cors_origins = comma_list(config["--cors-origins"]);
  api_options.list_jobs = number(config, "--list-jobs", 0, 1) == 1;
  api_options.sync_timeout = std::chrono::seconds(number(config, "--sync-timeout-s", 1, 3600));
  api_options.sync_slots = service_options.workers;
  const auto grace = std::chrono::seconds(number(config, "--shutdown-grace-s", 0, 3600));
  // Synchronous flattens (POST /v1/flatten) run on these threads, so each slot gets one of its own.
  const auto http_threads = number(config, "--http-threads", 0, 1024);
  const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t listener_threads = http_threads > 0 ? http_threads : 2 * cores + static_cast<std::size_t>(api_options.sync_slots);
  const auto port = number(config, "--port", 0, 65535);
  http::ListenerLimits listener_limits;
  listener_limits.max_body_bytes = limits.max_bytes;
  listener_limits.header_timeout = std::chrono::seconds(number(config, "--header-timeout-s", 1, 3600));
  listener_limits.body_timeout = std::chrono::seconds(number(config, "--body-timeout-s", 1, 3600));
  listener_limits.min_body_bytes_per_second = number(config, "--min-body-rate", 1, 1ull << 40);
  listener_limits.max_connections = std::min<std::uint64_t>(number(config, "--max-connections", 1, 1'000'000),
                                                            connections_the_file_limit_allows());

  jobs::JsonLog log(std::cerr);
  const std::filesystem::path hold_file = config["--test-hold-file"];
  // Queued jobs and POST /v1/flatten run the same. A job with seams_result reads the earlier job's
  // result from the queue, which starts running jobs only once it is made.
  const jobs::JobQueue* queue_of_runner = nullptr;
  const jobs::JobRunner runner = [limits, hold_file, &queue_of_runner](const jobs::JobInput& input, const JobControl& control) {
    if (!hold_file.empty()) hold_while_file_exists(hold_file, control);
    return api::run_job(input, limits, control, [&queue_of_runner](const std::string& id) { return queue_of_runner->result(id, "json"); });
  };
  api_options.run_now = runner;
  std::unique_ptr<jobs::FileJobStore> file_store;
  std::unique_ptr<jobs::JobQueue> queue;
  const std::string& store_url = config["--store"];
  if (store_url.empty()) {
    file_store = std::make_unique<jobs::FileJobStore>(config["--data-dir"]);
    auto service = std::make_unique<jobs::JobService>(*file_store, runner, service_options, log);
    queue_of_runner = service.get();
    service->start();
    queue = std::move(service);
  } else {
    jobs::RedisQueueOptions redis_options;
    redis_options.claim_idle = std::chrono::seconds(number(config, "--claim-idle-s", 1, 86400));
    redis_options.results_dir = config["--results-dir"];
    redis_options.large_result_bytes = number(config, "--large-result-kb", 1, 4u << 20) << 10;
    redis_options.consumer = config["--replica-name"];
    auto redis_queue = std::make_unique<jobs::RedisJobQueue>(jobs::parse_redis_url(store_url), runner, service_options, redis_options, log);
    queue_of_runner = redis_queue.get();
    redis_queue->start();
    queue = std::move(redis_queue);
  }
  jobs::JobQueue& service = *queue;
  api::Api api(service, api_options, log);
  http::BeastListener listener(
      config["--addr"], static_cast<int>(port), listener_threads, listener_limits,
      [&api](const http::HttpRequest& request) { return api.handle(request); },
      [](ErrorCode code, const std::string& detail) { return api::problem_response(code, detail); });
  log.write({{"event", "listening"}, {"address", config["--addr"]}, {"port", listener.port()}, {"workers", service_options.workers},
             {"max_connections", listener_limits.max_connections},
             {"store", store_url.empty() ? "file:" + config["--data-dir"] : "redis://" + jobs::parse_redis_url(store_url).text()}});

  int received = 0;
  sigwait(&signals, &received);
  log.write({{"event", "draining"}, {"signal", received == SIGTERM ? "SIGTERM" : "SIGINT"}, {"grace_s", grace.count()}});
  // New submissions get 503 from here; running jobs get the grace period; the queue stays in the store.
  service.drain(grace);
  listener.close(std::chrono::seconds(5));
  log.write({{"event", "stopped"}, {"still_queued", service.metrics().queue_depth}});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Also halves the intake's time in the service and keeps RSS from swinging.
  flatcut::keep_freed_memory_for_reuse();
  try {
    return serve(read_config(argc, argv));
  } catch (const std::invalid_argument& error) {
    std::cerr << "flatcutd: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "flatcutd: " << error.what() << "\n";
    return 1;
  }
}
