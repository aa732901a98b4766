#include "server/http/beast_listener.h"

#include <boost/asio/dispatch.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <algorithm>
#include <list>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <vector>

namespace flatcut::http {

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace bhttp = beast::http;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

// Besides the target, a request line holds a method, a version and two spaces.
constexpr std::size_t request_line_slack = 64;
// After a refusal the connection is read and dropped for this long (or this much) before it is closed:
// closing with unread bytes makes the kernel send a reset, which can destroy the answer in flight.
constexpr std::chrono::seconds linger_time{2};
constexpr std::size_t linger_bytes = 4u << 20;
constexpr std::chrono::milliseconds recancel_interval{50};
// An accept that failed (out of file descriptors) is tried again after this.
constexpr std::chrono::milliseconds accept_retry_delay{50};

// "retry-after" -> "Retry-After": names are stored lower-cased, sent as people write them.
std::string canonical_name(std::string name) {
  bool start = true;
  for (char& c : name) {
    if (start && c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
    start = c == '-';
  }
  return name;
}

bool carries_body(bhttp::verb method) {
  return method == bhttp::verb::post || method == bhttp::verb::put || method == bhttp::verb::patch;
}

// The time a body of `bytes` may take at the least rate, on top of the slack of one body_timeout.
Clock::duration time_at_least_rate(std::uint64_t bytes, const ListenerLimits& limits) {
  const auto rate = std::max<std::uint64_t>(1, limits.min_body_bytes_per_second);
  return limits.body_timeout + std::chrono::milliseconds(bytes * 1000 / rate);
}

class Connection;

// What every connection shares: the limits, the handler, the count of requests in flight and the open
// connections, which the acceptor reads to enforce the cap.
struct ListenerState {
  ListenerLimits limits;
  Handler handler;
  RefusalWriter refuse;
  std::atomic<std::size_t> in_flight{0};
  std::mutex open_mutex;
  std::list<std::weak_ptr<Connection>> open;
};

class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(tcp::socket socket, std::shared_ptr<ListenerState> state) : stream_(std::move(socket)), state_(std::move(state)) {
    beast::error_code ignored;
    stream_.socket().set_option(tcp::no_delay(true), ignored);
    const auto remote = stream_.socket().remote_endpoint(ignored);
    if (!ignored) peer_ = remote.address().to_string();
    waiting_since_ = now_count();
  }
  ~Connection() {
    if (!registered_) return;
    const std::lock_guard lock(state_->open_mutex);
    state_->open.erase(entry_);
  }

  // Under the state's open_mutex.
  void register_locked() {
    entry_ = state_->open.insert(state_->open.end(), weak_from_this());
    registered_ = true;
  }

  void start() {
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read_header(); });
  }
  // Answers 503 at once and closes: every connection slot is busy.
  void refuse_at_once(ErrorCode code, const std::string& detail) {
    asio::dispatch(stream_.get_executor(), [self = shared_from_this(), code, detail] { self->refuse(code, detail); });
  }
  // Takes the connection out of the running for eviction if it still waits for its headers since
  // `since` (so that a burst of new connections evicts one each); false if it has begun a request.
  bool claim_for_eviction(Clock::rep since) {
    if (!waiting_since_.compare_exchange_strong(since, 0)) return false;
    evicted_ = true;
    return true;
  }
  // Claimed for eviction: closing, no longer holding a slot.
  bool evicted() const { return evicted_.load(); }
  // Closes a connection claimed for eviction. If its request's headers arrived in between, that request
  // is cut too, as a proxy at its cap cuts a reused keep-alive connection.
  void evict() {
    asio::post(stream_.get_executor(), [self = shared_from_this()] { self->close(); });
  }
  // Since when the connection has waited for its next request's headers (a steady-clock count), 0 while
  // a request is read past its headers, run or answered.
  Clock::rep waiting_since() const { return waiting_since_.load(); }

 private:
  // One deadline per connection, on its own timer rather than the stream's: the stream closes the socket
  // when its deadline passes, and a request that ran out of time should still get its 408. The timer
  // cancels the pending operation, which then completes with operation_aborted and timed_out() true.
  void arm_deadline(Clock::time_point when) {
    timed_out_ = false;
    deadline_.expires_at(when);
    wait_for_deadline();
  }
  // A composed read or write (the headers, a response) that is between two of its steps when the timer
  // fires has nothing pending to cancel and goes on with its next step, which could wait for ever: so
  // the socket is cancelled again every `recancel_interval` until the connection arms a new deadline or
  // closes (both cancel this wait).
  void wait_for_deadline() {
    deadline_.async_wait([weak = weak_from_this()](beast::error_code error) {
      const auto self = weak.lock();
      if (error || !self || self->deadline_.expiry() > Clock::now()) return;  // cancelled, gone or moved on
      self->timed_out_ = true;
      beast::error_code ignored;
      self->stream_.socket().cancel(ignored);
      self->deadline_.expires_after(recancel_interval);
      self->wait_for_deadline();
    });
  }
  bool timed_out(beast::error_code error) const { return timed_out_ && error == asio::error::operation_aborted; }
  // Never 0, which waiting_since_ keeps for "not waiting".
  static Clock::rep now_count() { return std::max<Clock::rep>(1, Clock::now().time_since_epoch().count()); }

  void read_header() {
    const ListenerLimits& limits = state_->limits;
    parser_.emplace();
    answering_head_ = false;
    parser_->header_limit(static_cast<std::uint32_t>(limits.max_target_bytes + request_line_slack + limits.max_header_bytes +
                                                     4 * limits.max_header_count + 2));
    parser_->body_limit(limits.max_body_bytes);
    waiting_since_ = now_count();
    arm_deadline(Clock::now() + limits.header_timeout);
    bhttp::async_read_header(stream_, buffer_, *parser_,
                             [self = shared_from_this()](beast::error_code error, std::size_t) { self->on_header(error); });
  }

  void on_header(beast::error_code error) {
    const ListenerLimits& limits = state_->limits;
    waiting_since_ = 0;
    if (error == bhttp::error::header_limit) return refuse_oversized_header();
    if (error == bhttp::error::body_limit) return refuse_oversized_body();
    if (timed_out(error)) {
      if (buffer_.size() == 0) return close();  // an idle keep-alive connection: nothing to answer
      return refuse(ErrorCode::request_timeout, "the request's headers did not arrive within " +
                                                    std::to_string(limits.header_timeout.count()) + " ms");
    }
    if (error == bhttp::error::end_of_stream || error == asio::error::eof || error == asio::error::operation_aborted ||
        error == asio::error::connection_reset || error == asio::error::bad_descriptor) {
      return close();
    }
    if (error) return refuse(ErrorCode::malformed_request, "the request is not valid HTTP/1.1 (" + error.message() + ")");

    const auto& request = parser_->get();
    answering_head_ = request.method() == bhttp::verb::head;
    if (request.target().size() > limits.max_target_bytes) return refuse_long_target();
    std::size_t header_count = 0;
    std::size_t header_bytes = 0;
    for (const auto& field : request) {
      ++header_count;
      header_bytes += field.name_string().size() + field.value().size();
    }
    if (header_count > limits.max_header_count || header_bytes > limits.max_header_bytes) return refuse_oversized_header();
    if (request.count(bhttp::field::transfer_encoding) > 0 && !parser_->chunked()) {
      // RFC 9112 section 6.1: a request whose last transfer coding is not chunked has no known length.
      return refuse(ErrorCode::malformed_request, "a Transfer-Encoding that does not end in chunked gives the body no length");
    }
    if (carries_body(request.method()) && !parser_->content_length() && !parser_->chunked()) {
      return refuse(ErrorCode::length_required, "send the body with a Content-Length header or chunked");
    }
    converted_ = HttpRequest();
    if (!read_target(std::string_view(request.target().data(), request.target().size()), converted_)) {
      return refuse(ErrorCode::invalid_target, "the path or query is not valid percent-encoding");
    }
    body_start_ = Clock::now();
    body_received_ = 0;
    if (beast::iequals(request[bhttp::field::expect], "100-continue") && !parser_->is_done()) {
      auto go_on = std::make_shared<bhttp::response<bhttp::empty_body>>(bhttp::status::continue_, 11);
      arm_deadline(Clock::now() + limits.body_timeout);
      bhttp::async_write(stream_, *go_on, [self = shared_from_this(), go_on](beast::error_code write_error, std::size_t) {
        if (write_error) return self->close();
        self->read_body();
      });
      return;
    }
    read_body();
  }

  void read_body() {
    if (parser_->is_done()) return run_handler();
    const ListenerLimits& limits = state_->limits;
    const auto gap_deadline = Clock::now() + limits.body_timeout;
    const auto rate_deadline = body_start_ + time_at_least_rate(body_received_, limits);
    arm_deadline(std::min(gap_deadline, rate_deadline));
    bhttp::async_read_some(stream_, buffer_, *parser_,
                           [self = shared_from_this()](beast::error_code error, std::size_t bytes) { self->on_body(error, bytes); });
  }

  void on_body(beast::error_code error, std::size_t bytes) {
    const ListenerLimits& limits = state_->limits;
    body_received_ += bytes;
    if (error == bhttp::error::body_limit) return refuse_oversized_body();
    if (timed_out(error)) {
      return refuse(ErrorCode::request_timeout, "the body stopped for " + std::to_string(limits.body_timeout.count()) +
                                                    " ms or came slower than " + std::to_string(limits.min_body_bytes_per_second) +
                                                    " bytes a second");
    }
    if (error == bhttp::error::partial_message || error == bhttp::error::end_of_stream || error == asio::error::eof) {
      return refuse(ErrorCode::truncated_body, "the connection ended before the body was complete");
    }
    if (error == asio::error::operation_aborted || error == asio::error::connection_reset) return close();
    if (error) return refuse(ErrorCode::malformed_request, "the body's framing is not valid HTTP/1.1 (" + error.message() + ")");
    read_body();
  }

  void run_handler() {
    auto& request = parser_->get();
    converted_.method = std::string(request.method_string());
    for (const auto& field : request) {
      converted_.headers[lower_case(std::string(field.name_string()))] = std::string(field.value());
    }
    converted_.body = std::move(request.body());
    converted_.peer = peer_;
    ++state_->in_flight;
    counted_in_flight_ = true;
    HttpResponse answer;
    try {
      answer = state_->handler(converted_);
    } catch (const std::exception& failure) {
      answer = state_->refuse(ErrorCode::internal_error, failure.what());
    }
    converted_ = HttpRequest();
    const auto connection = answer.headers.find("connection");
    const bool keep_alive = parser_->keep_alive() && (connection == answer.headers.end() || lower_case(connection->second) != "close");
    send(std::move(answer), keep_alive);
  }

  void refuse_oversized_body() {
    refuse(ErrorCode::body_too_large, "the body is over the limit of " + std::to_string(state_->limits.max_body_bytes) + " bytes");
  }

  void refuse_long_target() {
    refuse(ErrorCode::target_too_long, "the request target is over " + std::to_string(state_->limits.max_target_bytes) + " bytes");
  }

  // Over the header limit: a request line that never ended (the parser has no target yet) is a long
  // target; else the fields are too many or too large.
  void refuse_oversized_header() {
    const ListenerLimits& limits = state_->limits;
    if (parser_->get().target().empty()) return refuse_long_target();
    refuse(ErrorCode::headers_too_large, "the request's headers exceed " + std::to_string(limits.max_header_count) +
                                             " fields or " + std::to_string(limits.max_header_bytes) + " bytes");
  }

  void refuse(ErrorCode code, const std::string& detail) {
    HttpResponse answer = state_->refuse(code, detail);
    send(std::move(answer), false);
  }

  void send(HttpResponse answer, bool keep_alive) {
    const ListenerLimits& limits = state_->limits;
    auto response = std::make_shared<bhttp::response<bhttp::string_body>>();
    response->version(11);
    response->result(static_cast<unsigned>(answer.status));
    for (const auto& [name, value] : answer.headers) {
      if (name != "connection" && name != "content-length" && name != "transfer-encoding") response->set(canonical_name(name), value);
    }
    const bool bodiless = answer.status < 200 || answer.status == 204 || answer.status == 304;
    if (!bodiless) {
      if (!answer.headers.count("content-type") && !answer.body.empty()) response->set(bhttp::field::content_type, "application/octet-stream");
      response->body() = std::move(answer.body);  // a result file can be megabytes: not copied
    }
    response->keep_alive(keep_alive);
    response->prepare_payload();
    if (answering_head_) {  // the headers a GET would get, without the body (RFC 9110 9.3.2)
      const std::uint64_t length = response->body().size();
      response->body().clear();
      response->content_length(length);
    }
    arm_deadline(Clock::now() + time_at_least_rate(response->body().size(), limits));
    bhttp::async_write(stream_, *response, [self = shared_from_this(), response, keep_alive](beast::error_code error, std::size_t) {
      self->on_sent(error, keep_alive);
    });
  }

  void on_sent(beast::error_code error, bool keep_alive) {
    if (counted_in_flight_) {
      --state_->in_flight;
      counted_in_flight_ = false;
    }
    if (error) return close();
    if (keep_alive) return read_header();
    linger_then_close();
  }

  void linger_then_close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    linger_deadline_ = Clock::now() + linger_time;
    lingered_ = 0;
    linger();
  }

  void linger() {
    buffer_.consume(buffer_.size());
    arm_deadline(linger_deadline_);
    stream_.async_read_some(buffer_.prepare(64 * 1024), [self = shared_from_this()](beast::error_code error, std::size_t bytes) {
      self->buffer_.commit(bytes);
      self->lingered_ += bytes;
      if (error || self->lingered_ > linger_bytes) return self->close();
      self->linger();
    });
  }

  void close() {
    deadline_.cancel();
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    stream_.close();
  }

  beast::tcp_stream stream_;
  asio::steady_timer deadline_{stream_.get_executor()};
  bool timed_out_ = false;
  beast::flat_buffer buffer_;
  std::optional<bhttp::request_parser<bhttp::string_body>> parser_;
  HttpRequest converted_;
  std::string peer_;
  Clock::time_point body_start_;
  std::uint64_t body_received_ = 0;
  Clock::time_point linger_deadline_;
  std::size_t lingered_ = 0;
  bool counted_in_flight_ = false;
  bool answering_head_ = false;
  std::atomic<Clock::rep> waiting_since_{0};
  std::atomic<bool> evicted_{false};
  std::shared_ptr<ListenerState> state_;
  std::list<std::weak_ptr<Connection>>::iterator entry_;
  bool registered_ = false;
};

tcp::endpoint listening_endpoint(asio::io_context& io, const std::string& host, int port) {
  beast::error_code error;
  const auto address = asio::ip::make_address(host, error);
  if (!error) return {address, static_cast<unsigned short>(port)};
  tcp::resolver resolver(io);
  const auto found = resolver.resolve(host, std::to_string(port), error);
  if (error || found.empty()) throw std::runtime_error("cannot resolve the address to listen on, " + host + ": " + error.message());
  return found.begin()->endpoint();
}

}  // namespace

struct BeastListener::Server {
  std::shared_ptr<ListenerState> state = std::make_shared<ListenerState>();
  asio::io_context io;
  asio::strand<asio::io_context::executor_type> accept_strand{io.get_executor()};
  tcp::acceptor acceptor{accept_strand};
  asio::steady_timer accept_retry{accept_strand};
  std::vector<std::thread> threads;
  int port = 0;
  bool closed = false;

  void accept() {
    acceptor.async_accept(asio::make_strand(io), [this](beast::error_code error, tcp::socket socket) {
      if (error == asio::error::operation_aborted || !acceptor.is_open()) return;
      if (error) {  // out of file descriptors, say: the connection waits in the backlog
        accept_retry.expires_after(accept_retry_delay);
        accept_retry.async_wait([this](beast::error_code waited) {
          if (!waited) accept();
        });
        return;
      }
      admit(std::move(socket));
      accept();
    });
  }

  // At the cap, the connection that has waited longest for its request's headers makes room.
  void admit(tcp::socket socket) {
    auto connection = std::make_shared<Connection>(std::move(socket), state);
    std::shared_ptr<Connection> evicted;
    // Held until the lock is released: the last owner of a connection unregisters it, under the lock.
    std::vector<std::shared_ptr<Connection>> candidates;
    bool over_cap = false;
    {
      const std::lock_guard lock(state->open_mutex);
      if (state->open.size() >= state->limits.max_connections) {
        // Connections on their way out (unlocked ones wait on this lock to unregister) hold no slot.
        std::size_t holding_a_slot = 0;
        Clock::rep oldest = 0;
        for (const auto& entry : state->open) {
          auto open = entry.lock();
          if (!open) continue;
          // Kept past the lock even when evicted already: closing on another thread meanwhile, this
          // copy may be its last owner, whose destructor takes the lock (here, a deadlock that stopped
          // the accepting for good).
          candidates.push_back(open);
          if (open->evicted()) continue;
          ++holding_a_slot;
          const Clock::rep since = open->waiting_since();
          if (since != 0 && (oldest == 0 || since < oldest)) {
            oldest = since;
            evicted = open;
          }
        }
        over_cap = holding_a_slot >= state->limits.max_connections;
        if (!over_cap || (evicted && !evicted->claim_for_eviction(oldest))) evicted = nullptr;
      }
      connection->register_locked();
    }
    if (over_cap && !evicted) {  // every slot busy with a request
      return connection->refuse_at_once(ErrorCode::too_many_connections,
                                        "all " + std::to_string(state->limits.max_connections) + " connections are busy with requests");
    }
    if (evicted) evicted->evict();
    connection->start();
  }
};

BeastListener::BeastListener(const std::string& host, int port, std::size_t threads, ListenerLimits limits, Handler handler,
                             RefusalWriter refuse)
    : server_(std::make_unique<Server>()) {
  server_->state->limits = limits;
  server_->state->handler = std::move(handler);
  server_->state->refuse = std::move(refuse);
  const tcp::endpoint endpoint = listening_endpoint(server_->io, host, port);
  beast::error_code error;
  tcp::acceptor& acceptor = server_->acceptor;
  acceptor.open(endpoint.protocol(), error);
  if (!error) acceptor.set_option(asio::socket_base::reuse_address(true), error);
  if (!error) acceptor.bind(endpoint, error);
  if (!error) acceptor.listen(asio::socket_base::max_listen_connections, error);
  if (error) throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) + ": " + error.message());
  server_->port = acceptor.local_endpoint().port();
  server_->accept();
  for (std::size_t i = 0; i < std::max<std::size_t>(1, threads); ++i) {
    server_->threads.emplace_back([server = server_.get()] {
      for (;;) {
        try {
          server->io.run();
          return;
        } catch (const std::exception&) {  // one connection's chain broke; it is gone, the others go on
        }
      }
    });
  }
}

BeastListener::~BeastListener() { close(std::chrono::milliseconds(0)); }

void BeastListener::close(std::chrono::milliseconds grace) {
  if (server_->closed) return;
  server_->closed = true;
  asio::post(server_->accept_strand, [server = server_.get()] {
    beast::error_code ignored;
    server->acceptor.close(ignored);
    server->accept_retry.cancel();
  });
  const auto deadline = Clock::now() + grace;
  while (in_flight() > 0 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  server_->io.stop();
  for (std::thread& thread : server_->threads) thread.join();
}

std::size_t BeastListener::in_flight() const { return server_->state->in_flight.load(); }

int BeastListener::port() const { return server_->port; }

}  // namespace flatcut::http
