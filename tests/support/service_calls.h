// HTTP calls on a real flatcutd for the service's integration tests (cpprestsdk's client): a request
// and its whole reply, a small mesh to submit, and polling a job until it is final.
#pragma once

// cpprestsdk defines a macro U() that breaks gtest unless told not to.
#ifndef _TURN_OFF_PLATFORM_STRING
#define _TURN_OFF_PLATFORM_STRING
#endif
#include <cpprest/http_client.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <vector>
#include <cmath>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>

#include "server_process.h"

namespace flatcut::testing {

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

struct Reply {
  int status = 0;
  std::map<std::string, std::string> headers;  // lower-cased names
  std::string body;
  nlohmann::json json() const { return nlohmann::json::parse(body); }
};

inline Reply call(const ServerProcess& server, const std::string& method, const std::string& path, const std::string& body = {},
                  const std::string& content_type = {}, const std::map<std::string, std::string>& headers = {}) {
  web::http::client::http_client client(server.url());
  web::http::http_request request(method);
  request.set_request_uri(path);
  if (!content_type.empty()) request.set_body(body, content_type);
  for (const auto& [name, value] : headers) request.headers().add(name, value);
  const web::http::http_response response = client.request(request).get();
  Reply reply;
  reply.status = response.status_code();
  for (const auto& [name, value] : response.headers()) {
    std::string lower = name;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    reply.headers[lower] = value;
  }
  const auto bytes = response.extract_vector().get();
  reply.body.assign(bytes.begin(), bytes.end());
  return reply;
}

// A small curved patch as JSON arrays; `lift` varies it so that bodies differ.
inline std::string patch_json(double lift = 0.3) {
  nlohmann::json vertices = nlohmann::json::array(), faces = nlohmann::json::array();
  const int n = 6;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) vertices.push_back({i, j, lift * std::sin(i * 0.5) * std::cos(j * 0.5)});
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j;
      faces.push_back({a, a + n + 1, a + n + 2});
      faces.push_back({a, a + n + 2, a + 1});
    }
  }
  return nlohmann::json{{"mesh", {{"vertices", vertices}, {"faces", faces}}}}.dump();
}

// Polls the job until it is final; throws (failing the test) with its last status if it is not within
// `timeout`.
inline nlohmann::json wait_for(const ServerProcess& server, const std::string& id, std::chrono::seconds timeout = std::chrono::seconds(180)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  nlohmann::json status;
  while (std::chrono::steady_clock::now() < deadline) {
    status = call(server, "GET", "/v1/jobs/" + id).json();
    const std::string state = status["state"];
    if (state != "queued" && state != "running") return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  throw std::runtime_error("job " + id + " is not final after " + std::to_string(timeout.count()) + " s: " + status.dump());
}

// Every job the daemon starts waits "running" at stage "held" for as long as this object holds
// (flatcutd --test-hold-file), so that what a test does to a running job does not depend on how long
// the job would take.
class HeldJobs {
 public:
  explicit HeldJobs(const std::filesystem::path& folder) : file_(folder / "hold-jobs") {
    std::filesystem::create_directories(folder);
    std::ofstream(file_) << "held\n";
  }
  ~HeldJobs() { release(); }
  HeldJobs(const HeldJobs&) = delete;
  HeldJobs& operator=(const HeldJobs&) = delete;
  void release() const { std::filesystem::remove(file_); }
  std::vector<std::string> flags(std::vector<std::string> more = {}) const {
    more.insert(more.begin(), {"--test-hold-file", file_.string()});
    return more;
  }

 private:
  std::filesystem::path file_;
};

// Waits until the job is held running; throws with its last status if it is not within 60 s.
inline void wait_until_held(const ServerProcess& server, const std::string& id) {
  nlohmann::json status;
  for (int i = 0; i < 3000; ++i) {
    status = call(server, "GET", "/v1/jobs/" + id).json();
    if (status["state"] == "running" && status["stage"] == "held") return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  throw std::runtime_error("job " + id + " was not held running within 60 s: " + status.dump());
}

// Waits until GET `path` answers `status`; throws if it does not within 20 s.
inline void wait_for_status(const ServerProcess& server, const std::string& path, int status) {
  int last = 0;
  for (int i = 0; i < 1000; ++i) {
    last = call(server, "GET", path).status;
    if (last == status) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  throw std::runtime_error("GET " + path + " answered " + std::to_string(last) + ", not " + std::to_string(status) + ", for 20 s");
}

inline std::string submit(const ServerProcess& server, const std::string& body, const std::string& type = "application/json") {
  const Reply reply = call(server, "POST", "/v1/jobs", body, type);
  EXPECT_EQ(reply.status, 202) << reply.body;
  return reply.json().value("id", std::string());
}

}  // namespace flatcut::testing
