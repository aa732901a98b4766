#include "server/jobs/redis_client.h"

#include <hiredis/hiredis.h>

#include <charconv>
#include <stdexcept>

namespace flatcut::jobs {

namespace {

int port_number(const std::string& text, const std::string& url) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < 1 || value > 65535) {
    throw std::invalid_argument("the store URL '" + url + "' has the port '" + text + "', not a number from 1 to 65535");
  }
  return value;
}

timeval as_timeval(std::chrono::milliseconds timeout) {
  return timeval{static_cast<time_t>(timeout.count() / 1000), static_cast<suseconds_t>((timeout.count() % 1000) * 1000)};
}

}  // namespace

RedisAddress parse_redis_url(const std::string& url) {
  const std::string scheme = "redis://";
  if (url.rfind(scheme, 0) != 0) throw std::invalid_argument("the store URL '" + url + "' does not start with redis://");
  std::string rest = url.substr(scheme.size());
  RedisAddress address;
  if (const auto at = rest.rfind('@'); at != std::string::npos) {
    const std::string credentials = rest.substr(0, at);
    address.password = credentials.substr(credentials.find(':') == std::string::npos ? 0 : credentials.find(':') + 1);
    rest = rest.substr(at + 1);
  }
  if (const auto slash = rest.find('/'); slash != std::string::npos) {
    const std::string db = rest.substr(slash + 1);
    if (!db.empty()) {
      const auto [end, error] = std::from_chars(db.data(), db.data() + db.size(), address.db);
      if (error != std::errc() || end != db.data() + db.size() || address.db < 0) {
        throw std::invalid_argument("the store URL '" + url + "' names the database '" + db + "', not a number");
      }
    }
    rest = rest.substr(0, slash);
  }
  if (const auto colon = rest.rfind(':'); colon != std::string::npos) {
    address.port = port_number(rest.substr(colon + 1), url);
    rest = rest.substr(0, colon);
  }
  if (!rest.empty()) address.host = rest;
  return address;
}

RedisReply::RedisReply(redisReply* reply) : reply_(reply, [](redisReply* r) { freeReplyObject(r); }) {}

bool is_nil(const redisReply* reply) { return reply == nullptr || reply->type == REDIS_REPLY_NIL; }
bool is_error(const redisReply* reply) { return reply != nullptr && reply->type == REDIS_REPLY_ERROR; }

std::string text_of(const redisReply* reply) {
  if (reply == nullptr) return {};
  switch (reply->type) {
    case REDIS_REPLY_STRING:
    case REDIS_REPLY_STATUS:
    case REDIS_REPLY_ERROR: return std::string(reply->str, reply->len);
    case REDIS_REPLY_INTEGER: return std::to_string(reply->integer);
    default: return {};
  }
}

long long integer_of(const redisReply* reply) {
  if (reply == nullptr) return 0;
  if (reply->type == REDIS_REPLY_INTEGER) return reply->integer;
  const std::string text = text_of(reply);
  long long value = 0;
  std::from_chars(text.data(), text.data() + text.size(), value);
  return value;
}

std::size_t size_of(const redisReply* reply) { return reply != nullptr && reply->type == REDIS_REPLY_ARRAY ? reply->elements : 0; }

const redisReply* element(const redisReply* reply, std::size_t i) { return i < size_of(reply) ? reply->element[i] : nullptr; }

RedisConnection::RedisConnection(const RedisAddress& address, std::chrono::milliseconds timeout) : address_(address) {
  context_ = redisConnectWithTimeout(address.host.c_str(), address.port, as_timeval(timeout));
  if (context_ == nullptr || context_->err != 0) fail("connecting");
  if (redisSetTimeout(context_, as_timeval(timeout)) != REDIS_OK) fail("setting its timeout");
  if (!address.password.empty()) command({"AUTH", address.password});
  if (address.db != 0) command({"SELECT", std::to_string(address.db)});
}

RedisConnection::~RedisConnection() {
  if (context_ != nullptr) redisFree(context_);
}

void RedisConnection::fail(const std::string& during) {
  broken_ = true;
  const std::string why = context_ == nullptr ? "out of memory" : context_->err != 0 ? std::string(context_->errstr) : "no reply";
  throw StoreUnwritable("the job store (Redis at " + address_.text() + ") cannot be reached: " + why, "redis " + during);
}

RedisReply RedisConnection::command(const std::vector<std::string>& args) {
  std::vector<RedisReply> replies = pipeline({args});
  const redisReply* reply = replies.front().get();
  if (is_error(reply)) {
    throw StoreUnwritable("the job store (Redis at " + address_.text() + ") answered " + args.front() + ": " + text_of(reply),
                          "redis " + args.front());
  }
  return replies.front();
}

std::vector<RedisReply> RedisConnection::pipeline(const std::vector<std::vector<std::string>>& commands) {
  if (broken_) fail("sending");
  for (const std::vector<std::string>& args : commands) {
    std::vector<const char*> pointers;
    std::vector<std::size_t> lengths;
    for (const std::string& arg : args) {
      pointers.push_back(arg.data());
      lengths.push_back(arg.size());
    }
    if (redisAppendCommandArgv(context_, static_cast<int>(args.size()), pointers.data(), lengths.data()) != REDIS_OK) {
      fail("sending " + args.front());
    }
  }
  std::vector<RedisReply> replies;
  for (const std::vector<std::string>& args : commands) {
    void* reply = nullptr;
    if (redisGetReply(context_, &reply) != REDIS_OK || reply == nullptr) fail("waiting for " + args.front());
    replies.emplace_back(static_cast<redisReply*>(reply));
  }
  return replies;
}

RedisPool::Lease RedisPool::lease() {
  {
    const std::lock_guard lock(mutex_);
    if (!idle_.empty()) {
      std::unique_ptr<RedisConnection> connection = std::move(idle_.back());
      idle_.pop_back();
      return Lease(*this, std::move(connection));
    }
  }
  return Lease(*this, std::make_unique<RedisConnection>(address_, timeout_));
}

void RedisPool::give_back(std::unique_ptr<RedisConnection> connection) {
  if (!connection || connection->broken()) return;
  const std::lock_guard lock(mutex_);
  idle_.push_back(std::move(connection));
}

}  // namespace flatcut::jobs
