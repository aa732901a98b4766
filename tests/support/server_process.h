// A real flatcutd on a loopback port it picks itself, with its own temporary data folder, for the integration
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
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "loopback_socket.h"

namespace flatcut::testing {

// Sends `bytes` as they are and returns everything the server answers before it closes or `wait`
// passes; shutdown_after_send half-closes the connection (a client that went away).
inline std::string raw_exchange(int port, const std::string& bytes, bool shutdown_after_send = false,
                                std::chrono::milliseconds wait = std::chrono::milliseconds(3000)) {
  const int fd = connect_to_loopback(port, wait);
  if (fd < 0) throw std::runtime_error("cannot connect");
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
  // Starts flatcutd with `data_dir` (created) and the extra flags; waits for /healthz.
  ServerProcess(std::filesystem::path data_dir, std::vector<std::string> flags = {})
      : data_dir_(std::move(data_dir)), flags_(std::move(flags)) {
    start();
  }
  ~ServerProcess() {
    stop(SIGKILL);
    std::error_code ignored;
    std::filesystem::remove(log_path(), ignored);
  }

  // Starts flatcutd with --port 0 and takes the port it reports in its log's "listening" line, so that no
  // other process can take the port between a choice and the bind. Throws, with the log, if the daemon
  // exits or does not answer /healthz within 20 s.
  void start() {
    std::filesystem::create_directories(data_dir_);
    const std::filesystem::path log = log_path();
    std::error_code missing;
    const auto earlier_runs = std::filesystem::file_size(log, missing);  // a restart appends to the log
    const std::uintmax_t from = missing ? 0 : earlier_runs;
    std::vector<std::string> args = {FLATCUT_DAEMON, "--port", "0", "--data-dir", data_dir_.string()};
    args.insert(args.end(), flags_.begin(), flags_.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      std::freopen(log.c_str(), "a", stderr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    port_ = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        throw std::runtime_error("flatcutd exited at start (status " + std::to_string(status) + "); its log:\n" + log_since(from));
      }
      if (port_ == 0) port_ = reported_port(log_since(from));
      if (port_ != 0) {
        try {
          if (raw_exchange(port_, "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n", false, std::chrono::milliseconds(500)).find(" 200 ") !=
              std::string::npos) {
            return;
          }
        } catch (const std::exception&) {  // not accepting yet
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    throw std::runtime_error("flatcutd did not answer /healthz within 20 s; its log:\n" + log_since(from));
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
  pid_t pid() const { return pid_; }
  std::string log() const { return log_since(0); }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  const std::filesystem::path& data_dir() const { return data_dir_; }

 private:
  std::string log_since(std::uintmax_t offset) const {
    std::ifstream in(log_path(), std::ios::binary);
    in.seekg(static_cast<std::streamoff>(offset));
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  // Beside the data folder, not in it: a test that fills the data folder's disk still reads the log.
  std::filesystem::path log_path() const { return data_dir_.string() + ".log"; }
  // The port of the log's "listening" line (flatcutd's JSON log keeps its keys sorted), 0 before it.
  static int reported_port(const std::string& log) {
    const auto line = log.find("\"event\":\"listening\"");
    if (line == std::string::npos) return 0;
    const auto port = log.find("\"port\":", line);
    return port == std::string::npos ? 0 : std::stoi(log.substr(port + 7));
  }

  std::filesystem::path data_dir_;
  std::vector<std::string> flags_;
  int port_ = 0;
  pid_t pid_ = -1;
};

}  // namespace flatcut::testing
