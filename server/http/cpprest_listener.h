// The one place that knows cpprestsdk: an http_listener that turns each exchange into an HttpRequest,
// hands it to the service's handler and sends back the HttpResponse. What cpprestsdk 2.10 lacks on
// Linux is done here: Content-Length is checked against the body limit before the body is kept (and a
// body without one is refused with 411); a refused body is read and dropped in 64 KiB pieces, because
// cpprestsdk sends no answer before the whole body has arrived; oversized header sets are refused; and
// close() waits for requests in flight instead of cutting them. Handlers run as task continuations and
// never wait on the task pool (a blocking wait there can deadlock it for good). Slow clients and
// bodies that never end are the reverse proxy's to cut off (docker/nginx.conf).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/errors.h"
#include "server/http/http_message.h"

namespace flatcut::http {

struct ListenerLimits {
  std::uint64_t max_body_bytes = 64ull << 20;
  std::size_t max_header_count = 100;
  std::size_t max_header_bytes = 16 * 1024;  // all names and values together
};

using Handler = std::function<HttpResponse(const HttpRequest&)>;
// Answers a request the listener refuses itself (411, 413, 431, 400 truncated-body): status, problem code
// and detail to a response, so that these look like every other error of the service.
using RefusalWriter = std::function<HttpResponse(ErrorCode code, const std::string& detail)>;

class CpprestListener {
 public:
  // Sizes cpprestsdk's thread pool, one per process, which every listener shares. Its default of 40
  // threads made each request cost about 30 % more CPU here (hand-offs between idle threads) than 4 to
  // 6. Call once, before the first listener; without it the pool keeps cpprestsdk's default.
  static void use_threads(std::size_t count);

  // address: "http://127.0.0.1:8080", or port 0 for one the system picks (see port()). Opens at once;
  // throws std::runtime_error if it cannot listen.
  CpprestListener(const std::string& address, ListenerLimits limits, Handler handler, RefusalWriter refuse);
  ~CpprestListener();
  CpprestListener(const CpprestListener&) = delete;
  CpprestListener& operator=(const CpprestListener&) = delete;

  // Waits (up to `grace`) for the requests in flight to be answered, then stops listening.
  void close(std::chrono::milliseconds grace);
  std::size_t in_flight() const { return in_flight_->load(); }
  // The TCP port listened on: the address's, or the one the system picked for port 0.
  int port() const { return port_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::shared_ptr<std::atomic<std::size_t>> in_flight_;
  int port_ = 0;
};

}  // namespace flatcut::http
