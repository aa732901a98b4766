// The HTTP/JSON API, version 1, as a plain function from request to response: routing, API keys,
// CORS, content negotiation and problem+json errors. It runs no job itself (the JobQueue does) except
// the bounded synchronous POST /v1/flatten, and knows nothing of the HTTP library.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <future>
#include <map>
#include <optional>
#include <mutex>
#include <string>
#include <vector>

#include "core/io/read_limits.h"
#include "server/api/job_request.h"
#include "server/http/http_message.h"
#include "server/jobs/job_queue.h"
#include "server/jobs/json_log.h"

namespace flatcut::api {

struct ApiOptions {
  ReadLimits limits;                       // body bytes, vertices, faces of an upload
  std::vector<std::string> api_keys;       // empty: no key needed; else each job belongs to the key that made it
  bool list_jobs = false;                  // GET /v1/jobs without API keys (with keys, each lists its own)
  std::vector<std::string> cors_origins;   // origins allowed to call from a browser; "*" for any
  std::chrono::seconds sync_timeout{30};   // POST /v1/flatten gives up after this
  int sync_slots = 2;                      // POST /v1/flatten requests running at once
  jobs::JobRunner run_now;                 // what POST /v1/flatten runs; empty: run_job with `limits`
};

// The result document of an earlier job, if the store still keeps it (seams_from result's seams_result).
using EarlierResult = std::function<std::optional<std::string>(const std::string& job_id)>;

// What a job runs: the request parsed again, cut, flattened, and its result document made (the pattern
// files are made when first asked for). Also what POST /v1/flatten runs in place. `earlier` finds the
// earlier job's result a job with seams_result names (none: such a job fails, naming the parameter).
jobs::RunOutcome run_job(const jobs::JobInput& input, const ReadLimits& limits, const JobControl& control,
                         const EarlierResult& earlier = {});

class Api {
 public:
  Api(jobs::JobQueue& service, ApiOptions options, jobs::JsonLog& log);

  // Never throws; every failure is a problem+json response. Logs one line per request.
  http::HttpResponse handle(const http::HttpRequest& request);
  // Prometheus text exposition of the service and the API.
  std::string metrics_text() const;

 private:
  http::HttpResponse route(const http::HttpRequest& request);
  http::HttpResponse submit(const http::HttpRequest& request, const std::string& owner);
  http::HttpResponse flatten_now(const http::HttpRequest& request, const std::string& owner);
  http::HttpResponse job_status(const std::string& id, const std::string& owner);
  http::HttpResponse job_result(const std::string& id, const http::HttpRequest& request, const std::string& owner);
  http::HttpResponse cancel(const std::string& id, const std::string& owner);
  http::HttpResponse list(const http::HttpRequest& request, const std::string& owner);
  // The job if `owner` made it; else 404 (or 410 for an id older than the result lifetime), as for
  // an id that never existed.
  jobs::JobRecord owned_job(const std::string& id, const std::string& owner) const;
  jobs::JobInput job_input(const http::HttpRequest& request) const;
  // A job with seams_result: the earlier job, which must be `owner`'s and have succeeded, gives its
  // seams (a 422 naming the parameter otherwise), so that validate() checks the mesh against them.
  void take_earlier_result(ParsedJob& job, const std::string& owner) const;
  // Checks the API key when the service has keys, and returns the caller's owner name: a digest of
  // the key, or empty without keys.
  std::string authorise(const http::HttpRequest& request) const;
  void add_cors(const http::HttpRequest& request, http::HttpResponse& response) const;
  [[noreturn]] void unknown_job(const std::string& id) const;
  // A pattern file of a finished job that its store does not hold yet, rendered from the job's input
  // and document (render_pattern_file) and kept; requests for the same file at once share one
  // rendering. nullopt: the job has none of that kind, or no document (it expired meanwhile).
  std::optional<std::string> rendered_file(const std::string& id, const std::string& kind);
  // The rendering itself, logged as a `render` event with its time.
  std::optional<std::string> render_and_keep(const std::string& id, const std::string& kind);

  jobs::JobQueue& service_;
  ApiOptions options_;
  jobs::JsonLog& log_;
  std::atomic<int> sync_running_{0};
  std::mutex rendering_mutex_;
  std::map<std::string, std::shared_future<std::optional<std::string>>> rendering_;  // by "ID KIND"
  mutable std::mutex counts_mutex_;
  std::map<int, std::uint64_t> responses_by_status_;
};

}  // namespace flatcut::api
