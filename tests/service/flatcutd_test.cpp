// The real flatcutd, started on a loopback port it picks, with a temporary data folder, and driven over
// HTTP: every input form and result format, every error code, keys and CORS, paging, the tuning
// parameters, idempotency, cancelling, deadlines, concurrency, kill -9, SIGTERM, SIGINT and the grace
// period. Jobs that a test acts on while they run are held running on purpose (HeldJobs).
// cpprestsdk defines a macro U() that breaks gtest unless told not to.
#define _TURN_OFF_PLATFORM_STRING
#include <cpprest/http_client.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "binary_builder.h"
#include "core/io/mesh_reader.h"
#include "flatcut.pb.h"
#include "server_process.h"
#include "service_calls.h"
#include "temporary_folder.h"

namespace flatcut {
namespace {

using testing::call;
using testing::HeldJobs;
using testing::patch_json;
using testing::read_file;
using testing::Reply;
using testing::ServerProcess;
using testing::submit;
using testing::TemporaryFolder;
using testing::wait_for;
using testing::wait_for_status;
using testing::wait_until_held;

std::size_t count_of(const std::string& text, const std::string& part) {
  std::size_t count = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + part.size())) ++count;
  return count;
}

const std::string cow = read_file(std::string(FLATCUT_TEST_DATA) + "/cow.obj");

TEST(Flatcutd, EveryInputFormAndEveryResultFormat) {
  const TemporaryFolder folder("forms");
  ServerProcess server(folder, {"--list-jobs", "1"});
  // Raw OBJ with query parameters.
  const Reply accepted = call(server, "POST", "/v1/jobs?units=cm", cow, "model/obj");
  ASSERT_EQ(accepted.status, 202) << accepted.body;
  const std::string id = accepted.json()["id"];
  EXPECT_EQ(accepted.headers.at("location"), "/v1/jobs/" + id);
  EXPECT_TRUE(accepted.headers.count("retry-after"));
  // JSON arrays, an embedded binary STL in base64, and protobuf arrays.
  const std::string arrays = submit(server, patch_json());
  testing::BinaryBuilder stl(std::endian::little, std::string(80, ' '));
  stl.put<std::uint32_t>(1);
  for (float v : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) stl.put(v);
  stl.put<std::uint16_t>(0);
  std::string base64;
  {
    static const char* const alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const std::string& b = stl.bytes();
    for (std::size_t i = 0; i < b.size(); i += 3) {
      const std::uint32_t chunk = (static_cast<std::uint8_t>(b[i]) << 16) | (i + 1 < b.size() ? static_cast<std::uint8_t>(b[i + 1]) << 8 : 0) |
                                  (i + 2 < b.size() ? static_cast<std::uint8_t>(b[i + 2]) : 0);
      base64 += alphabet[(chunk >> 18) & 63];
      base64 += alphabet[(chunk >> 12) & 63];
      base64 += i + 1 < b.size() ? alphabet[(chunk >> 6) & 63] : '=';
      base64 += i + 2 < b.size() ? alphabet[chunk & 63] : '=';
    }
  }
  const std::string embedded = submit(server, nlohmann::json{{"mesh", {{"format", "stl"}, {"data", base64}, {"encoding", "base64"}}}}.dump());
  flatcut::v1::JobRequest request;
  for (double c : {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0}) request.mutable_arrays()->add_positions(c);
  for (std::uint64_t i : {0u, 1u, 2u}) request.mutable_arrays()->add_indices(i);
  const std::string protobuf = submit(server, request.SerializeAsString(), "application/x-protobuf");
  for (const std::string& job : {id, arrays, embedded, protobuf}) EXPECT_EQ(wait_for(server, job)["state"], "succeeded") << job;

  const nlohmann::json document = call(server, "GET", "/v1/jobs/" + id + "/result").json();
  EXPECT_EQ(document["format"], "flatcut.result/1");
  EXPECT_EQ(document["pattern"]["faces"].size(), 5804u);
  EXPECT_EQ(document["pattern"]["units"], "cm");
  EXPECT_FALSE(document["seams"]["paths"].empty());
  EXPECT_EQ(document["metrics"]["flipped_triangles"], 0);

  const Reply pb = call(server, "GET", "/v1/jobs/" + id + "/result", {}, {}, {{"Accept", "application/x-protobuf"}});
  EXPECT_EQ(pb.headers.at("content-type"), "application/x-protobuf");
  flatcut::v1::Result result;
  ASSERT_TRUE(result.ParseFromString(pb.body));
  EXPECT_EQ(result.pattern().faces_size(), 3 * 5804);
  EXPECT_EQ(static_cast<std::size_t>(result.seams().paths_size()), document["seams"]["paths"].size());
  EXPECT_DOUBLE_EQ(result.metrics().area_distortion(), document["metrics"]["area_distortion"].get<double>());

  const Reply svg = call(server, "GET", "/v1/jobs/" + id + "/result?format=svg");
  EXPECT_EQ(svg.headers.at("content-type"), "image/svg+xml");
  EXPECT_NE(svg.body.find("<svg"), std::string::npos);
  EXPECT_NE(svg.body.find(">" + id + "</tspan>"), std::string::npos);  // every piece's label names the job
  const Reply obj = call(server, "GET", "/v1/jobs/" + id + "/result?format=obj");
  EXPECT_EQ(read_mesh(obj.body, MeshFormat::obj).polygon_count(), 5804u);
  const Reply dxf = call(server, "GET", "/v1/jobs/" + id + "/result", {}, {}, {{"Accept", "image/vnd.dxf"}});
  EXPECT_NE(dxf.body.find("POLYLINE"), std::string::npos);
  EXPECT_NE(dxf.body.find("SEAM"), std::string::npos);
  EXPECT_EQ(dxf.body.find("BLOCK\n2\nP1\n"), std::string::npos);  // Accept gives the plain DXF
  const Reply aama = call(server, "GET", "/v1/jobs/" + id + "/result?format=dxf-aama");
  EXPECT_EQ(aama.headers.at("content-type"), "image/vnd.dxf");
  EXPECT_NE(aama.body.find("BLOCK\n2\nP1\n"), std::string::npos);  // a block per piece
  EXPECT_NE(aama.body.find("Style Name: " + id), std::string::npos);
  const Reply pdf = call(server, "GET", "/v1/jobs/" + id + "/result", {}, {}, {{"Accept", "application/pdf"}});
  EXPECT_EQ(pdf.headers.at("content-type"), "application/pdf");
  EXPECT_EQ(pdf.body.rfind("%PDF-", 0), 0u);
  // Each pattern file was rendered when first asked for, once, and then kept: asked again, it comes
  // from the store as it was.
  for (const char* kind : {"svg", "obj", "dxf", "dxf-aama", "pdf"}) {
    EXPECT_EQ(count_of(server.log(), std::string("\"event\":\"render\",\"job\":\"") + id + "\",\"kind\":\"" + kind + "\""), 1u) << kind;
  }
  EXPECT_EQ(call(server, "GET", "/v1/jobs/" + id + "/result?format=svg").body, svg.body);
  EXPECT_EQ(count_of(server.log(), "\"kind\":\"svg\""), 1u);

  // The synchronous form answers the result itself.
  const Reply now = call(server, "POST", "/v1/flatten", patch_json(), "application/json", {{"Accept", "image/svg+xml"}});
  EXPECT_EQ(now.status, 200) << now.body;
  EXPECT_NE(now.body.find("<svg"), std::string::npos);
  // The page of jobs holds the four.
  const nlohmann::json page = call(server, "GET", "/v1/jobs?state=succeeded").json();
  EXPECT_EQ(page["jobs"].size(), 4u);
  EXPECT_EQ(call(server, "GET", "/v1/openapi.json").json()["openapi"], "3.0.3");
  const Reply metrics = call(server, "GET", "/metrics");
  EXPECT_NE(metrics.body.find("flatcut_jobs{state=\"succeeded\"} 4"), std::string::npos) << metrics.body;
}

int status_of_raw(const std::string& answer) { return answer.size() > 12 ? std::stoi(answer.substr(9, 3)) : 0; }

TEST(Flatcutd, EveryErrorCodeFromARealBadRequest) {
  const TemporaryFolder folder("errors");
  ServerProcess server(folder, {"--list-jobs", "1", "--max-body-mb", "1", "--max-faces", "1000", "--result-ttl-s", "2", "--workers", "1"});
  const auto code_of = [](const Reply& reply) { return reply.json().value("code", std::string()); };
  Reply r = call(server, "POST", "/v1/jobs", "{\"mesh\": [", "application/json");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(r.headers.at("content-type"), "application/problem+json");
  EXPECT_EQ(code_of(r), "malformed-json");
  EXPECT_EQ(call(server, "GET", "/v1/jobs/0123456789ab-0123456789abcdef").status, 410);  // an id from 1970
  EXPECT_EQ(call(server, "GET", "/v1/jobs/nonsense").status, 404);
  const Reply put = call(server, "PUT", "/v1/jobs", "x", "text/plain");
  EXPECT_EQ(put.status, 405);
  EXPECT_EQ(put.headers.at("allow"), "GET, POST");
  // Percent-encoding that does not decode: 400 with a problem, not a bare 500.
  const std::string bad_query = testing::raw_exchange(server.port(), "GET /v1/jobs?limit=%zz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(status_of_raw(bad_query), 400) << bad_query;
  EXPECT_NE(bad_query.find("invalid-target"), std::string::npos) << bad_query;
  r = call(server, "POST", "/v1/jobs", cow, "model/obj");
  EXPECT_EQ(r.status, 413);  // 5,804 faces over the limit of 1,000
  EXPECT_NE(r.json()["detail"].get<std::string>().find("1000"), std::string::npos) << r.body;
  EXPECT_EQ(call(server, "POST", "/v1/jobs", "x", "text/html").status, 415);
  r = call(server, "POST", "/v1/jobs", R"({"mesh": {"vertices": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0,1,7]]}})", "application/json");
  EXPECT_EQ(r.status, 422);
  EXPECT_EQ(r.json()["defects"][0]["code"], "index-out-of-range");
  r = call(server, "POST", "/v1/jobs", patch_json(), "application/json", {{"Idempotency-Key", std::string(300, 'k')}});
  EXPECT_EQ(r.status, 400);

  // Over the socket: a body without a length, a declared body over the limit (answered before it is
  // sent), a truncated body. tests/service/http_limits_test has the rest of the HTTP layer's limits.
  const std::string unframed = testing::raw_exchange(server.port(), "POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\n\r\n");
  EXPECT_EQ(status_of_raw(unframed), 411) << unframed;
  const std::string large = testing::raw_exchange(server.port(), "POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\n"
                                                                 "Content-Length: 5000000\r\n\r\n");
  EXPECT_EQ(status_of_raw(large), 413) << large;
  EXPECT_NE(large.find("1048576"), std::string::npos) << large;  // the limit is stated
  const std::string truncated = testing::raw_exchange(
      server.port(), "POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\nContent-Length: 500\r\n\r\nv 0 0 0\n", true);
  EXPECT_EQ(status_of_raw(truncated), 400) << truncated;
  EXPECT_NE(truncated.find("truncated-body"), std::string::npos) << truncated;
  // 101 header fields, one over the limit.
  std::string many_headers = "GET /v1/jobs HTTP/1.1\r\nHost: x\r\nConnection: close\r\n";
  for (int i = 0; i < 100; ++i) many_headers += "X-Field-" + std::to_string(i) + ": " + std::to_string(i) + "\r\n";
  const std::string too_many = testing::raw_exchange(server.port(), many_headers + "\r\n");
  EXPECT_EQ(status_of_raw(too_many), 431) << too_many;
  EXPECT_NE(too_many.find("headers-too-large"), std::string::npos) << too_many;

  // 406, 409 and 410 on a real job.
  const std::string id = submit(server, patch_json());
  EXPECT_EQ(wait_for(server, id)["state"], "succeeded");
  // None of the refused requests above made a job.
  const nlohmann::json listed = call(server, "GET", "/v1/jobs").json()["jobs"];
  ASSERT_EQ(listed.size(), 1u) << listed;
  EXPECT_EQ(listed[0]["id"], id);
  EXPECT_EQ(call(server, "GET", "/v1/jobs/" + id + "/result", {}, {}, {{"Accept", "text/csv"}}).status, 406);
  EXPECT_EQ(call(server, "DELETE", "/v1/jobs/" + id).status, 409);
  std::this_thread::sleep_for(std::chrono::milliseconds(3500));
  const std::string other = submit(server, patch_json(0.4));  // the worker's pass after it expires the first
  wait_for(server, other);
  // The pass runs after the job is published as finished: wait for it rather than race it.
  wait_for_status(server, "/v1/jobs/" + id, 410);
  EXPECT_EQ(call(server, "GET", "/v1/jobs/" + id + "/result").status, 410);
}

TEST(Flatcutd, ApiKeysAndCors) {
  const TemporaryFolder folder("keys");
  ServerProcess server(folder, {"--api-keys", "alpha,beta", "--cors-origins", "https://cad.example"});
  const Reply keyless = call(server, "GET", "/v1/jobs");
  EXPECT_EQ(keyless.status, 401);
  EXPECT_EQ(keyless.headers.at("www-authenticate"), "Bearer realm=\"flatcut\"");
  EXPECT_EQ(call(server, "GET", "/v1/jobs", {}, {}, {{"Authorization", "Bearer gamma"}}).status, 401);
  EXPECT_EQ(call(server, "GET", "/v1/jobs", {}, {}, {{"Authorization", "Bearer beta"}}).status, 200);
  EXPECT_EQ(call(server, "GET", "/v1/jobs", {}, {}, {{"Authorization", "bearer beta"}}).status, 200);  // any case
  EXPECT_EQ(call(server, "GET", "/v1/jobs", {}, {}, {{"Authorization", "BEARER alpha"}}).status, 200);
  EXPECT_EQ(call(server, "GET", "/healthz").status, 200);  // probes need no key
  const Reply preflight = call(server, "OPTIONS", "/v1/jobs", {}, {}, {{"Origin", "https://cad.example"}, {"Access-Control-Request-Method", "POST"}});
  EXPECT_EQ(preflight.status, 204);
  EXPECT_EQ(preflight.headers.at("access-control-allow-origin"), "https://cad.example");
  const Reply foreign = call(server, "OPTIONS", "/v1/jobs", {}, {}, {{"Origin", "https://evil.example"}});
  EXPECT_FALSE(foreign.headers.count("access-control-allow-origin"));
  // Submissions need a key as reads do; the probes and metrics stay open for the orchestrator.
  EXPECT_EQ(call(server, "POST", "/v1/jobs", patch_json(), "application/json").status, 401);
  EXPECT_EQ(call(server, "POST", "/v1/jobs", patch_json(), "application/json", {{"Authorization", "Bearer gamma"}}).status, 401);
  EXPECT_EQ(call(server, "POST", "/v1/flatten", patch_json(), "application/json").status, 401);
  const Reply keyed = call(server, "POST", "/v1/jobs", patch_json(), "application/json", {{"Authorization", "Bearer alpha"}});
  EXPECT_EQ(keyed.status, 202) << keyed.body;
  for (const char* probe : {"/healthz", "/readyz", "/metrics"}) EXPECT_EQ(call(server, "GET", probe).status, 200) << probe;
  // An ordinary answer to an allowed origin carries the allowance too, a 401 included.
  const Reply ordinary = call(server, "GET", "/v1/jobs", {}, {}, {{"Origin", "https://cad.example"}, {"Authorization", "Bearer alpha"}});
  EXPECT_EQ(ordinary.headers.at("access-control-allow-origin"), "https://cad.example");
  const Reply refused = call(server, "GET", "/v1/jobs", {}, {}, {{"Origin", "https://cad.example"}});
  EXPECT_EQ(refused.status, 401);
  EXPECT_EQ(refused.headers.at("access-control-allow-origin"), "https://cad.example");
}

// Issue 26: a newcomer who opened / saw a 404. The viewer's files are served from the binary, without a
// key (the page sends the key with its API calls), revalidated by ETag.
TEST(Flatcutd, ServesTheViewerWithoutAKey) {
  const TemporaryFolder folder("viewer");
  ServerProcess server(folder, {"--api-keys", "alpha"});
  const Reply page = call(server, "GET", "/");
  ASSERT_EQ(page.status, 200);
  EXPECT_EQ(page.headers.at("content-type"), "text/html; charset=utf-8");
  EXPECT_EQ(page.body, read_file(std::string(FLATCUT_TEST_DATA) + "/../../server/web/index.html"));
  EXPECT_NE(page.headers.at("content-security-policy").find("default-src 'self'"), std::string::npos);
  EXPECT_EQ(call(server, "GET", "/app/index.html").body, page.body);
  // The page runs the JS client that clients/js ships, byte for byte.
  const Reply client = call(server, "GET", "/app/flatcut.js");
  EXPECT_EQ(client.headers.at("content-type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(client.body, read_file(std::string(FLATCUT_TEST_DATA) + "/../../clients/js/flatcut.js"));
  const Reply three = call(server, "GET", "/app/vendor/three.module.min.js");
  EXPECT_EQ(three.status, 200);
  EXPECT_GT(three.body.size(), 500'000u);
  // Revalidation: the same ETag is a 304 without a body; another is the file again.
  const std::string etag = client.headers.at("etag");
  const Reply unchanged = call(server, "GET", "/app/flatcut.js", {}, {}, {{"If-None-Match", etag}});
  EXPECT_EQ(unchanged.status, 304);
  EXPECT_TRUE(unchanged.body.empty());
  EXPECT_EQ(call(server, "GET", "/app/flatcut.js", {}, {}, {{"If-None-Match", "\"other\""}}).status, 200);
  EXPECT_EQ(call(server, "HEAD", "/").status, 200);
  const Reply missing = call(server, "GET", "/app/nothing.js");
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(missing.headers.at("content-type"), "application/problem+json");
  EXPECT_EQ(call(server, "POST", "/", "x", "text/plain").status, 405);
  EXPECT_EQ(call(server, "GET", "/v1/jobs").status, 401);  // the API still needs its key
}

// Issue 21: any key could read, cancel and list every key's jobs. A job belongs to the key that made it.
TEST(Flatcutd, EachApiKeySeesOnlyItsOwnJobs) {
  const TemporaryFolder folder("owners");
  const std::map<std::string, std::string> alpha = {{"Authorization", "Bearer alpha"}}, beta = {{"Authorization", "Bearer beta"}};
  std::string id;
  {
    ServerProcess server(folder, {"--api-keys", "alpha,beta"});
    const Reply made = call(server, "POST", "/v1/jobs", patch_json(), "application/json", alpha);
    ASSERT_EQ(made.status, 202) << made.body;
    id = made.json()["id"];
    for (int i = 0; i < 600 && call(server, "GET", "/v1/jobs/" + id, {}, {}, alpha).json()["state"] != "succeeded"; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    EXPECT_EQ(call(server, "GET", "/v1/jobs/" + id + "/result", {}, {}, alpha).status, 200);
  }
  // After a restart too: the store keeps the owner (a digest of the key, not the key).
  ServerProcess server(folder, {"--api-keys", "alpha,beta"});
  for (const auto& store_file : std::filesystem::recursive_directory_iterator(server.data_dir())) {
    if (!store_file.is_regular_file()) continue;
    EXPECT_EQ(read_file(store_file.path().string()).find("alpha"), std::string::npos) << store_file.path();
  }
  EXPECT_EQ(call(server, "GET", "/v1/jobs/" + id, {}, {}, alpha).status, 200);
  const Reply foreign = call(server, "GET", "/v1/jobs/" + id, {}, {}, beta);
  EXPECT_EQ(foreign.status, 404);
  EXPECT_EQ(foreign.json()["code"], "job-not-found");
  EXPECT_EQ(call(server, "GET", "/v1/jobs/" + id + "/result", {}, {}, beta).status, 404);
  EXPECT_EQ(call(server, "DELETE", "/v1/jobs/" + id, {}, {}, beta).status, 404);
  EXPECT_EQ(call(server, "GET", "/v1/jobs", {}, {}, alpha).json()["jobs"].size(), 1u);
  EXPECT_EQ(call(server, "GET", "/v1/jobs", {}, {}, beta).json()["jobs"].size(), 0u);
  // The same Idempotency-Key from two keys makes two jobs, and neither learns of the other's.
  auto with_key = [](std::map<std::string, std::string> headers) {
    headers["Idempotency-Key"] = "order-17";
    return headers;
  };
  const Reply first = call(server, "POST", "/v1/jobs", patch_json(0.1), "application/json", with_key(alpha));
  const Reply second = call(server, "POST", "/v1/jobs", patch_json(0.2), "application/json", with_key(beta));
  ASSERT_EQ(first.status, 202) << first.body;
  ASSERT_EQ(second.status, 202) << second.body;
  EXPECT_NE(first.json()["id"], second.json()["id"]);
  EXPECT_FALSE(second.headers.count("idempotent-replayed"));
  EXPECT_EQ(call(server, "POST", "/v1/jobs", patch_json(0.1), "application/json", with_key(alpha)).json()["id"], first.json()["id"]);
}

TEST(Flatcutd, WithoutApiKeysListingJobsIsOffUnlessAskedFor) {
  const TemporaryFolder folder("listing-off");
  ServerProcess server(folder);
  const Reply off = call(server, "GET", "/v1/jobs");
  EXPECT_EQ(off.status, 404);
  EXPECT_NE(off.json()["detail"].get<std::string>().find("FLATCUT_LIST_JOBS=1"), std::string::npos) << off.body;
  const std::string id = submit(server, patch_json());
  EXPECT_EQ(call(server, "GET", "/v1/jobs/" + id).status, 200);  // the id is the way to a job
}

TEST(Flatcutd, CorsForAnyOrigin) {
  const TemporaryFolder folder("cors-any");
  ServerProcess server(folder, {"--cors-origins", "*"});
  const Reply preflight = call(server, "OPTIONS", "/v1/jobs", {}, {},
                               {{"Origin", "https://anywhere.example"}, {"Access-Control-Request-Method", "POST"},
                                {"Access-Control-Request-Headers", "content-type, idempotency-key"}});
  EXPECT_EQ(preflight.status, 204);
  EXPECT_EQ(preflight.headers.at("access-control-allow-origin"), "*");
  EXPECT_NE(preflight.headers.at("access-control-allow-methods").find("POST"), std::string::npos);
  const Reply submitted = call(server, "POST", "/v1/jobs", patch_json(), "application/json", {{"Origin", "https://other.example"}});
  EXPECT_EQ(submitted.status, 202);
  EXPECT_EQ(submitted.headers.at("access-control-allow-origin"), "*");
  EXPECT_FALSE(call(server, "GET", "/v1/jobs").headers.count("access-control-allow-origin"));  // no Origin, no CORS
}

TEST(Flatcutd, ListsJobsPageByPage) {
  const TemporaryFolder folder("paging");
  ServerProcess server(folder, {"--workers", "1", "--list-jobs", "1"});
  std::vector<std::string> ids;
  for (int i = 0; i < 5; ++i) ids.push_back(submit(server, patch_json(0.1 * (i + 1))));
  std::vector<std::string> listed;
  std::string after;
  int pages = 0;
  do {
    const nlohmann::json page = call(server, "GET", "/v1/jobs?limit=2" + (after.empty() ? "" : "&after=" + after)).json();
    ASSERT_LE(page["jobs"].size(), 2u);
    for (const auto& job : page["jobs"]) listed.push_back(job["id"]);
    after = page["next"].is_null() ? "" : page["next"].get<std::string>();
    ASSERT_LT(++pages, 10);
  } while (!after.empty());
  EXPECT_EQ(pages, 3);
  EXPECT_EQ(listed, ids);  // oldest first, each once
  for (const std::string& id : ids) wait_for(server, id);
  const nlohmann::json succeeded = call(server, "GET", "/v1/jobs?state=succeeded&limit=10").json();
  EXPECT_EQ(succeeded["jobs"].size(), 5u);
  EXPECT_TRUE(succeeded["next"].is_null());
  EXPECT_EQ(call(server, "GET", "/v1/jobs?limit=0").status, 422);
}

// The parameters that change how a job runs, through the query and through the JSON envelope: each
// reaches the job (the result's params say so) and changes what it does where it should.
TEST(Flatcutd, TuningParametersReachTheJob) {
  const TemporaryFolder folder("tuning");
  ServerProcess server(folder, {"--workers", "2"});
  const std::string tuned = submit(server, cow, "model/obj");  // the defaults, to compare with
  const Reply queried = call(server, "POST", "/v1/jobs?epsilon=2&map=exact&round_iterations=3&injective_fallback=false", cow, "model/obj");
  ASSERT_EQ(queried.status, 202) << queried.body;
  nlohmann::json body = nlohmann::json::parse(patch_json());
  body["params"] = {{"epsilon", 0.05}, {"map", "basic"}, {"round_iterations", 5}, {"injective_fallback", false}};
  const std::string enveloped = submit(server, body.dump());
  for (const std::string& id : {tuned, queried.json()["id"].get<std::string>(), enveloped}) {
    EXPECT_EQ(wait_for(server, id)["state"], "succeeded") << id;
  }
  const nlohmann::json plain = call(server, "GET", "/v1/jobs/" + tuned + "/result").json();
  const nlohmann::json query = call(server, "GET", "/v1/jobs/" + queried.json()["id"].get<std::string>() + "/result").json();
  const nlohmann::json json = call(server, "GET", "/v1/jobs/" + enveloped + "/result").json();
  EXPECT_EQ(query["params"]["epsilon"], 2.0);
  EXPECT_EQ(query["params"]["map"], "exact");
  EXPECT_EQ(query["params"]["round_iterations"], 3);
  EXPECT_EQ(query["params"]["injective_fallback"], false);
  EXPECT_EQ(query["curvature"]["epsilon"], 2.0);  // the absolute threshold replaced the ratio
  EXPECT_NE(query["curvature"]["candidates"].size(), plain["curvature"]["candidates"].size());
  // The cow by default needs the injective pass; with it turned off the pass does not run.
  EXPECT_TRUE(plain["flattening"]["injective_pass"].get<bool>());
  EXPECT_FALSE(query["flattening"]["injective_pass"].get<bool>());
  EXPECT_EQ(json["params"]["epsilon"], 0.05);
  EXPECT_EQ(json["params"]["map"], "basic");
  EXPECT_EQ(json["params"]["round_iterations"], 5);
  EXPECT_EQ(json["params"]["injective_fallback"], false);
}

// Issue 24: the designer's seams. Given by query or JSON, they are the result's user seams, and every
// file drawn from the stored job has them; a seam the mesh cannot take is a 422 at submission that names
// its path and point.
TEST(Flatcutd, GivenSeamsAreCutAndAWrongOneIsRefusedAtSubmission) {
  const TemporaryFolder folder("seams");
  ServerProcess server(folder, {"--workers", "1"});
  // The patch's 7 x 7 grid (as OBJ, for the query form): row 0 is ids 0..6; its middle column 3, 10,
  // ..., 45 crosses the patch.
  std::string patch_obj;
  const nlohmann::json patch = nlohmann::json::parse(patch_json())["mesh"];
  for (const auto& v : patch["vertices"]) patch_obj += "v " + v[0].dump() + " " + v[1].dump() + " " + v[2].dump() + "\n";
  for (const auto& f : patch["faces"]) {
    patch_obj += "f " + std::to_string(f[0].get<int>() + 1) + " " + std::to_string(f[1].get<int>() + 1) + " " + std::to_string(f[2].get<int>() + 1) + "\n";
  }
  const Reply queried = call(server, "POST", "/v1/jobs?seams=3,10,17,24,31,38,45&auto_cuts=false", patch_obj, "model/obj");
  ASSERT_EQ(queried.status, 202) << queried.body;
  nlohmann::json body = nlohmann::json::parse(patch_json());
  body["params"] = {{"seams", "3,45"}, {"auto_cuts", false}};  // two points, joined by the shortest path
  const std::string enveloped = submit(server, body.dump());
  const std::string id = queried.json()["id"];
  ASSERT_EQ(wait_for(server, id)["state"], "succeeded");
  ASSERT_EQ(wait_for(server, enveloped)["state"], "succeeded");
  const nlohmann::json result = call(server, "GET", "/v1/jobs/" + id + "/result").json();
  ASSERT_EQ(result["seams"]["paths"].size(), 1u);
  EXPECT_EQ(result["seams"]["paths"][0]["reason"], "user");
  EXPECT_EQ(result["seams"]["paths"][0]["vertices"], nlohmann::json({3, 10, 17, 24, 31, 38, 45}));
  EXPECT_EQ(result["seams"]["paths"][0]["joined_gaps"], 0);
  EXPECT_EQ(result["params"]["seams"], "3,10,17,24,31,38,45");
  EXPECT_EQ(result["params"]["auto_cuts"], false);
  EXPECT_EQ(result["pattern"]["pieces"].size(), 2u);  // the seam runs rim to rim: two halves
  const nlohmann::json joined = call(server, "GET", "/v1/jobs/" + enveloped + "/result").json();
  EXPECT_EQ(joined["seams"]["paths"][0]["joined_gaps"], 1);
  EXPECT_EQ(joined["seams"]["paths"][0]["vertices"].front(), 3);
  EXPECT_EQ(joined["seams"]["paths"][0]["vertices"].back(), 45);
  // The files made from the stored job draw the given seam (the SVG marks seams by their reason).
  const Reply svg = call(server, "GET", "/v1/jobs/" + id + "/result?format=svg");
  EXPECT_EQ(svg.status, 200) << svg.body;
  const Reply pb = call(server, "GET", "/v1/jobs/" + id + "/result?format=protobuf");
  EXPECT_EQ(pb.status, 200);
  // A given seam partly along the rim (0-1-2-3, outline already) is rebuilt from the stored job too.
  const Reply along = call(server, "POST", "/v1/jobs?seams=0,1,2,3,10,17,24,31,38,45&auto_cuts=false", patch_obj, "model/obj");
  ASSERT_EQ(along.status, 202) << along.body;
  const std::string along_id = along.json()["id"];
  ASSERT_EQ(wait_for(server, along_id)["state"], "succeeded");
  EXPECT_EQ(call(server, "GET", "/v1/jobs/" + along_id + "/result?format=dxf-aama").status, 200);

  const Reply missing = call(server, "POST", "/v1/jobs?seams=0,1;3,4900", patch_obj, "model/obj");
  EXPECT_EQ(missing.status, 422) << missing.body;
  EXPECT_EQ(missing.json()["code"], "invalid-parameter");
  EXPECT_NE(missing.json()["detail"].get<std::string>().find("seams: path 1, point 1: vertex 4900 does not exist"), std::string::npos)
      << missing.body;
  const Reply off = call(server, "POST", "/v1/jobs?seams=0,50:50:50", patch_obj, "model/obj");
  EXPECT_EQ(off.status, 422);
  EXPECT_NE(off.json()["detail"].get<std::string>().find("point 1: the point is not on the mesh"), std::string::npos) << off.body;
  const Reply textureless = call(server, "POST", "/v1/jobs?seams_from=uv", patch_obj, "model/obj");
  EXPECT_EQ(textureless.status, 422);
  EXPECT_NE(textureless.json()["detail"].get<std::string>().find("seams_from uv: the obj file gives no texture coordinates"),
            std::string::npos) << textureless.body;
  const Reply malformed = call(server, "POST", "/v1/jobs?seams=0;1", patch_obj, "model/obj");
  EXPECT_EQ(malformed.status, 422);
  EXPECT_EQ(malformed.json()["parameter"], "seams") << malformed.body;
}

// Issue 24: forbidden regions. The patch's middle column forbidden under a strain bound that calls for
// cuts: none of them touches the column, and the result counts the region's vertices; an id the mesh
// does not have is a 422 at submission naming it, a malformed region one naming the parameter.
TEST(Flatcutd, AForbiddenRegionKeepsFlatcutsCutsOutAndAWrongOneIsRefused) {
  const TemporaryFolder folder("forbidden");
  ServerProcess server(folder, {"--workers", "1"});
  nlohmann::json body = nlohmann::json::parse(patch_json());
  body["params"] = {{"forbidden", "vertices:3,10,17,24,31,38,45"}, {"max_strain", 0.001}};
  const std::string id = submit(server, body.dump());
  ASSERT_EQ(wait_for(server, id)["state"], "succeeded");
  const nlohmann::json result = call(server, "GET", "/v1/jobs/" + id + "/result").json();
  EXPECT_EQ(result["params"]["forbidden"], "vertices:3,10,17,24,31,38,45");
  EXPECT_EQ(result["seams"]["forbidden_vertices"], 7);
  EXPECT_EQ(result["seams"]["forbidden_crossings"], 0);
  for (const auto& path : result["seams"]["paths"]) {
    for (const auto& v : path["vertices"]) EXPECT_NE(v.get<int>() % 7, 3) << path.dump();
  }
  body["params"] = {{"forbidden", "faces:0-4900"}};
  const Reply missing = call(server, "POST", "/v1/jobs", body.dump(), "application/json");
  EXPECT_EQ(missing.status, 422) << missing.body;
  EXPECT_EQ(missing.json()["parameter"], "forbidden") << missing.body;
  EXPECT_NE(missing.json()["detail"].get<std::string>().find("forbidden: faces 0-4900: face 72 does not exist"), std::string::npos)
      << missing.body;
  body["params"] = {{"forbidden", "faces:9-1"}};
  const Reply malformed = call(server, "POST", "/v1/jobs", body.dump(), "application/json");
  EXPECT_EQ(malformed.status, 422);
  EXPECT_EQ(malformed.json()["parameter"], "forbidden") << malformed.body;
}

// Issue 24: symmetry. A patch that is its own mirror image across x = 3 (heights and diagonals
// mirrored), under a strain bound that calls for cuts: every seam edge's image is a seam edge, and
// every piece names its image; the ordinary patch, which is not symmetric, is a 422 at submission
// naming a vertex and the parameter, and a plane not of the form one naming the parameter.
TEST(Flatcutd, ASymmetryPlaneMirrorsTheSeamsAndAnAsymmetricMeshIsRefused) {
  const TemporaryFolder folder("symmetry");
  ServerProcess server(folder, {"--workers", "1"});
  const int n = 6;
  nlohmann::json vertices = nlohmann::json::array(), faces = nlohmann::json::array();
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) vertices.push_back({i, j, 0.8 * std::cos((i - 3) * 0.6) * std::cos(j * 0.5)});
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j;
      if (i < n / 2) {
        faces.push_back({a, a + n + 1, a + n + 2});
        faces.push_back({a, a + n + 2, a + 1});
      } else {
        faces.push_back({a, a + n + 1, a + 1});
        faces.push_back({a + 1, a + n + 1, a + n + 2});
      }
    }
  }
  nlohmann::json body = {{"mesh", {{"vertices", vertices}, {"faces", faces}}}, {"params", {{"symmetry", "1,0,0,3"}, {"max_strain", 0.001}}}};
  const std::string id = submit(server, body.dump());
  ASSERT_EQ(wait_for(server, id)["state"], "succeeded");
  const nlohmann::json result = call(server, "GET", "/v1/jobs/" + id + "/result").json();
  EXPECT_EQ(result["params"]["symmetry"], "1,0,0,3");
  const auto image = [&](int v) { return (n - v / (n + 1)) * (n + 1) + v % (n + 1); };
  std::set<std::pair<int, int>> edges;
  for (const auto& edge : result["seams"]["edges"]) edges.insert(std::minmax(edge[0].get<int>(), edge[1].get<int>()));
  EXPECT_FALSE(edges.empty());
  for (const auto& [a, b] : edges) EXPECT_TRUE(edges.count(std::minmax(image(a), image(b)))) << a << "-" << b;
  for (const auto& piece : result["flattening"]["pieces"]) {
    ASSERT_TRUE(piece.contains("mirror")) << piece.dump();
    EXPECT_EQ(piece["mirror"]["deviation"], 0.0);
  }
  nlohmann::json asymmetric = nlohmann::json::parse(patch_json());
  asymmetric["params"] = {{"symmetry", "1,0,0,3"}};
  const Reply refused = call(server, "POST", "/v1/jobs", asymmetric.dump(), "application/json");
  EXPECT_EQ(refused.status, 422) << refused.body;
  EXPECT_EQ(refused.json()["parameter"], "symmetry") << refused.body;
  EXPECT_NE(refused.json()["detail"].get<std::string>().find("symmetry: the mesh is not its own mirror image across the plane: input vertex"),
            std::string::npos)
      << refused.body;
  asymmetric["params"] = {{"symmetry", "1,0"}};
  const Reply malformed = call(server, "POST", "/v1/jobs", asymmetric.dump(), "application/json");
  EXPECT_EQ(malformed.status, 422);
  EXPECT_EQ(malformed.json()["parameter"], "symmetry") << malformed.body;
}

// Issue 24: re-flattening. A job given seams_from=result and an earlier job's id cuts an edited patch
// (its heights changed, its triangles the same) along the earlier seams into the same pieces and
// nothing else; an unknown job, one without seams_from=result, and a patch of other triangles are
// 422s naming the parameter.
TEST(Flatcutd, ReFlatteningAnEditedMeshKeepsTheEarlierJobsPieces) {
  const TemporaryFolder folder("earlier");
  ServerProcess server(folder, {"--workers", "1"});
  nlohmann::json body = nlohmann::json::parse(patch_json());
  body["params"] = {{"max_strain", 0.001}};
  const std::string first = submit(server, body.dump());
  ASSERT_EQ(wait_for(server, first)["state"], "succeeded");
  const nlohmann::json earlier = call(server, "GET", "/v1/jobs/" + first + "/result").json();
  ASSERT_GT(earlier["seams"]["paths"].size(), 0u);
  nlohmann::json edited = nlohmann::json::parse(patch_json(0.6));
  edited["params"] = {{"seams_from", "result"}, {"seams_result", first}};
  const std::string again = submit(server, edited.dump());
  ASSERT_EQ(wait_for(server, again)["state"], "succeeded");
  const nlohmann::json result = call(server, "GET", "/v1/jobs/" + again + "/result").json();
  EXPECT_EQ(result["seams"]["edges"], earlier["seams"]["edges"]);
  EXPECT_EQ(result["pattern"]["piece"], earlier["pattern"]["piece"]);
  EXPECT_EQ(result["params"]["auto_cuts"], false);
  EXPECT_EQ(result["flattening"]["strain_cuts"], 0);
  EXPECT_NE(result["pattern"]["vertices"], earlier["pattern"]["vertices"]);  // flattened anew

  edited["params"] = {{"seams_from", "result"}, {"seams_result", "j-nothere"}};
  Reply refused = call(server, "POST", "/v1/jobs", edited.dump(), "application/json");
  EXPECT_EQ(refused.status, 422) << refused.body;
  EXPECT_EQ(refused.json()["parameter"], "seams_result");
  EXPECT_NE(refused.json()["detail"].get<std::string>().find("seams_result: no job j-nothere"), std::string::npos) << refused.body;
  edited["params"] = {{"seams_result", first}};
  refused = call(server, "POST", "/v1/jobs", edited.dump(), "application/json");
  EXPECT_EQ(refused.status, 422);
  EXPECT_NE(refused.json()["detail"].get<std::string>().find("it needs seams_from=result"), std::string::npos) << refused.body;
  nlohmann::json other = nlohmann::json::parse(patch_json());
  other["mesh"]["faces"][0] = {0, 8, 2};
  other["params"] = {{"seams_from", "result"}, {"seams_result", first}};
  refused = call(server, "POST", "/v1/jobs", other.dump(), "application/json");
  EXPECT_EQ(refused.status, 422);
  EXPECT_NE(refused.json()["detail"].get<std::string>().find("connectivity differs"), std::string::npos) << refused.body;
}

// Issue 24: the grain and the fabric. Each piece reports the grain it was turned by and its warp and
// weft strain, in JSON and protobuf; a face the mesh does not have is a 422 at submission naming the
// item.
TEST(Flatcutd, PiecesReportTheirGrainAndAWrongOneIsRefused) {
  const TemporaryFolder folder("grain");
  ServerProcess server(folder, {"--workers", "1"});
  nlohmann::json body = nlohmann::json::parse(patch_json());
  body["params"] = {{"grain", "1,1,0"}, {"max_strain_warp", 0.02}, {"max_strain_weft", 0.1}};
  const std::string id = submit(server, body.dump());
  ASSERT_EQ(wait_for(server, id)["state"], "succeeded");
  const nlohmann::json result = call(server, "GET", "/v1/jobs/" + id + "/result").json();
  EXPECT_EQ(result["params"]["grain"], "1,1,0");
  for (const auto& piece : result["flattening"]["pieces"]) {
    EXPECT_EQ(piece["grain"]["from"], "given") << piece.dump();
    EXPECT_EQ(piece["grain"]["direction"], nlohmann::json({1.0, 1.0, 0.0}));
    EXPECT_LT(piece["grain"]["spread_degrees"].get<double>(), 30.0);
    EXPECT_TRUE(piece["fabric"]["warp"]["at_quantile"].is_number()) << piece.dump();
    EXPECT_TRUE(piece["fabric"]["weft"]["largest"].is_number()) << piece.dump();
  }
  EXPECT_EQ(result["params"]["max_strain_warp"], 0.02);
  EXPECT_EQ(call(server, "GET", "/v1/jobs/" + id + "/result?format=protobuf").status, 200);
  body["params"] = {{"grain", "0,1,0;200:1,0,0"}};
  const Reply missing = call(server, "POST", "/v1/jobs", body.dump(), "application/json");
  EXPECT_EQ(missing.status, 422) << missing.body;
  EXPECT_NE(missing.json()["detail"].get<std::string>().find("grain: item 1: face 200 does not exist"), std::string::npos) << missing.body;
  body["params"] = {{"grain", "0,0,0"}};
  const Reply zero = call(server, "POST", "/v1/jobs", body.dump(), "application/json");
  EXPECT_EQ(zero.status, 422);
  EXPECT_EQ(zero.json()["parameter"], "grain") << zero.body;
}

// The production files a job's parameters ask for: the marker with nest_width (its length and
// utilisation in the result, its SVG and DXF), the PDF on the job's paper; no marker without one.
TEST(Flatcutd, MarkerAndPrintFollowTheJobsParameters) {
  const TemporaryFolder folder("marker");
  ServerProcess server(folder, {"--workers", "2"});
  const std::string plain = submit(server, patch_json());
  const Reply nested =
      call(server, "POST", "/v1/jobs?nest_width=40&nest_gap=1&paper=plotter&seam_allowance=0.5&seam_allowances=0:0.8", cow, "model/obj");
  ASSERT_EQ(nested.status, 202) << nested.body;
  const std::string id = nested.json()["id"];
  for (const std::string& job : {plain, id}) EXPECT_EQ(wait_for(server, job)["state"], "succeeded") << job;
  const nlohmann::json result = call(server, "GET", "/v1/jobs/" + id + "/result").json();
  const nlohmann::json& marker = result["pattern"]["marker"];
  EXPECT_TRUE(marker["nested"].get<bool>()) << marker.dump();
  EXPECT_EQ(marker["width"], 40.0);
  EXPECT_GT(marker["utilisation"].get<double>(), 0.1);
  EXPECT_EQ(marker["pieces"].size(), result["pattern"]["pieces"].size());
  EXPECT_EQ(result["seams"]["paths"][0]["allowance"], 0.8);
  EXPECT_EQ(result["seams"]["paths"][1]["allowance"], 0.5);
  const Reply unreadable = call(server, "POST", "/v1/jobs?seam_allowances=0-0.8", cow, "model/obj");
  EXPECT_EQ(unreadable.status, 422);
  EXPECT_EQ(unreadable.json()["parameter"], "seam_allowances") << unreadable.body;
  const Reply svg = call(server, "GET", "/v1/jobs/" + id + "/result?format=marker-svg");
  EXPECT_EQ(svg.status, 200);
  EXPECT_NE(svg.body.find("<rect id=\"strip\""), std::string::npos);
  EXPECT_NE(call(server, "GET", "/v1/jobs/" + id + "/result?format=marker-dxf").body.find("STRIP"), std::string::npos);
  const Reply pdf = call(server, "GET", "/v1/jobs/" + id + "/result", {}, {}, {{"Accept", "application/pdf"}});
  EXPECT_EQ(pdf.headers.at("content-type"), "application/pdf");
  EXPECT_EQ(pdf.body.rfind("%PDF-", 0), 0u);
  const Reply none = call(server, "GET", "/v1/jobs/" + plain + "/result?format=marker-svg");
  EXPECT_EQ(none.status, 404);
  EXPECT_EQ(none.json()["code"], "not-found");
  EXPECT_NE(none.json()["detail"].get<std::string>().find("nest_width"), std::string::npos) << none.body;
  EXPECT_FALSE(call(server, "GET", "/v1/jobs/" + plain + "/result").json()["pattern"].contains("marker"));
}

// Eight clients asking at once for a file not made yet get the same bytes from one rendering.
TEST(Flatcutd, RequestsAtOnceForANewFileShareOneRendering) {
  const TemporaryFolder folder("render-once");
  ServerProcess server(folder, {"--workers", "1"});
  const Reply accepted = call(server, "POST", "/v1/jobs", cow, "model/obj");
  ASSERT_EQ(accepted.status, 202) << accepted.body;
  const std::string id = accepted.json()["id"];
  ASSERT_EQ(wait_for(server, id)["state"], "succeeded");
  std::vector<Reply> replies(8);
  std::vector<std::thread> clients;
  for (Reply& reply : replies) {
    clients.emplace_back([&] { reply = call(server, "GET", "/v1/jobs/" + id + "/result?format=pdf"); });
  }
  for (std::thread& client : clients) client.join();
  for (const Reply& reply : replies) {
    EXPECT_EQ(reply.status, 200) << reply.body;
    EXPECT_EQ(reply.body, replies[0].body);
  }
  EXPECT_EQ(replies[0].body.rfind("%PDF-", 0), 0u);
  EXPECT_EQ(count_of(server.log(), "\"event\":\"render\""), 1u) << server.log();
}

// The jobs below are the small patch, held running on purpose: their outcome does not depend on how
// long a job takes.
TEST(Flatcutd, IdempotentRetriesAndQueueLimits) {
  const TemporaryFolder folder("idempotency");
  const HeldJobs held(folder);
  ServerProcess server(folder, held.flags({"--workers", "1", "--queue-max", "1"}));
  const Reply first = call(server, "POST", "/v1/jobs", patch_json(), "application/json", {{"Idempotency-Key", "patch-1"}});
  ASSERT_EQ(first.status, 202);
  const Reply retry = call(server, "POST", "/v1/jobs", patch_json(), "application/json", {{"Idempotency-Key", "patch-1"}});
  EXPECT_EQ(retry.status, 202);
  EXPECT_EQ(retry.json()["id"], first.json()["id"]);
  EXPECT_EQ(retry.headers.at("idempotent-replayed"), "true");
  const Reply reused = call(server, "POST", "/v1/jobs", patch_json(0.5), "application/json", {{"Idempotency-Key", "patch-1"}});
  EXPECT_EQ(reused.status, 422);
  EXPECT_EQ(reused.json()["code"], "idempotency-key-reused");
  wait_until_held(server, first.json()["id"]);
  // One running, one queued fills the queue of 1: the next is refused with Retry-After.
  EXPECT_EQ(call(server, "POST", "/v1/jobs", patch_json(0.6), "application/json").status, 202);
  const Reply full = call(server, "POST", "/v1/jobs", patch_json(0.7), "application/json");
  EXPECT_EQ(full.status, 429);
  EXPECT_EQ(full.json()["code"], "queue-full");
  EXPECT_TRUE(full.headers.count("retry-after"));
  held.release();
  EXPECT_EQ(wait_for(server, first.json()["id"])["state"], "succeeded");
}

TEST(Flatcutd, CancelQueuedAndRunningJobs) {
  const TemporaryFolder folder("cancel");
  const HeldJobs held(folder);
  ServerProcess server(folder, held.flags({"--workers", "1"}));
  const std::string running = submit(server, patch_json());
  const std::string queued = submit(server, patch_json(0.4));
  wait_until_held(server, running);
  const Reply cancelled = call(server, "DELETE", "/v1/jobs/" + queued);
  EXPECT_EQ(cancelled.status, 200);
  EXPECT_EQ(cancelled.json()["state"], "cancelled");
  const Reply stopping = call(server, "DELETE", "/v1/jobs/" + running);
  EXPECT_EQ(stopping.status, 202);
  EXPECT_EQ(wait_for(server, running)["state"], "cancelled");
  EXPECT_EQ(call(server, "GET", "/v1/jobs/" + running + "/result").status, 409);
  // Final states never change.
  EXPECT_EQ(call(server, "GET", "/v1/jobs/" + queued).json()["state"], "cancelled");
}

TEST(Flatcutd, ARunningJobPastItsTimeLimitFailsWithDeadlineExceeded) {
  const TemporaryFolder folder("deadline");
  const HeldJobs held(folder);
  ServerProcess server(folder, held.flags({"--workers", "1", "--job-timeout-s", "1"}));
  const nlohmann::json status = wait_for(server, submit(server, patch_json()));
  EXPECT_EQ(status["state"], "failed");
  EXPECT_EQ(status["error"]["code"], "deadline-exceeded");
  EXPECT_NE(status["error"]["detail"].get<std::string>().find("1 s"), std::string::npos) << status;
}

TEST(Flatcutd, ASynchronousFlattenPastItsLimitIs504) {
  const TemporaryFolder folder("sync-deadline");
  const HeldJobs held(folder);
  ServerProcess server(folder, held.flags({"--sync-timeout-s", "1"}));
  const Reply late = call(server, "POST", "/v1/flatten", patch_json(), "application/json");
  EXPECT_EQ(late.status, 504);
  EXPECT_EQ(late.json()["code"], "deadline-exceeded");
  held.release();
  EXPECT_EQ(call(server, "POST", "/v1/flatten", patch_json(), "application/json").status, 200);
}

TEST(Flatcutd, ThreeHundredJobsFromEightThreadsNoneLostOrDuplicated) {
  const TemporaryFolder folder("load");
  ServerProcess server(folder, {"--workers", "2", "--list-jobs", "1"});
  std::mutex mutex;
  std::vector<std::string> ids;
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      for (int k = t; k < 300; k += 8) {
        const Reply reply = call(server, "POST", "/v1/jobs", patch_json(0.1 + 0.001 * k), "application/json");
        const std::lock_guard lock(mutex);
        if (reply.status == 202) ids.push_back(reply.json()["id"]);
      }
    });
  }
  for (auto& thread : threads) thread.join();
  ASSERT_EQ(ids.size(), 300u);
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), 300u);
  for (const std::string& id : ids) EXPECT_EQ(wait_for(server, id)["state"], "succeeded");
  EXPECT_EQ(call(server, "GET", "/v1/jobs?limit=1000").json()["jobs"].size(), 300u);
}

TEST(Flatcutd, KillNineThenRestartFinishesEveryAcceptedJob) {
  const TemporaryFolder folder("kill");
  std::vector<std::string> ids;
  {
    const HeldJobs held(folder);
    ServerProcess server(folder, held.flags({"--workers", "1"}));
    for (int i = 0; i < 3; ++i) ids.push_back(submit(server, patch_json(0.1 * (i + 1))));
    wait_until_held(server, ids[0]);
    server.stop(SIGKILL);
  }
  ServerProcess restarted(folder, {"--workers", "2"});
  for (const std::string& id : ids) EXPECT_EQ(wait_for(restarted, id)["state"], "succeeded") << id;
  EXPECT_EQ(call(restarted, "GET", "/v1/jobs/" + ids[0]).json()["attempts"], 2);  // killed running, run again
  EXPECT_EQ(call(restarted, "GET", "/v1/jobs/" + ids[1]).json()["attempts"], 1);  // was queued
}

// Issue 21's measurement was 17 of 20 finished jobs lost to one flipped bit: now a damaged entry costs
// that entry, and a job that lost a result runs again from its input.
TEST(Flatcutd, FlippedBytesInTheJobStoreLoseNoFinishedJob) {
  const TemporaryFolder folder("flipped");
  std::vector<std::string> ids;
  {
    ServerProcess server(folder, {"--workers", "2"});
    for (int i = 0; i < 20; ++i) {
      ids.push_back(submit(server, patch_json(0.1 + 0.01 * i)));
      // The fourth job's SVG rendered and kept amid the other jobs (a damaged last entry would read as
      // a crash's torn tail).
      if (i == 3) {
        ASSERT_EQ(wait_for(server, ids[3])["state"], "succeeded");
        ASSERT_EQ(call(server, "GET", "/v1/jobs/" + ids[3] + "/result?format=svg").status, 200);
      }
    }
    for (const std::string& id : ids) ASSERT_EQ(wait_for(server, id)["state"], "succeeded");
    ASSERT_EQ(server.stop(SIGTERM), 0);
  }
  std::filesystem::path segment;
  for (const auto& file : std::filesystem::directory_iterator(std::filesystem::path(folder) / "jobs")) {
    if (file.file_size() > 0) segment = file.path();
  }
  std::string bytes = read_file(segment.string());
  // One byte in the result document of the fifth job, one in the SVG kept for the fourth, one in the
  // input of the eighth.
  for (const std::string& entry : {"result:json " + ids[4], "result:svg " + ids[3], "input " + ids[7]}) {
    const std::size_t at = bytes.find(entry);
    ASSERT_NE(at, std::string::npos) << entry;
    bytes[bytes.find('\n', at) + 40] ^= 0x04;
  }
  std::ofstream(segment, std::ios::binary | std::ios::trunc) << bytes;

  ServerProcess restarted(folder, {"--workers", "2"});
  for (const std::string& id : ids) {
    EXPECT_EQ(wait_for(restarted, id)["state"], "succeeded") << id;
    EXPECT_EQ(call(restarted, "GET", "/v1/jobs/" + id + "/result").status, 200) << id;
    if (id == ids[7]) continue;
    const Reply svg = call(restarted, "GET", "/v1/jobs/" + id + "/result?format=svg");
    EXPECT_EQ(svg.status, 200) << id;
    EXPECT_NE(svg.body.find("</svg>"), std::string::npos) << id;
  }
  EXPECT_EQ(call(restarted, "GET", "/v1/jobs/" + ids[4]).json()["attempts"], 2);  // its document was lost: run again
  EXPECT_EQ(call(restarted, "GET", "/v1/jobs/" + ids[3]).json()["attempts"], 1);  // its svg was lost: rendered again
  // A finished job that lost its input keeps its document, but no pattern file can be made from it.
  const Reply unrenderable = call(restarted, "GET", "/v1/jobs/" + ids[7] + "/result?format=svg");
  EXPECT_EQ(unrenderable.status, 500);
  EXPECT_NE(unrenderable.json()["detail"].get<std::string>().find("input was damaged"), std::string::npos) << unrenderable.body;
  const std::string metrics = call(restarted, "GET", "/metrics").body;
  EXPECT_NE(metrics.find("flatcut_store_damage 3"), std::string::npos) << metrics;
  EXPECT_NE(restarted.log().find("\"event\":\"store-damage\""), std::string::npos);
}

// A job that takes the service down with it each time (here: killed while held, twice) is not run a
// third time with --max-attempts 2: it fails, saying why, and the service goes on.
TEST(Flatcutd, AJobTheServiceDiesDuringFailsAfterItsAttempts) {
  const TemporaryFolder folder("attempts");
  std::string id;
  const HeldJobs held(folder);
  for (int attempt = 1; attempt <= 2; ++attempt) {
    ServerProcess server(folder, held.flags({"--workers", "1", "--max-attempts", "2"}));
    if (id.empty()) id = submit(server, patch_json());
    wait_until_held(server, id);
    EXPECT_EQ(call(server, "GET", "/v1/jobs/" + id).json()["attempts"], attempt);
    server.stop(SIGKILL);
  }
  ServerProcess restarted(folder, held.flags({"--workers", "1", "--max-attempts", "2"}));
  const nlohmann::json status = call(restarted, "GET", "/v1/jobs/" + id).json();
  EXPECT_EQ(status["state"], "failed");
  EXPECT_EQ(status["attempts"], 2);
  EXPECT_EQ(status["error"]["code"], "internal-error");
  EXPECT_NE(status["error"]["detail"].get<std::string>().find("2 attempts"), std::string::npos) << status;
  held.release();
  EXPECT_EQ(wait_for(restarted, submit(restarted, patch_json(0.5)))["state"], "succeeded");
}

// A data folder on a small tmpfs that fills up. Issue 21 measured 500s naming the folder's path, five of
// six accepted jobs failed for good, and /readyz 200 meanwhile. Mounting needs root, as CI runs.
TEST(Flatcutd, AFullDiskRefusesNewJobsAndFinishesTheAcceptedOnesOnceSpaceReturns) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a tmpfs needs root (CI runs the suite as root)";
  const TemporaryFolder folder("full-disk");
  const std::filesystem::path data = std::filesystem::path(folder) / "data";
  std::filesystem::create_directories(data);
  ASSERT_EQ(std::system(("mount -t tmpfs -o size=4m tmpfs " + data.string()).c_str()), 0);
  struct Unmount {
    std::string path;
    ~Unmount() { [[maybe_unused]] const int status = std::system(("umount -l " + path).c_str()); }
  } unmount{data.string()};
  const std::filesystem::path hold_file = std::filesystem::path(folder) / "hold-jobs";  // off the tmpfs
  std::ofstream(hold_file) << "held\n";
  ServerProcess server(data, {"--workers", "1", "--test-hold-file", hold_file.string()});
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) ids.push_back(submit(server, patch_json(0.1 * (i + 1))));
  wait_until_held(server, ids[0]);

  const std::filesystem::path filler = data / "filler";
  const auto fill_up = [&filler] {
    std::ofstream fill(filler, std::ios::binary);
    const std::string block(64 * 1024, 'x');
    while (fill.write(block.data(), static_cast<std::streamsize>(block.size())) && fill.flush()) {
    }
  };
  fill_up();
  const Reply refused = call(server, "POST", "/v1/jobs", patch_json(0.9), "application/json");
  EXPECT_EQ(refused.status, 503) << refused.body;
  EXPECT_EQ(refused.json()["code"], "store-unwritable");
  EXPECT_EQ(refused.headers.at("retry-after"), "30");
  EXPECT_EQ(refused.body.find(data.string()), std::string::npos) << "the answer names the data folder: " << refused.body;
  wait_for_status(server, "/readyz", 503);

  // The accepted jobs run, cannot keep their results, and wait: none fails.
  std::filesystem::remove(hold_file);
  for (int i = 0; i < 3000; ++i) {
    if (call(server, "GET", "/v1/jobs/" + ids[0]).json()["stage"] == "waiting-for-storage") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (const std::string& id : ids) {
    const nlohmann::json status = call(server, "GET", "/v1/jobs/" + id).json();
    EXPECT_TRUE(status["state"] == "queued" || status["state"] == "running") << status;
  }
  EXPECT_EQ(call(server, "GET", "/v1/jobs/" + ids[0]).json()["stage"], "waiting-for-storage");

  std::filesystem::remove(filler);
  wait_for_status(server, "/readyz", 200);
  for (const std::string& id : ids) {
    const nlohmann::json status = wait_for(server, id);
    EXPECT_EQ(status["state"], "succeeded") << id;
    EXPECT_EQ(status["attempts"], 1) << "a run put back for the disk counted as an attempt: " << status;
    EXPECT_EQ(call(server, "GET", "/v1/jobs/" + id + "/result?format=svg").status, 200) << id;
  }
  EXPECT_EQ(wait_for(server, submit(server, patch_json(0.9)))["state"], "succeeded");

  // A start on a full disk: the job a kill left running is queued again, and the service starts.
  std::ofstream(hold_file) << "held\n";
  const std::string interrupted = submit(server, patch_json(0.7));
  wait_until_held(server, interrupted);
  fill_up();
  server.stop(SIGKILL);
  server.start();
  wait_for_status(server, "/readyz", 503);
  std::filesystem::remove(hold_file);
  std::filesystem::remove(filler);
  wait_for_status(server, "/readyz", 200);
  EXPECT_EQ(wait_for(server, interrupted)["state"], "succeeded");
}

// SIGTERM and SIGINT alike: /readyz and new submissions 503 at once, the running job finishes within
// the grace period, the queued one stays queued on disk.
class FlatcutdShutdown : public ::testing::TestWithParam<int> {};

TEST_P(FlatcutdShutdown, DrainsRunningJobsAndKeepsTheQueue) {
  const TemporaryFolder folder("drain");
  std::string running, queued;
  {
    const HeldJobs held(folder);
    ServerProcess server(folder, held.flags({"--workers", "1", "--shutdown-grace-s", "120"}));
    running = submit(server, patch_json());
    queued = submit(server, patch_json(0.4));
    wait_until_held(server, running);
    EXPECT_EQ(call(server, "GET", "/readyz").status, 200);
    server.signal(GetParam());
    // The held job keeps the process draining, and alive, for as long as this test needs.
    wait_for_status(server, "/readyz", 503);
    const Reply refused = call(server, "POST", "/v1/jobs", patch_json(0.5), "application/json");
    EXPECT_EQ(refused.status, 503);
    EXPECT_EQ(refused.json()["code"], "shutting-down");
    EXPECT_EQ(refused.headers.at("retry-after"), "5");
    EXPECT_EQ(call(server, "GET", "/v1/jobs/" + running).json()["state"], "running");  // still answered
    held.release();
    const int status = server.wait();
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  }
  ServerProcess restarted(folder, {"--workers", "1"});
  const nlohmann::json first = call(restarted, "GET", "/v1/jobs/" + running).json();
  EXPECT_EQ(first["state"], "succeeded");  // finished within the grace period
  EXPECT_EQ(first["attempts"], 1);
  EXPECT_EQ(wait_for(restarted, queued)["state"], "succeeded");  // kept queued on disk
  EXPECT_EQ(call(restarted, "GET", "/v1/jobs/" + queued).json()["attempts"], 1);
}

INSTANTIATE_TEST_SUITE_P(Signals, FlatcutdShutdown, ::testing::Values(SIGTERM, SIGINT),
                         [](const auto& signal) { return std::string(signal.param == SIGTERM ? "Sigterm" : "Sigint"); });

TEST(Flatcutd, AJobOutlivingTheGracePeriodRunsAgainAfterTheRestart) {
  const TemporaryFolder folder("grace");
  std::string id;
  {
    const HeldJobs held(folder);
    ServerProcess server(folder, held.flags({"--workers", "1", "--shutdown-grace-s", "1"}));
    id = submit(server, patch_json());
    wait_until_held(server, id);
    server.signal(SIGTERM);
    const int status = server.wait();  // after the grace second, with the job still held
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  }
  ServerProcess restarted(folder, {"--workers", "1"});
  EXPECT_EQ(wait_for(restarted, id)["state"], "succeeded");
  EXPECT_EQ(call(restarted, "GET", "/v1/jobs/" + id).json()["attempts"], 2);
}

}  // namespace
}  // namespace flatcut
