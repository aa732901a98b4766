// A real flatcutd on a free loopback port with its own temporary data folder, for the integration
// tests; and a raw-socket HTTP exchange for the requests a well-behaved client library cannot send.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace flatcut::testing {

inline int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);
  socklen_t length = sizeof address;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  ::close(fd);
  return ntohs(address.sin_port);
}

// Sends `bytes` as they are and returns everything the server answers before it closes or `wait`
// passes; shutdown_after_send half-closes the connection (a client that went away).
inline std::string raw_exchange(int port, const std::string& bytes, bool shutdown_after_send = false,
                                std::chrono::milliseconds wait = std::chrono::milliseconds(3000)) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    throw std::runtime_error("cannot connect");
  }
  timeval timeout{static_cast<time_t>(wait.count() / 1000), static_cast<suseconds_t>((wait.count() % 1000) * 1000)};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
  if (shutdown_after_send) ::shutdown(fd, SHUT_WR);
  std::string answer;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    answer.append(buffer, static_cast<std::size_t>(n));
    // One response is enough once its headers and declared body are in.
    const auto end = answer.find("\r\n\r\n");
    const auto length = answer.find("Content-Length: ");
    if (end != std::string::npos && length != std::string::npos && length < end) {
      const std::size_t body = std::stoul(answer.substr(length + 16));
      if (answer.size() >= end + 4 + body) break;
    }
  }
  ::close(fd);
  return answer;
}

class ServerProcess {
 public:
  // Starts flatcutd on a free port with `data_dir` (created) and the extra flags; waits for /healthz.
  ServerProcess(std::filesystem::path data_dir, std::vector<std::string> flags = {})
      : data_dir_(std::move(data_dir)), flags_(std::move(flags)) {
    start();
  }
  ~ServerProcess() { stop(SIGKILL); }

  void start() {
    port_ = free_port();
    std::filesystem::create_directories(data_dir_);
    std::vector<std::string> args = {FLATCUT_DAEMON, "--port", std::to_string(port_), "--data-dir", data_dir_.string()};
    args.insert(args.end(), flags_.begin(), flags_.end());
    const std::string log = (data_dir_ / "flatcutd.log").string();
    pid_ = ::fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      std::freopen(log.c_str(), "a", stderr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      try {
        if (raw_exchange(port_, "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n", false, std::chrono::milliseconds(500)).find(" 200 ") !=
            std::string::npos) {
          return;
        }
      } catch (const std::exception&) {
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    throw std::runtime_error("flatcutd did not come up; see " + log);
  }

  // Sends `signal` and waits for the process to end; returns its exit status.
  int stop(int signal) {
    if (pid_ <= 0) return -1;
    ::kill(pid_, signal);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }
  void signal(int signal) const { ::kill(pid_, signal); }
  int wait() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }

  int port() const { return port_; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  const std::filesystem::path& data_dir() const { return data_dir_; }

 private:
  std::filesystem::path data_dir_;
  std::vector<std::string> flags_;
  int port_ = 0;
  pid_t pid_ = -1;
};

}  // namespace flatcut::testing
