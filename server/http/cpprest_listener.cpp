#include "server/http/cpprest_listener.h"

#include <cpprest/http_listener.h>
#include <cpprest/uri.h>
#include <pplx/threadpool.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <thread>

namespace flatcut::http {

namespace {

namespace listener = web::http::experimental::listener;

// "retry-after" -> "Retry-After": names are stored lower-cased, sent as people write them.
std::string canonical_name(std::string name) {
  bool start = true;
  for (char& c : name) {
    if (start && c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
    start = c == '-';
  }
  return name;
}

// cpprestsdk sends an answer only once it has read the whole request body, and keeps what it reads;
// a refused body is read and thrown away in small pieces, so that it costs no memory.
void discard_body(const web::http::http_request& request) {
  auto body = request.body().streambuf();
  auto chunk = std::make_shared<std::vector<std::uint8_t>>(64 * 1024);
  auto next = std::make_shared<std::function<void()>>();
  *next = [body, chunk, next]() mutable {
    body.getn(chunk->data(), chunk->size()).then([chunk, next](pplx::task<std::size_t> read) {
      std::size_t count = 0;
      try {
        count = read.get();
      } catch (...) {
      }
      if (count > 0) {
        (*next)();
      } else {
        *next = nullptr;  // breaks the cycle next -> lambda -> next
      }
    });
  };
  (*next)();
}

void send(web::http::http_request& request, HttpResponse answer) {
  web::http::http_response response(static_cast<web::http::status_code>(answer.status));
  std::string content_type = "application/octet-stream";
  for (const auto& [name, value] : answer.headers) {
    if (name == "content-type") content_type = value;
  }
  response.set_body(std::move(answer.body), content_type);  // a result file can be megabytes: not copied
  for (const auto& [name, value] : answer.headers) {
    if (name != "content-type") response.headers().add(canonical_name(name), value);
  }
  // A failed send (the client went away) has nobody left to tell. Its exception must still be observed:
  // pplx calls std::terminate for a task exception nobody looked at.
  try {
    request.reply(response).then([](pplx::task<void> sent) {
      try {
        sent.get();
      } catch (...) {
      }
    });
  } catch (...) {
  }
}

// The local port of the one listening TCP socket this process holds, found by its inode in the kernel's
// socket tables: cpprestsdk does not say which port it bound when asked for port 0. 0 if none.
int listening_port_of_this_process() {
  std::set<unsigned long> socket_inodes;
  std::error_code ignored;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd", ignored)) {
    const std::string target = std::filesystem::read_symlink(fd.path(), ignored).string();  // "socket:[12345]"
    if (target.rfind("socket:[", 0) == 0) socket_inodes.insert(std::stoul(target.substr(8)));
  }
  for (const char* table : {"/proc/self/net/tcp", "/proc/self/net/tcp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // the column names
    while (std::getline(in, line)) {
      // sl local_address rem_address st tx:rx tr:when retrnsmt uid timeout inode ...
      std::istringstream fields(line);
      std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout;
      unsigned long inode = 0;
      fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >> timeout >> inode;
      constexpr const char* listening = "0A";
      if (state == listening && socket_inodes.count(inode)) return std::stoi(local.substr(local.find(':') + 1), nullptr, 16);
    }
  }
  return 0;
}

}  // namespace

struct CpprestListener::Impl {
  listener::http_listener listener;
  explicit Impl(const std::string& address) : listener(address) {}
};

void CpprestListener::use_threads(std::size_t count) { crossplat::threadpool::initialize_with_threads(count); }

CpprestListener::CpprestListener(const std::string& address, ListenerLimits limits, Handler handler, RefusalWriter refuse)
    : impl_(std::make_unique<Impl>(address)), in_flight_(std::make_shared<std::atomic<std::size_t>>(0)) {
  auto in_flight = in_flight_;
  const auto serve = [limits, handler, refuse, in_flight](web::http::http_request request) {
    ++*in_flight;
    // Counts the request as answered when the last copy of `done` goes, on every path out, the body
    // continuation's included.
    std::shared_ptr<std::atomic<std::size_t>> done(in_flight.get(), [in_flight](std::atomic<std::size_t>*) { --*in_flight; });
    HttpRequest converted;
    converted.method = request.method();
    try {
      converted.path = web::uri::decode(request.relative_uri().path());
      for (const auto& [name, value] : web::uri::split_query(request.relative_uri().query())) {
        converted.query[web::uri::decode(name)] = web::uri::decode(value);
      }
    } catch (const web::uri_exception&) {  // "%zz": cpprestsdk's decoder throws
      send(request, refuse(ErrorCode::invalid_target, "the path or query is not valid percent-encoding"));
      return;
    }
    std::size_t header_bytes = 0;
    for (const auto& [name, value] : request.headers()) {
      converted.headers[lower_case(name)] = value;
      header_bytes += name.size() + value.size();
    }
    converted.peer = request.remote_address();
    if (converted.headers.size() > limits.max_header_count || header_bytes > limits.max_header_bytes) {
      discard_body(request);
      send(request, refuse(ErrorCode::headers_too_large,
                           "the request's headers exceed " + std::to_string(limits.max_header_count) + " fields or " +
                               std::to_string(limits.max_header_bytes) + " bytes"));
      return;
    }
    const bool has_body = converted.method == "POST" || converted.method == "PUT" || converted.method == "PATCH";
    if (has_body) {
      const auto length = converted.header("content-length");
      if (!length) {
        // Chunked or unbounded: cpprestsdk would buffer it all before we could count it.
        HttpResponse refusal = refuse(ErrorCode::length_required, "send the body with a Content-Length header (chunked uploads are not accepted)");
        refusal.headers["connection"] = "close";
        discard_body(request);
        send(request, std::move(refusal));
        return;
      }
      if (request.headers().content_length() > limits.max_body_bytes) {
        HttpResponse refusal = refuse(ErrorCode::body_too_large,
                                      "the body has " + *length + " bytes; the limit is " + std::to_string(limits.max_body_bytes));
        refusal.headers["connection"] = "close";
        discard_body(request);
        send(request, std::move(refusal));
        return;
      }
    }
    request.extract_vector().then([request, converted, handler, refuse, done](pplx::task<std::vector<unsigned char>> body) mutable {
      try {
        const std::vector<unsigned char> bytes = body.get();
        converted.body.assign(bytes.begin(), bytes.end());
      } catch (const std::exception&) {
        send(request, refuse(ErrorCode::truncated_body, "the connection ended before the body was complete"));
        return;
      }
      HttpResponse answer;
      try {
        answer = handler(converted);
      } catch (const std::exception& error) {
        answer = refuse(ErrorCode::internal_error, error.what());
      }
      send(request, std::move(answer));
    });
  };
  impl_->listener.support(serve);
  // cpprestsdk answers OPTIONS (no CORS headers) and TRACE (an echo) itself unless told otherwise.
  impl_->listener.support(web::http::methods::OPTIONS, serve);
  impl_->listener.support(web::http::methods::TRCE, serve);
  impl_->listener.open().wait();  // at start-up, before any handler exists: no pool thread to block
  port_ = impl_->listener.uri().port();
  if (port_ == 0) port_ = listening_port_of_this_process();
  if (port_ == 0) throw std::runtime_error("listening on " + address + ", but the port the system chose is not in /proc/self/net");
}

CpprestListener::~CpprestListener() {
  try {
    impl_->listener.close().wait();
  } catch (...) {
  }
}

void CpprestListener::close(std::chrono::milliseconds grace) {
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (in_flight_->load() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  impl_->listener.close().wait();
}

}  // namespace flatcut::http
