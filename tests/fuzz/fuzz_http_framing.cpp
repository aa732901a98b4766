// libFuzzer entry point for the HTTP framing of flatcutd's adapter (server/http/beast_listener): the
// input goes as raw bytes down a loopback connection to one listener, started once with small limits
// and a handler that answers 200. Whatever arrives, the listener must not crash (ASan and UBSan watch
// it in this process), what it answers must begin with an HTTP/1.1 status line, and the exchange must
// end within 1.5 s of the client's half-close (the listener answers or closes; it never waits on a
// client that has said it sends nothing more; its own deadlines are 2 s and more). Exchanges take a
// millisecond or two; the margin is for the kernel: tens of thousands of loopback connections a minute
// leave their ports in TIME_WAIT, and about one exchange in 25,000 then waits a TCP retransmission
// (300 ms) (measured 2026-12-18 with a latency histogram in this harness).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "server/http/beast_listener.h"
#include "tests/support/loopback_socket.h"

namespace {

flatcut::http::ListenerLimits small_limits() {
  flatcut::http::ListenerLimits limits;
  limits.max_body_bytes = 64 * 1024;
  limits.max_header_count = 20;
  limits.max_header_bytes = 2048;
  return limits;
}

int listening_port() {
  static flatcut::http::BeastListener listener(
      "127.0.0.1", 0, 4, small_limits(),
      [](const flatcut::http::HttpRequest& request) {
        flatcut::http::HttpResponse response;
        response.status = 200;
        response.headers["content-type"] = "text/plain";
        response.body = request.method + " " + request.path + " " + std::to_string(request.body.size()) + "\n";
        return response;
      },
      [](flatcut::ErrorCode code, const std::string& detail) {
        flatcut::http::HttpResponse response;
        response.status = flatcut::kind_of(code).http_status;
        response.body = detail;
        return response;
      });
  return listener.port();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int port = listening_port();
  const int fd = flatcut::testing::connect_to_loopback(port, std::chrono::milliseconds(1500));
  if (fd < 0) {
    std::perror("fuzz_http_framing: connect to the listener");
    std::abort();
  }
  ::send(fd, data, size, MSG_NOSIGNAL);
  ::shutdown(fd, SHUT_WR);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(1500);
  std::string answer;
  char buffer[4096];
  for (;;) {
    const long n = flatcut::testing::receive_until(fd, buffer, sizeof buffer, deadline);
    if (n == 0) break;  // closed: the exchange ended
    if (n < 0) {
      std::fprintf(stderr, "fuzz_http_framing: no end 1.5 s after the half-close\n");
      std::abort();
    }
    answer.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  if (!answer.empty() && answer.rfind("HTTP/1.1 ", 0) != 0) {
    std::fprintf(stderr, "fuzz_http_framing: an answer that is no HTTP/1.1 status line: %.80s\n", answer.c_str());
    std::abort();
  }
  return 0;
}
