// The HTTP layer's own limits (server/http/beast_listener), against the real flatcutd over raw loopback
// sockets, as a hostile or unlucky client sends them: issue 21's probes, each with what it measured on
// the cpprestsdk listener this one replaced.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "server_process.h"
#include "temporary_folder.h"

namespace flatcut {
namespace {

using namespace std::chrono_literals;
using testing::ServerProcess;
using testing::TemporaryFolder;
using Clock = std::chrono::steady_clock;

// A raw client connection; closed when it goes.
class Client {
 public:
  explicit Client(int port, std::chrono::milliseconds wait = 5000ms) : fd_(testing::connect_to_loopback(port, wait)) {
    if (fd_ < 0) throw std::runtime_error("cannot connect to flatcutd");
  }
  ~Client() { ::close(fd_); }
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  // False once the server has closed or reset the connection (or the send timed out).
  bool send(const std::string& bytes) const {
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return true;
  }
  int fd() const { return fd_; }
  // Everything the server sends until it closes, resets or is silent for the receive timeout.
  std::string receive_all() const {
    std::string answer;
    char buffer[65536];
    for (;;) {
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) return answer;
      answer.append(buffer, static_cast<std::size_t>(n));
    }
  }
  // True if the server closed the connection (an orderly end or a reset) within the receive timeout.
  bool closed_by_server() const {
    char byte;
    for (;;) {
      const ssize_t n = ::recv(fd_, &byte, 1, 0);
      if (n == 0) return true;
      if (n < 0) return errno == ECONNRESET;
    }
  }

 private:
  int fd_;
};

int status_of(const std::string& answer) { return answer.rfind("HTTP/1.1 ", 0) == 0 ? std::stoi(answer.substr(9, 3)) : 0; }

std::size_t resident_mib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoul(line.substr(6)) / 1024;
  }
  return 0;
}

// The statuses of every response in `answer`, in order, each response's body skipped by its
// Content-Length.
std::vector<int> statuses_in(const std::string& answer) {
  std::vector<int> statuses;
  std::size_t at = 0;
  while (answer.compare(at, 9, "HTTP/1.1 ") == 0) {
    statuses.push_back(std::stoi(answer.substr(at + 9, 3)));
    const std::size_t end = answer.find("\r\n\r\n", at);
    if (end == std::string::npos) break;
    const std::size_t length = answer.find("Content-Length: ", at);
    const std::size_t body = length != std::string::npos && length < end ? std::stoul(answer.substr(length + 16)) : 0;
    at = end + 4 + body;
  }
  return statuses;
}

std::vector<std::string> short_deadlines() { return {"--header-timeout-s", "2", "--body-timeout-s", "2", "--max-body-mb", "1"}; }

TEST(HttpLimits, PipelinedRequestsAreAnsweredInOrder) {
  const TemporaryFolder folder("pipelined");
  ServerProcess server(folder);
  Client client(server.port());
  // Issue 21: of three pipelined GETs only the first was answered.
  ASSERT_TRUE(client.send("GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"
                          "GET /v1/jobs/nonsense HTTP/1.1\r\nHost: x\r\n\r\n"
                          "GET /nowhere HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"));
  const std::string answer = client.receive_all();
  EXPECT_EQ(statuses_in(answer), (std::vector<int>{200, 404, 404})) << answer;
  EXPECT_NE(answer.find("job-not-found"), std::string::npos);
  EXPECT_LT(answer.find("job-not-found"), answer.find("\"not-found\""));
  // A HEAD answer has the headers alone, so the answer after it is read where it starts.
  Client head(server.port());
  ASSERT_TRUE(head.send("HEAD /healthz HTTP/1.1\r\nHost: x\r\n\r\nGET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"));
  const std::string both = head.receive_all();
  const std::size_t second = both.find("HTTP/1.1 200", 1);
  ASSERT_NE(second, std::string::npos) << both;
  EXPECT_EQ(both.rfind("\r\n\r\n", second), second - 4) << both;  // nothing between the HEAD's headers and the next answer
  EXPECT_NE(both.substr(0, second).find("Content-Length: "), std::string::npos) << both;
}

TEST(HttpLimits, ConflictingOrInvalidLengthsAre400AndCloseTheConnection) {
  const TemporaryFolder folder("lengths");
  ServerProcess server(folder);
  // Issue 21: two different Content-Length headers, or -1, left the request hanging.
  for (const std::string framing : {"Content-Length: 5\r\nContent-Length: 6\r\n", "Content-Length: -1\r\n",
                                    "Content-Length: 10\r\nTransfer-Encoding: chunked\r\n", "Transfer-Encoding: gzip\r\n"}) {
    Client client(server.port());
    ASSERT_TRUE(client.send("POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\n" + framing + "\r\nabcdef"));
    const std::string answer = client.receive_all();
    EXPECT_EQ(status_of(answer), 400) << framing << answer;
    EXPECT_NE(answer.find("malformed-request"), std::string::npos) << answer;
    EXPECT_NE(answer.find("Connection: close"), std::string::npos) << answer;
  }
}

// Issue 21: Content-Length 10 with a chunked body buffered 256 MiB (RSS 17 -> 281 MB) before a 413; one
// endless header line held 48-89 MiB. Both are cut after a few kilobytes now.
TEST(HttpLimits, AnEndlessBodyOrHeaderLineLeavesMemoryAlone) {
  const TemporaryFolder folder("endless");
  ServerProcess server(folder);
  const std::size_t before = resident_mib(server.pid());
  const std::string mebibyte(1 << 20, 'a');
  {
    Client client(server.port());
    std::string chunked = "POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\nContent-Length: 10\r\n"
                          "Transfer-Encoding: chunked\r\n\r\n10000000\r\n";
    std::size_t sent = 0;
    for (bool open = client.send(chunked); open && sent < 256; open = client.send(mebibyte)) ++sent;
    EXPECT_LT(sent, 256u) << "the server read 256 MiB of a body it should have refused";
    EXPECT_EQ(status_of(client.receive_all()), 400);
  }
  {
    Client client(server.port());
    std::size_t sent = 0;
    for (bool open = client.send("GET /healthz HTTP/1.1\r\nHost: x\r\nX-Endless: "); open && sent < 64; open = client.send(mebibyte)) ++sent;
    EXPECT_LT(sent, 64u) << "the server read a 64 MiB header line";
    const std::string answer = client.receive_all();
    EXPECT_EQ(status_of(answer), 431) << answer.substr(0, 300);
  }
  EXPECT_LE(resident_mib(server.pid()), before + 32) << "RSS before " << before << " MiB";
}

TEST(HttpLimits, ABodyOverTheLimitIsRefusedBeforeItIsSent) {
  const TemporaryFolder folder("over-limit");
  ServerProcess server(folder, short_deadlines());
  // Issue 21: a body over the limit was read to its end first (1 GiB in 2.6 s).
  Client client(server.port());
  const auto start = Clock::now();
  ASSERT_TRUE(client.send("POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\nContent-Length: 1073741824\r\n\r\n"));
  const std::string answer = client.receive_all();
  EXPECT_EQ(status_of(answer), 413) << answer;
  EXPECT_NE(answer.find("1048576"), std::string::npos) << answer;  // the limit is stated
  EXPECT_LT(Clock::now() - start, 2500ms);                        // answered, then closed after a short linger
  // A chunked body is counted as it comes and cut at the limit.
  Client chunked(server.port());
  std::string body = "POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\nTransfer-Encoding: chunked\r\n\r\n";
  for (int i = 0; i < 40; ++i) body += "8000\r\n" + std::string(0x8000, '#') + "\r\n";  // 1.25 MiB
  chunked.send(body + "0\r\n\r\n");
  EXPECT_EQ(status_of(chunked.receive_all()), 413);
}

TEST(HttpLimits, LongTargetsAre414) {
  const TemporaryFolder folder("targets");
  ServerProcess server(folder);
  // Issue 21: a 100 KB path got a 404 echoing the whole id, a 1 MB query a 200.
  for (const std::string& target : {"/v1/jobs/" + std::string(100'000, 'a'), "/v1/jobs?limit=5&x=" + std::string(1'000'000, 'b')}) {
    Client client(server.port());
    client.send("GET " + target + " HTTP/1.1\r\nHost: x\r\n\r\n");
    const std::string answer = client.receive_all();
    EXPECT_EQ(status_of(answer), 414) << answer.substr(0, 300);
    EXPECT_NE(answer.find("target-too-long"), std::string::npos);
    EXPECT_LT(answer.size(), 2000u);  // nothing echoed
  }
}

TEST(HttpLimits, SlowClientsAreCutAtTheirDeadline) {
  const TemporaryFolder folder("slow");
  ServerProcess server(folder, short_deadlines());
  {
    // One byte a second of headers (issue 21: a partial request stayed open for 150 s): 408 at the
    // two-second header deadline.
    Client client(server.port(), 6000ms);
    const std::string request = "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Slow: abcdefghij\r\n\r\n";
    const auto start = Clock::now();
    std::size_t sent = 0;
    while (sent < request.size() && Clock::now() - start < 4s && client.send(request.substr(sent, 1))) {
      ++sent;
      std::this_thread::sleep_for(1s);
    }
    EXPECT_LT(sent, 5u);
    const std::string answer = client.receive_all();
    EXPECT_EQ(status_of(answer), 408) << answer;
    EXPECT_LT(Clock::now() - start, 6s);
  }
  {
    // A body that stops: 408 two seconds after its last byte.
    Client client(server.port(), 6000ms);
    ASSERT_TRUE(client.send("POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\nContent-Length: 100\r\n\r\nv 0 0 0\n"));
    const auto start = Clock::now();
    const std::string answer = client.receive_all();
    EXPECT_EQ(status_of(answer), 408) << answer;
    EXPECT_NE(answer.find("request-timeout"), std::string::npos);
    EXPECT_GT(Clock::now() - start, 1500ms);
    EXPECT_LT(Clock::now() - start, 3500ms);
  }
  {
    // A body that trickles (2 bytes a second, under the least rate of 1 KiB/s): cut, though it never stops.
    Client client(server.port(), 8000ms);
    ASSERT_TRUE(client.send("POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\nContent-Length: 100000\r\n\r\n"));
    const auto start = Clock::now();
    char peek;
    while (Clock::now() - start < 6s && client.send("v ") && ::recv(client.fd(), &peek, 1, MSG_PEEK | MSG_DONTWAIT) != 1) {
      std::this_thread::sleep_for(500ms);
    }
    EXPECT_LT(Clock::now() - start, 3500ms);
    EXPECT_EQ(status_of(client.receive_all()), 408);
  }
  {
    // A keep-alive connection left idle is closed at the header deadline, without an answer.
    Client client(server.port(), 6000ms);
    ASSERT_TRUE(client.send("GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"));
    const auto start = Clock::now();
    EXPECT_TRUE(client.closed_by_server());
    EXPECT_GT(Clock::now() - start, 1500ms);
    EXPECT_LT(Clock::now() - start, 3500ms);
  }
}

// Headers that come a byte every millisecond: the deadline often falls while the header read is between
// two of its steps, with nothing pending to cancel (a CI run saw one connection wait for ever). Every
// connection still gets its 408 at the header deadline (before the fix, one run in three had one of 64
// connections wait).
TEST(HttpLimits, HeadersTricklingFastAreCutAtTheirDeadlineToo) {
  const TemporaryFolder folder("trickle");
  ServerProcess server(folder, short_deadlines());
  constexpr int connections = 64;
  std::vector<int> statuses(connections);
  std::vector<Clock::duration> took(connections);
  std::vector<std::thread> clients;
  for (int c = 0; c < connections; ++c) {
    clients.emplace_back([&, c] {
      Client client(server.port(), 4000ms);
      const auto start = Clock::now();
      std::string request = "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Slow: ";
      char peek;
      for (std::size_t at = 0; Clock::now() - start < 4s && ::recv(client.fd(), &peek, 1, MSG_PEEK | MSG_DONTWAIT) != 1; ++at) {
        if (at == request.size()) request += 'a';
        if (!client.send(request.substr(at, 1))) break;
        std::this_thread::sleep_for(1ms);
      }
      statuses[c] = status_of(client.receive_all());
      took[c] = Clock::now() - start;
    });
  }
  for (auto& client : clients) client.join();
  for (int c = 0; c < connections; ++c) {
    EXPECT_EQ(statuses[c], 408) << "connection " << c;
    EXPECT_LT(took[c], 3500ms) << "connection " << c;
  }
}

// Issue 21: ~1,015 idle sockets (the open-file limit) made /healthz time out.
TEST(HttpLimits, ElevenHundredIdleConnectionsDoNotStopHealthz) {
  rlimit files{};
  ::getrlimit(RLIMIT_NOFILE, &files);
  if (files.rlim_max < 1300) GTEST_SKIP() << "this process may open only " << files.rlim_max << " files";
  files.rlim_cur = files.rlim_max;
  ::setrlimit(RLIMIT_NOFILE, &files);
  const TemporaryFolder folder("idle");
  ServerProcess server(folder);
  std::vector<std::unique_ptr<Client>> idle;
  for (int i = 0; i < 1100; ++i) idle.push_back(std::make_unique<Client>(server.port()));
  // Answered within the client's 5 s wait (no time bound beyond: a loaded CI machine once took over a
  // second, the accept queue full of the idle connections' handshakes).
  Client probe(server.port());
  ASSERT_TRUE(probe.send("GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"));
  EXPECT_EQ(status_of(probe.receive_all()), 200);
}

TEST(HttpLimits, AtTheConnectionCapTheLongestIdleMakesRoomAndBusySlotsAre503) {
  const TemporaryFolder temporary("cap");
  const std::filesystem::path& folder = temporary;
  {
    ServerProcess server(folder / "idle", {"--max-connections", "20"});
    std::vector<std::unique_ptr<Client>> idle;
    for (int i = 0; i < 30; ++i) idle.push_back(std::make_unique<Client>(server.port(), 150ms));
    std::this_thread::sleep_for(200ms);
    Client probe(server.port());
    ASSERT_TRUE(probe.send("GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"));
    EXPECT_EQ(status_of(probe.receive_all()), 200);
    std::size_t evicted = 0;
    for (const auto& client : idle) evicted += client->closed_by_server() ? 1 : 0;
    EXPECT_EQ(evicted, 11u);  // the first 11 idle ones: 30 + 1 in 20 slots
  }
  {
    // Both slots hold a synchronous flatten, kept running by the hold file: a third connection gets 503.
    const std::filesystem::path hold = folder / "hold";
    std::filesystem::create_directories(folder);
    std::ofstream(hold) << "held\n";
    ServerProcess server(folder / "busy", {"--max-connections", "2", "--test-hold-file", hold.string()});
    const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    const std::string flatten = "POST /v1/flatten HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: model/obj\r\nContent-Length: " +
                                std::to_string(triangle.size()) + "\r\n\r\n" + triangle;
    std::this_thread::sleep_for(300ms);  // for the connection of ServerProcess's start-up probe to end
    Client first(server.port(), 20000ms), second(server.port(), 20000ms);
    ASSERT_TRUE(first.send(flatten));
    ASSERT_TRUE(second.send(flatten));
    std::this_thread::sleep_for(500ms);
    Client third(server.port());
    third.send("GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n");
    const std::string refused = third.receive_all();
    EXPECT_EQ(status_of(refused), 503) << refused;
    EXPECT_NE(refused.find("too-many-connections"), std::string::npos);
    std::filesystem::remove(hold);
    EXPECT_EQ(status_of(first.receive_all()), 200);
    const std::string second_answer = second.receive_all();
    EXPECT_EQ(status_of(second_answer), 200) << second_answer;
  }
}

TEST(HttpLimits, ChunkedAndExpectContinueUploadsAreAccepted) {
  const TemporaryFolder folder("uploads");
  ServerProcess server(folder);
  const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  {
    // Issue 21's service refused chunked uploads (411); they are counted as they come now.
    Client client(server.port());
    char size[16];
    std::snprintf(size, sizeof size, "%zx", triangle.size());
    ASSERT_TRUE(client.send("POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\nTransfer-Encoding: chunked\r\n"
                            "Connection: close\r\n\r\n" + std::string(size) + "\r\n" + triangle + "\r\n0\r\n\r\n"));
    const std::string answer = client.receive_all();
    EXPECT_EQ(status_of(answer), 202) << answer;
  }
  {
    // curl sends large bodies after a 100 Continue (README once told it not to wait for one).
    Client client(server.port());
    ASSERT_TRUE(client.send("POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\nExpect: 100-continue\r\n"
                            "Connection: close\r\nContent-Length: " + std::to_string(triangle.size()) + "\r\n\r\n"));
    std::string interim;
    char byte;
    while (interim.find("\r\n\r\n") == std::string::npos && ::recv(client.fd(), &byte, 1, 0) == 1) interim += byte;
    EXPECT_EQ(interim, "HTTP/1.1 100 Continue\r\n\r\n");
    ASSERT_TRUE(client.send(triangle));
    const std::string answer = client.receive_all();
    EXPECT_EQ(status_of(answer), 202) << answer;
  }
}

}  // namespace
}  // namespace flatcut
