// The one place that knows the HTTP library (Boost.Beast): it accepts connections, reads each request
// under the limits below, turns it into an HttpRequest, hands it to the service's handler and sends the
// HttpResponse back. It enforces its own limits without a proxy in front (docs/decisions.md, "The HTTP
// layer on Boost.Beast"):
// - a request line and header block are capped while they are read (414, 431), and must arrive within
//   header_timeout of the connection becoming idle; a keep-alive connection waiting for its next request
//   is cut after the same time;
// - a body is counted as it arrives whatever its framing (Content-Length or chunked), cut at the limit
//   (413, answered as soon as a Content-Length says so, before the body is read); both framings at once,
//   two different lengths or an invalid one are refused (400) and the connection closed, as RFC 9112
//   section 6.3 allows;
// - a body must keep coming: no gap over body_timeout, and at least min_body_bytes_per_second on average
//   after its first body_timeout (the rule of Apache's mod_reqtimeout);
// - at most max_connections are open; at the cap a new connection takes the place of the one that has
//   waited longest for its request's headers, and is refused (503) only if every slot holds a request
//   being read, run or answered;
// - pipelined requests are answered in order; `Expect: 100-continue` is answered.
// A refused request gets its answer and the connection is closed after a short lingering read, so that
// the client sees the answer rather than a reset.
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
  std::size_t max_target_bytes = 8 * 1024;   // the request target (path and query), 414 above
  std::chrono::milliseconds header_timeout{10'000};
  std::chrono::milliseconds body_timeout{30'000};
  std::uint64_t min_body_bytes_per_second = 1024;
  std::size_t max_connections = 1000;
};

using Handler = std::function<HttpResponse(const HttpRequest&)>;
// Answers a request the listener refuses itself (400, 408, 411, 413, 414, 431, 503): status, problem code
// and detail to a response, so that these look like every other error of the service.
using RefusalWriter = std::function<HttpResponse(ErrorCode code, const std::string& detail)>;

class BeastListener {
 public:
  // Listens on host:port (port 0: one the system picks, see port()) with `threads` threads that read,
  // run the handler and write. The handler may block (a synchronous flatten does), so give it as many
  // threads as requests it may hold at once, and some. Throws std::runtime_error if it cannot listen.
  BeastListener(const std::string& host, int port, std::size_t threads, ListenerLimits limits, Handler handler,
                RefusalWriter refuse);
  ~BeastListener();
  BeastListener(const BeastListener&) = delete;
  BeastListener& operator=(const BeastListener&) = delete;

  // Stops accepting, waits (up to `grace`) for the requests in flight to be answered, then closes every
  // connection and joins the threads.
  void close(std::chrono::milliseconds grace);
  // Requests read and not yet answered.
  std::size_t in_flight() const;
  int port() const;

 private:
  struct Server;
  std::unique_ptr<Server> server_;
};

}  // namespace flatcut::http
