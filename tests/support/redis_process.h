// A real redis-server (Debian's) on a free loopback port, with its own folder and its AOF on, for the
// tests of the job queue that replicas share: started, killed with any signal, and started again on
// the same port and folder, so that it comes back from its AOF.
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

#include "loopback_socket.h"

namespace flatcut::testing {

class RedisProcess {
 public:
  // appendfsync: "always" (each write on disk before Redis answers) or "everysec".
  explicit RedisProcess(std::filesystem::path folder, std::string appendfsync = "always")
      : folder_(std::move(folder)), appendfsync_(std::move(appendfsync)) {
    std::filesystem::create_directories(folder_);
    port_ = free_port();
    start();
  }
  ~RedisProcess() { stop(SIGKILL); }
  RedisProcess(const RedisProcess&) = delete;
  RedisProcess& operator=(const RedisProcess&) = delete;

  // Starts redis-server and waits until it answers PING (it has loaded its AOF by then).
  void start() {
    const std::vector<std::string> args = {FLATCUT_REDIS_SERVER, "--port", std::to_string(port_), "--bind", "127.0.0.1",
                                           "--dir", folder_.string(), "--appendonly", "yes", "--appendfsync", appendfsync_,
                                           "--save", "", "--logfile", (folder_ / "redis.log").string()};
    pid_ = ::fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        throw std::runtime_error("redis-server exited at start (status " + std::to_string(status) + "); see " + (folder_ / "redis.log").string());
      }
      if (command("PING").rfind("+PONG", 0) == 0) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    throw std::runtime_error("redis-server did not answer PING within 20 s");
  }
  int stop(int signal) {
    if (pid_ <= 0) return -1;
    ::kill(pid_, signal);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }
  // One inline command ("DBSIZE"), its raw RESP answer; "" when Redis does not answer.
  std::string command(const std::string& line) const {
    const int fd = connect_to_loopback(port_, std::chrono::milliseconds(1000));
    if (fd < 0) return {};
    const std::string request = line + "\r\n";
    ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
    char buffer[4096];
    const long n = receive_until(fd, buffer, sizeof buffer, std::chrono::steady_clock::now() + std::chrono::seconds(2));
    ::close(fd);
    return n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : std::string();
  }
  std::string url() const { return "redis://127.0.0.1:" + std::to_string(port_) + "/0"; }
  int port() const { return port_; }

 private:
  static int free_port() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t length = sizeof address;
    if (::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
      ::close(fd);
      throw std::runtime_error("no free loopback port");
    }
    ::close(fd);
    return ntohs(address.sin_port);
  }

  std::filesystem::path folder_;
  std::string appendfsync_;
  int port_ = 0;
  pid_t pid_ = -1;
};

}  // namespace flatcut::testing
