// A TCP connection to a port on 127.0.0.1 with send and receive timeouts, for the tests and the fuzz
// harness that speak raw HTTP to a listener.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstddef>
#include <cstdint>

namespace flatcut::testing {

// Waits until `fd` has one of `events` or `deadline` passes (then false). A signal (libFuzzer's
// SIGALRM watchdog, say) does not end the wait.
inline bool wait_for(int fd, short events, std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd entry{fd, events, 0};
    const int ready = ::poll(&entry, 1, static_cast<int>(left.count()));
    if (ready > 0) return true;
    if (ready < 0 && errno != EINTR) return false;
  }
}

// The connected socket, or -1 if the connection was refused. Both timeouts are `wait`: a server that
// stops reading or answering must not leave the caller blocked for good. A connect interrupted by a
// signal goes on in the kernel (POSIX), so it is waited for, not retried.
inline int connect_to_loopback(int port, std::chrono::milliseconds wait) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    int failure = errno;
    if (failure == EINTR && wait_for(fd, POLLOUT, std::chrono::steady_clock::now() + wait)) {
      socklen_t length = sizeof failure;
      ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &failure, &length);
    }
    if (failure != 0) {
      ::close(fd);
      return -1;
    }
  }
  timeval timeout{static_cast<time_t>(wait.count() / 1000), static_cast<suseconds_t>((wait.count() % 1000) * 1000)};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
  return fd;
}

// Reads what `fd` has into `buffer`: the count, 0 once the peer closed, or -1 if nothing came by
// `deadline` or the connection failed. Unlike a bare recv under SO_RCVTIMEO, which a signal ends with
// EINTR (signal(7): such calls are never restarted), a signal does not end the wait.
inline long receive_until(int fd, char* buffer, std::size_t size, std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    if (!wait_for(fd, POLLIN, deadline)) return -1;
    const ssize_t n = ::recv(fd, buffer, size, MSG_DONTWAIT);
    if (n >= 0) return n;
    if (errno != EINTR && errno != EAGAIN) return -1;
  }
}

}  // namespace flatcut::testing
