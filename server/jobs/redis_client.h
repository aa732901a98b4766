// A small synchronous Redis client over hiredis, for the job queue that replicas share: the address
// from a redis:// URL, connections that report a failure as StoreUnwritable (Redis down, restarting,
// out of memory), and a pool that threads borrow connections from and that reconnects by itself.
#pragma once

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "server/jobs/job_store.h"

struct redisContext;
struct redisReply;

namespace flatcut::jobs {

struct RedisAddress {
  std::string host = "127.0.0.1";
  int port = 6379;
  int db = 0;
  std::string password;  // empty: no AUTH
  std::string text() const { return host + ":" + std::to_string(port) + "/" + std::to_string(db); }
};

// redis://[:PASSWORD@]HOST[:PORT][/DB]; throws std::invalid_argument naming what is wrong.
RedisAddress parse_redis_url(const std::string& url);

// A reply, freed with it; element(i) and the accessors read arrays and strings without copying.
class RedisReply {
 public:
  RedisReply() = default;
  explicit RedisReply(redisReply* reply);
  const redisReply* get() const { return reply_.get(); }

 private:
  std::shared_ptr<redisReply> reply_;
};

bool is_nil(const redisReply* reply);
bool is_error(const redisReply* reply);
std::string text_of(const redisReply* reply);  // a string, status or error's text; a number's digits; "" for nil
long long integer_of(const redisReply* reply);
std::size_t size_of(const redisReply* reply);  // an array's elements, 0 for anything else
const redisReply* element(const redisReply* reply, std::size_t i);

class RedisConnection {
 public:
  // Connects (and AUTHs and SELECTs); throws StoreUnwritable when Redis cannot be reached.
  // `timeout` bounds the connect and every reply (a blocking read must ask for less).
  RedisConnection(const RedisAddress& address, std::chrono::milliseconds timeout);
  ~RedisConnection();
  RedisConnection(const RedisConnection&) = delete;
  RedisConnection& operator=(const RedisConnection&) = delete;

  // One command. Throws StoreUnwritable when the connection fails (it is broken() from then on) or
  // Redis answers with an error (what() quotes it: "NOGROUP ...", "OOM ...").
  RedisReply command(const std::vector<std::string>& args);
  // Commands sent together, their replies in order; error replies are returned, not thrown (a
  // MULTI ... EXEC transaction's EXEC reply is nil when a WATCHed key changed).
  std::vector<RedisReply> pipeline(const std::vector<std::vector<std::string>>& commands);
  bool broken() const { return broken_; }

 private:
  [[noreturn]] void fail(const std::string& during);
  RedisAddress address_;
  redisContext* context_ = nullptr;
  bool broken_ = false;
};

// Connections for any thread; a broken one is dropped, and the next lease connects anew.
class RedisPool {
 public:
  RedisPool(RedisAddress address, std::chrono::milliseconds timeout) : address_(std::move(address)), timeout_(timeout) {}

  class Lease {
   public:
    Lease(RedisPool& pool, std::unique_ptr<RedisConnection> connection) : pool_(pool), connection_(std::move(connection)) {}
    ~Lease() { pool_.give_back(std::move(connection_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    RedisConnection* operator->() const { return connection_.get(); }
    RedisConnection& operator*() const { return *connection_; }

   private:
    RedisPool& pool_;
    std::unique_ptr<RedisConnection> connection_;
  };
  Lease lease();  // throws StoreUnwritable when no connection can be made
  const RedisAddress& address() const { return address_; }

 private:
  void give_back(std::unique_ptr<RedisConnection> connection);
  RedisAddress address_;
  std::chrono::milliseconds timeout_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<RedisConnection>> idle_;
};

}  // namespace flatcut::jobs
