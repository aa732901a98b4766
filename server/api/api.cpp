#include "server/api/api.h"

#include <openssl/evp.h>

#include <ctime>
#include <future>
#include <sstream>

#include "core/mesh/intake.h"
#include "core/pipeline/cut_pipeline.h"
#include "server/api/job_request.h"
#include "server/api/openapi_document.h"
#include "server/api/problem.h"
#include "server/api/result_files.h"
#include "server/jobs/hex.h"
#include "server/web/web_files.h"

namespace flatcut::api {

using http::HttpRequest;
using http::HttpResponse;
using jobs::JobRecord;
using jobs::JobState;

namespace {

HttpResponse json_response(int status, const nlohmann::json& body) {
  HttpResponse response;
  response.status = status;
  response.headers["content-type"] = "application/json";
  response.body = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return response;
}

std::string iso_time(std::int64_t unix_ms) {
  if (unix_ms == 0) return {};
  const std::time_t seconds = static_cast<std::time_t>(unix_ms / 1000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  char millis[8];
  std::snprintf(millis, sizeof millis, ".%03dZ", static_cast<int>(unix_ms % 1000));
  return std::string(text) + millis;
}

nlohmann::json status_json(const JobRecord& r) {
  const auto time_or_null = [](std::int64_t ms) { return ms == 0 ? nlohmann::json(nullptr) : nlohmann::json(iso_time(ms)); };
  return {{"id", r.id},
          {"state", to_string(r.state)},
          {"progress", r.progress},
          {"stage", r.stage},
          {"created_at", iso_time(r.created_at_ms)},
          {"started_at", time_or_null(r.started_at_ms)},
          {"finished_at", time_or_null(r.finished_at_ms)},
          {"attempts", r.attempts},
          {"error", r.error ? nlohmann::json{{"code", to_string(r.error->code)}, {"detail", r.error->detail}} : nlohmann::json(nullptr)},
          {"links", {{"self", "/v1/jobs/" + r.id}, {"result", "/v1/jobs/" + r.id + "/result"}}}};
}

// "model/obj; charset=utf-8" -> "model/obj"
std::string media_type(const std::string& header) {
  const std::string type = http::lower_case(header.substr(0, header.find(';')));
  const auto first = type.find_first_not_of(" \t"), last = type.find_last_not_of(" \t");
  return first == std::string::npos ? std::string() : type.substr(first, last - first + 1);
}

std::string sha256_hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr);
  std::string out;
  for (unsigned int i = 0; i < length; ++i) jobs::append_hex(out, digest[i], 2);
  return out;
}

// Compares in time that depends only on the lengths, so that a key cannot be guessed byte by byte.
bool equal_in_constant_time(const std::string& a, const std::string& b) {
  unsigned char difference = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i) difference |= static_cast<unsigned char>(a[i] ^ b[i % std::max<std::size_t>(b.size(), 1)]);
  return difference == 0;
}

// A result format a finished job has none of: a marker without nest_width.
ApiError missing_format(const std::string& job, const std::string& kind) {
  if (kind.rfind("marker-", 0) == 0) {
    return ApiError(ErrorCode::not_found, "job " + job + " has no marker: give it nest_width, the fabric's width, to nest its pieces");
  }
  return ApiError(ErrorCode::not_found, "job " + job + " has no " + kind + " result");
}

// The result kind a request asks for: ?format= first, then Accept (the first type it names that we
// have; q-values are not weighed). JSON when neither says.
std::string wanted_kind(const HttpRequest& request, bool allow_query) {
  if (allow_query) {
    const auto named = request.query.find("format");
    if (named != request.query.end()) {
      const auto kind = kind_of_name(named->second);
      if (!kind) throw ApiError(ErrorCode::invalid_format, "format must be " + result_format_names() + ", not '" + named->second + "'");
      return *kind;
    }
  }
  const auto accept = request.header("accept");
  if (!accept || accept->empty()) return "json";
  std::stringstream types(*accept);
  std::string type;
  while (std::getline(types, type, ',')) {
    if (const auto kind = kind_of_media_type(media_type(type))) return *kind;
  }
  throw ApiError(ErrorCode::not_acceptable, "Accept '" + *accept + "' names no type this result has: application/json, "
                                        "application/x-protobuf, image/svg+xml, model/obj, image/vnd.dxf, application/pdf");
}

HttpResponse file_response(const std::string& kind, std::string bytes) {
  HttpResponse response;
  response.headers["content-type"] = media_type_of_kind(kind);
  response.body = std::move(bytes);
  return response;
}

// Checks the mesh as the job will (repairs and defects), so that a bad mesh is answered now, not later.
// The mesh, the given seams, the forbidden region, the mirror plane and the grain's faces as the job
// will take them, so that one it would refuse is a 422 now rather than a failed job.
void validate(const ParsedJob& job) {
  try {
    const IntakeResult intake = build_mesh(job.soup, intake_options(job.settings.options.cut));
    const CutJobOptions& cut = job.settings.options.cut;
    if (!cut.given_seams.empty() || cut.seams_from != SeamsFrom::none || !cut.forbidden.empty() || cut.symmetry) {
      const MeshGraph graph = build_mesh_graph(intake.mesh);
      (void)place_seams(job.soup, intake.mesh, graph, cut);
      (void)place_forbidden(job.soup, intake.mesh, graph, cut);
      (void)place_symmetry(intake.mesh, graph, cut);
    }
    if (!job.settings.options.grain.empty()) (void)place_grain(intake.mesh, job.soup.polygon_count(), job.settings.options.grain);
  } catch (const Error& error) {
    throw api_error(error);
  }
}

// The viewer's files need no API key (the page asks for one and sends it with its API calls). They are
// revalidated on every load (no-cache with an ETag), so that a new flatcutd serves its own page.
HttpResponse web_file_response(const HttpRequest& request) {
  const web::WebFile* file = web::find_web_file(request.path);
  if (!file) throw ApiError(ErrorCode::not_found, "no file at " + request.path);
  HttpResponse response;
  response.headers["etag"] = file->etag;
  response.headers["cache-control"] = "no-cache";
  if (const auto tag = request.header("if-none-match"); tag && *tag == file->etag) {
    response.status = 304;
    return response;
  }
  response.headers["content-type"] = std::string(file->content_type);
  response.headers["x-content-type-options"] = "nosniff";
  // Everything from flatcutd itself, but the API calls: the page may be pointed at another service.
  response.headers["content-security-policy"] = "default-src 'self'; connect-src *; img-src 'self' data: blob:; frame-ancestors 'none'";
  response.body = std::string(file->bytes);
  return response;
}

}  // namespace

jobs::RunOutcome run_job(const jobs::JobInput& input, const ReadLimits& limits, const JobControl& control,
                         const EarlierResult& earlier) {
  ParsedJob job;
  try {
    job = parse_job_request(input, limits);
  } catch (const ApiError& error) {
    throw Error(error.code(), error.what());  // cannot happen for an accepted job; fail it plainly if it does
  }
  if (const auto& id = job.settings.seams_result) {
    const std::optional<std::string> document = earlier ? earlier(*id) : std::nullopt;
    if (!document) {
      throw document::ParameterError(ErrorCode::invalid_parameter, "seams_result",
                                     "seams_result: job " + *id + "'s result is no longer kept; submit the job again");
    }
    job.settings.options.cut.earlier = document::earlier_seams(nlohmann::json::parse(*document));
  }
  job.settings.options.control = &control;
  const FlattenJobResult result = run_flatten_job(job.soup, document::flatten_options(job.settings));
  jobs::RunOutcome outcome;
  const auto render_start = std::chrono::steady_clock::now();
  outcome.files = render_result_document(result, job.settings, input.job_id.empty() ? "flatten" : input.job_id);
  const double render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - render_start).count();
  const StageTimings& t = result.cut.timings;
  outcome.stage_ms = {{"load", t.load}, {"curvature", t.curvature}, {"cut", t.cut}, {"flatten", result.flatten_ms}, {"render", render_ms}};
  return outcome;
}

Api::Api(jobs::JobQueue& service, ApiOptions options, jobs::JsonLog& log) : service_(service), options_(std::move(options)), log_(log) {}

HttpResponse Api::handle(const HttpRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  HttpResponse response;
  try {
    response = route(request);
  } catch (const ApiError& error) {
    response = problem_response(error);
  } catch (const jobs::StoreUnwritable& unavailable) {  // a store that cannot be reached (Redis down): 503, retry later
    log_.write({{"event", "store-error"}, {"detail", unavailable.what()}, {"where", unavailable.where()}});
    response = problem_response(ErrorCode::store_unwritable, unavailable.what());
  } catch (const std::exception& error) {
    response = problem_response(ErrorCode::internal_error, error.what());
  }
  add_cors(request, response);
  {
    const std::lock_guard lock(counts_mutex_);
    ++responses_by_status_[response.status];
  }
  nlohmann::json line = {{"event", "request"},
                         {"method", request.method},
                         {"path", request.path},
                         {"status", response.status},
                         {"ms", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()},
                         {"peer", request.peer}};
  if (const auto location = response.headers.find("location"); location != response.headers.end()) {
    line["job"] = location->second.substr(location->second.rfind('/') + 1);
  } else if (request.path.rfind("/v1/jobs/", 0) == 0) {
    line["job"] = request.path.substr(9, request.path.find('/', 9) - 9);
  }
  log_.write(line);
  return response;
}

HttpResponse Api::route(const HttpRequest& request) {
  const std::string& path = request.path;
  const std::string& method = request.method;
  const auto only = [&method](std::initializer_list<const char*> allowed) {
    for (const char* m : allowed) {
      if (method == m) return;
    }
    std::string list;
    for (const char* m : allowed) list += (list.empty() ? "" : ", ") + std::string(m);
    throw ApiError(ErrorCode::method_not_allowed, method + " is not allowed here; use " + list, {{"allow", list}});
  };
  if (method == "OPTIONS") {  // CORS preflight; add_cors() adds the allowances
    HttpResponse response;
    response.status = 204;
    return response;
  }
  if (path == "/healthz") {
    only({"GET"});
    return json_response(200, {{"status", "ok"}});
  }
  if (path == "/readyz") {
    only({"GET"});
    if (service_.draining()) return problem_response(ErrorCode::shutting_down, "the service is shutting down");
    if (!service_.store_writable()) return problem_response(ErrorCode::store_unwritable, "the job store cannot take jobs now (a full disk, or a store it cannot reach)");
    return json_response(200, {{"status", "ready"}});
  }
  if (path == "/metrics") {
    only({"GET"});
    HttpResponse response;
    response.headers["content-type"] = "text/plain; version=0.0.4";
    response.body = metrics_text();
    return response;
  }
  if (path == "/" || path.rfind("/app/", 0) == 0) {
    only({"GET", "HEAD"});
    return web_file_response(request);
  }
  if (path.rfind("/v1/", 0) != 0) throw ApiError(ErrorCode::not_found, "no resource at " + path);
  const std::string owner = authorise(request);
  if (path == "/v1/openapi.json") {
    only({"GET"});
    HttpResponse response;
    response.headers["content-type"] = "application/json";
    response.body = openapi_document;
    return response;
  }
  if (path == "/v1/jobs") {
    only({"GET", "POST"});
    return method == "POST" ? submit(request, owner) : list(request, owner);
  }
  if (path == "/v1/flatten") {
    only({"POST"});
    return flatten_now(request, owner);
  }
  if (path.rfind("/v1/jobs/", 0) == 0) {
    const std::string rest = path.substr(9);
    const auto slash = rest.find('/');
    const std::string id = rest.substr(0, slash);
    if (slash == std::string::npos) {
      only({"GET", "DELETE"});
      return method == "GET" ? job_status(id, owner) : cancel(id, owner);
    }
    if (rest.substr(slash) == "/result") {
      only({"GET"});
      return job_result(id, request, owner);
    }
  }
  throw ApiError(ErrorCode::not_found, "no resource at " + path);
}

std::string Api::authorise(const HttpRequest& request) const {
  if (options_.api_keys.empty()) return {};
  const auto header = request.header("authorization");
  // The scheme's name is case-insensitive (RFC 9110, 11.1): "bearer KEY" is as good as "Bearer KEY".
  const std::string prefix = "bearer ";
  if (!header || http::lower_case(header->substr(0, prefix.size())) != prefix) {
    throw ApiError(ErrorCode::unauthorized, "this service needs an API key: send Authorization: Bearer KEY");
  }
  const std::string key = header->substr(prefix.size());
  bool known = false;
  for (const std::string& candidate : options_.api_keys) known |= equal_in_constant_time(key, candidate);
  if (!known) throw ApiError(ErrorCode::unauthorized, "the API key is not one of this service's");
  return sha256_hex(key).substr(0, 32);  // the store keeps who owns a job, not the key
}

void Api::add_cors(const HttpRequest& request, HttpResponse& response) const {
  const auto origin = request.header("origin");
  if (!origin || options_.cors_origins.empty()) return;
  const bool any = std::find(options_.cors_origins.begin(), options_.cors_origins.end(), "*") != options_.cors_origins.end();
  if (!any && std::find(options_.cors_origins.begin(), options_.cors_origins.end(), *origin) == options_.cors_origins.end()) return;
  response.headers["access-control-allow-origin"] = any ? "*" : *origin;
  response.headers["vary"] = "Origin";
  response.headers["access-control-expose-headers"] = "Location, Retry-After, Idempotent-Replayed";
  if (request.method == "OPTIONS") {
    response.headers["access-control-allow-methods"] = "GET, POST, DELETE, OPTIONS";
    response.headers["access-control-allow-headers"] = "Authorization, Content-Type, Idempotency-Key, Accept";
    response.headers["access-control-max-age"] = "600";
  }
}

jobs::JobInput Api::job_input(const HttpRequest& request) const {
  const auto type = request.header("content-type");
  if (!type) throw ApiError(ErrorCode::unsupported_media_type, std::string("the request has no Content-Type; send one of ") + accepted_media_types);
  if (request.header("content-encoding") && *request.header("content-encoding") != "identity") {
    throw ApiError(ErrorCode::unsupported_encoding, "Content-Encoding '" + *request.header("content-encoding") + "' is not accepted; send the body as it is");
  }
  return {media_type(*type), request.query, request.body};
}

void Api::take_earlier_result(ParsedJob& job, const std::string& owner) const {
  const auto& id = job.settings.seams_result;
  if (!id) return;
  const auto refuse = [&](const std::string& why) {
    throw ApiError(ErrorCode::invalid_parameter, "seams_result: " + why, {{"parameter", "seams_result"}});
  };
  if (job.settings.options.cut.seams_from != SeamsFrom::result) refuse("it needs seams_from=result");
  const auto record = service_.find(*id);
  if (!record || record->owner != owner) refuse("no job " + *id);
  if (record->state != jobs::JobState::succeeded) refuse("job " + *id + " has not succeeded (it is " + to_string(record->state) + ")");
  const std::optional<std::string> document = service_.result(*id, "json");
  if (!document) refuse("job " + *id + "'s result is no longer kept");
  try {
    job.settings.options.cut.earlier = document::earlier_seams(nlohmann::json::parse(*document));
  } catch (const Error& error) {
    throw api_error(error);
  }
}

HttpResponse Api::submit(const HttpRequest& request, const std::string& owner) {
  if (service_.draining()) throw ApiError(ErrorCode::shutting_down, "the service is shutting down; submit again later");
  std::string key;
  if (const auto header = request.header("idempotency-key")) {
    key = *header;
    const bool printable = std::all_of(key.begin(), key.end(), [](char c) { return c > ' ' && c < 127; });
    if (key.empty() || key.size() > 255 || !printable) {
      throw ApiError(ErrorCode::invalid_idempotency_key, "Idempotency-Key must be 1 to 255 printable ASCII characters");
    }
  }
  const jobs::JobInput input = job_input(request);
  ParsedJob parsed = parse_job_request(input, options_.limits);
  take_earlier_result(parsed, owner);
  validate(parsed);
  std::string query;
  for (const auto& [name, value] : input.query) query += name + "=" + value + "&";
  const std::string digest = sha256_hex(input.content_type + "\n" + query + "\n" + input.body);
  jobs::JobQueue::Submission submission;
  try {
    submission = service_.submit(input, owner, key, digest);
  } catch (const jobs::SubmitRefused& refused) {
    switch (refused.why()) {
      case jobs::Refusal::queue_full: {
        HttpResponse response = problem_response(ErrorCode::queue_full, refused.what());
        response.headers["retry-after"] = "5";
        return response;
      }
      case jobs::Refusal::key_reused: throw ApiError(ErrorCode::idempotency_key_reused, refused.what());
      case jobs::Refusal::shutting_down: throw ApiError(ErrorCode::shutting_down, refused.what());
    }
    throw;
  } catch (const jobs::StoreUnwritable& unwritable) {
    log_.write({{"event", "store-error"}, {"detail", unwritable.what()}, {"where", unwritable.where()}});
    throw ApiError(ErrorCode::store_unwritable, std::string(unwritable.what()) + "; the job was not accepted, submit it again later");
  }
  HttpResponse response = json_response(202, status_json(submission.record));
  response.headers["location"] = "/v1/jobs/" + submission.record.id;
  response.headers["retry-after"] = "1";
  if (submission.existing) response.headers["idempotent-replayed"] = "true";
  return response;
}

HttpResponse Api::flatten_now(const HttpRequest& request, const std::string& owner) {
  if (service_.draining()) throw ApiError(ErrorCode::shutting_down, "the service is shutting down");
  const std::string kind = wanted_kind(request, false);
  const jobs::JobInput input = job_input(request);
  ParsedJob parsed = parse_job_request(input, options_.limits);
  take_earlier_result(parsed, owner);
  validate(parsed);
  if (++sync_running_ > options_.sync_slots) {
    --sync_running_;
    HttpResponse response = problem_response(ErrorCode::busy, "all " + std::to_string(options_.sync_slots) +
                                                              " synchronous slots are busy; retry, or submit to /v1/jobs");
    response.headers["retry-after"] = "1";
    return response;
  }
  struct Release {
    std::atomic<int>& count;
    ~Release() { --count; }
  } release{sync_running_};
  const auto deadline = std::chrono::steady_clock::now() + options_.sync_timeout;
  JobControl control;
  control.stop_requested = [&deadline] { return std::chrono::steady_clock::now() > deadline; };
  try {
    jobs::RunOutcome outcome = options_.run_now ? options_.run_now(input, control)
                                                : run_job(input, options_.limits, control,
                                                          [this](const std::string& id) { return service_.result(id, "json"); });
    if (is_document_kind(kind)) return file_response(kind, std::move(outcome.files.at(kind)));
    auto file = render_pattern_file(kind, input, outcome.files.at("json"), options_.limits, "flatten");
    if (!file) throw missing_format("flatten", kind);
    return file_response(kind, std::move(*file));
  } catch (const JobStopped&) {
    throw ApiError(ErrorCode::deadline_exceeded, "the mesh took longer than the synchronous limit of " +
                                                 std::to_string(options_.sync_timeout.count()) + " s; submit it to /v1/jobs instead");
  } catch (const Error& error) {
    throw api_error(error);
  }
}

void Api::unknown_job(const std::string& id) const {
  const auto created = jobs::created_at_of_id(id);
  const auto ttl_ms = std::chrono::duration_cast<std::chrono::milliseconds>(service_.options().result_ttl).count();
  if (created && *created + ttl_ms < jobs::unix_ms()) {
    throw ApiError(ErrorCode::job_expired, "job " + id + " is older than the result lifetime of " +
                                           std::to_string(service_.options().result_ttl.count()) + " s and was removed");
  }
  throw ApiError(ErrorCode::job_not_found, "no job " + id);
}

JobRecord Api::owned_job(const std::string& id, const std::string& owner) const {
  auto record = service_.find(id);
  if (!record || record->owner != owner) unknown_job(id);  // another key's job is no job of this one's
  return *record;
}

HttpResponse Api::job_status(const std::string& id, const std::string& owner) {
  const JobRecord record = owned_job(id, owner);
  HttpResponse response = json_response(200, status_json(record));
  if (!is_final(record.state)) response.headers["retry-after"] = "1";
  return response;
}

HttpResponse Api::job_result(const std::string& id, const HttpRequest& request, const std::string& owner) {
  const std::string kind = wanted_kind(request, true);
  const JobRecord record = owned_job(id, owner);
  if (!is_final(record.state)) {
    HttpResponse response = problem_response(ErrorCode::job_not_finished, "job " + id + " is " + to_string(record.state) + "; poll /v1/jobs/" + id,
                                             {{"state", to_string(record.state)}});
    response.headers["retry-after"] = "1";
    return response;
  }
  if (record.state != JobState::succeeded) {
    nlohmann::json extra = {{"state", to_string(record.state)}};
    if (record.error) extra["job_error"] = {{"code", to_string(record.error->code)}, {"detail", record.error->detail}};
    return problem_response(record.state == JobState::failed ? ErrorCode::job_failed : ErrorCode::job_cancelled,
                            "job " + id + " is " + to_string(record.state) + (record.error ? ": " + record.error->detail : std::string()), extra);
  }
  auto bytes = service_.result(id, kind);
  if (!bytes && !is_document_kind(kind)) bytes = rendered_file(id, kind);
  if (!bytes && !service_.find(id)) unknown_job(id);  // expired between the two lookups
  if (!bytes) throw missing_format(id, kind);
  return file_response(kind, std::move(*bytes));
}

std::optional<std::string> Api::render_and_keep(const std::string& id, const std::string& kind) {
  const auto start = std::chrono::steady_clock::now();
  const auto document = service_.result(id, "json");
  if (!document) return std::nullopt;  // expired meanwhile
  jobs::JobInput input;
  try {
    input = service_.input(id);
  } catch (const std::runtime_error&) {
    throw ApiError(ErrorCode::internal_error, "job " + id + "'s input was damaged in the job store: its result document is whole "
                                              "(format=json or protobuf), but no pattern file can be made without the mesh");
  }
  std::optional<std::string> file = render_pattern_file(kind, input, *document, options_.limits, id);
  nlohmann::json line = {{"event", "render"}, {"job", id}, {"kind", kind},
                         {"ms", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()}};
  if (file) {
    try {
      service_.keep_result(id, kind, *file);
    } catch (const jobs::StoreUnwritable& unwritable) {  // answered all the same, and rendered again next time
      line["kept"] = false;
      line["detail"] = unwritable.what();
    }
  }
  log_.write(line);
  return file;
}

std::optional<std::string> Api::rendered_file(const std::string& id, const std::string& kind) {
  const std::string key = id + " " + kind;
  std::promise<std::optional<std::string>> promise;
  std::shared_future<std::optional<std::string>> rendering;
  bool started_here = false;
  {
    const std::lock_guard lock(rendering_mutex_);
    auto [running, added] = rendering_.try_emplace(key);
    if (added) running->second = promise.get_future().share();
    rendering = running->second;
    started_here = added;
  }
  if (!started_here) return rendering.get();  // another request renders it
  try {
    // A rendering that finished since this request looked keeps its file before it lets go of the key.
    std::optional<std::string> file = service_.result(id, kind);
    if (!file) file = render_and_keep(id, kind);
    promise.set_value(std::move(file));
  } catch (...) {
    promise.set_exception(std::current_exception());
  }
  {
    const std::lock_guard lock(rendering_mutex_);
    rendering_.erase(key);
  }
  return rendering.get();
}

HttpResponse Api::cancel(const std::string& id, const std::string& owner) {
  owned_job(id, owner);
  const auto record = service_.cancel(id);
  if (!record) unknown_job(id);
  if (record->state == JobState::succeeded || record->state == JobState::failed) {
    return problem_response(ErrorCode::job_finished, "job " + id + " already " + to_string(record->state), {{"state", to_string(record->state)}});
  }
  // A running job stops at its next stage; the answer says so with 202.
  return json_response(record->state == JobState::running ? 202 : 200, status_json(*record));
}

HttpResponse Api::list(const HttpRequest& request, const std::string& owner) {
  if (options_.api_keys.empty() && !options_.list_jobs) {
    throw ApiError(ErrorCode::not_found, "listing jobs is off without API keys, so that a job's id is the only way to it; "
                                         "start flatcutd with FLATCUT_LIST_JOBS=1 to turn it on");
  }
  std::optional<JobState> state;
  std::size_t limit = 100;
  std::string after;
  for (const auto& [name, value] : request.query) {
    if (name == "state") {
      state = jobs::parse_job_state(value);
      if (!state) throw ApiError(ErrorCode::invalid_parameter, "state must be queued, running, succeeded, failed or cancelled", {{"parameter", "state"}});
    } else if (name == "limit") {
      const bool digits = !value.empty() && value.size() <= 4 && std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (!digits || std::stoul(value) < 1 || std::stoul(value) > 1000) {
        throw ApiError(ErrorCode::invalid_parameter, "limit must be a whole number from 1 to 1000", {{"parameter", "limit"}});
      }
      limit = std::stoul(value);
    } else if (name == "after") {
      after = value;
    } else {
      throw ApiError(ErrorCode::unknown_parameter, "unknown parameter '" + name + "'; use state, limit, after", {{"parameter", name}});
    }
  }
  const std::vector<JobRecord> page = service_.list(owner, state, limit + 1, after);
  nlohmann::json jobs = nlohmann::json::array();
  for (std::size_t i = 0; i < std::min(limit, page.size()); ++i) jobs.push_back(status_json(page[i]));
  const nlohmann::json next = page.size() > limit ? nlohmann::json(page[limit - 1].id) : nlohmann::json(nullptr);
  return json_response(200, {{"jobs", jobs}, {"next", next}});
}

std::string Api::metrics_text() const {
  const jobs::ServiceMetrics m = service_.metrics();
  std::ostringstream out;
  out << (m.shared ? "# HELP flatcut_jobs Jobs of the shared queue, by state: waiting for a worker of any replica, or taken by one.\n"
                   : "# HELP flatcut_jobs Jobs the service keeps, by state.\n")
      << "# TYPE flatcut_jobs gauge\n";
  for (const auto& [state, count] : m.jobs_by_state) out << "flatcut_jobs{state=\"" << state << "\"} " << count << "\n";
  if (m.shared) {
    out << "# HELP flatcut_jobs_finished_total Jobs this replica brought to a final state, by state.\n"
           "# TYPE flatcut_jobs_finished_total counter\n";
    for (const auto& [state, count] : m.finished_here) out << "flatcut_jobs_finished_total{state=\"" << state << "\"} " << count << "\n";
    out << "# HELP flatcut_jobs_claimed_total Jobs this replica took over from a replica that stopped heartbeating.\n"
           "# TYPE flatcut_jobs_claimed_total counter\nflatcut_jobs_claimed_total " << m.claimed_here << "\n";
  }
  out << "# HELP flatcut_queue_depth Jobs waiting for a worker.\n# TYPE flatcut_queue_depth gauge\nflatcut_queue_depth " << m.queue_depth << "\n";
  out << "# HELP flatcut_workers_busy Workers running a job.\n# TYPE flatcut_workers_busy gauge\nflatcut_workers_busy " << m.running << "\n";
  out << "# HELP flatcut_store_damage Damaged stretches of the job store skipped at start (a crash's torn tail not counted).\n"
         "# TYPE flatcut_store_damage gauge\nflatcut_store_damage " << m.store_damage << "\n";
  out << "# HELP flatcut_stage_seconds Time spent in each stage of finished jobs.\n# TYPE flatcut_stage_seconds summary\n";
  for (const auto& [stage, totals] : m.stage_seconds) {
    out << "flatcut_stage_seconds_sum{stage=\"" << stage << "\"} " << totals.first << "\n";
    out << "flatcut_stage_seconds_count{stage=\"" << stage << "\"} " << totals.second << "\n";
  }
  out << "# HELP flatcut_http_responses_total HTTP responses, by status.\n# TYPE flatcut_http_responses_total counter\n";
  const std::lock_guard lock(counts_mutex_);
  for (const auto& [status, count] : responses_by_status_) out << "flatcut_http_responses_total{status=\"" << status << "\"} " << count << "\n";
  return out.str();
}

}  // namespace flatcut::api
