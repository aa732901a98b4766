// Jobs in DATA_DIR/jobs/ as append-only segment files (NNNNNNNNNNNN.log): every input, result and change
// of a record is an entry appended to the newest segment, and an index in memory says where each job's
// live entries are. An entry is a header line "KIND ID BYTES CRC32\n" and then BYTES bytes; kinds are
// `input` (a JSON line of metadata, then the body as it came), `record` (the record as JSON; the last one
// of a job wins), `result:KIND` (one output file) and `removed`.
//
// Why segments: a file or two per job (create, fsync, rename, fsync the folder) cost three times the job
// itself on ext4; appending costs one fdatasync, and concurrent appends share it (group commit).
// At start the segments are read oldest first. An entry whose header, checksum or contents do not hold
// is skipped, and the scan resynchronises on the next whole entry, so a flipped bit
// costs that entry only (damage(), logged and counted by the service); a tail cut short by a crash while
// appending was never acknowledged and is dropped. Each start appends to a new segment, so a torn tail
// is never written after.
//
// Space: a segment is rolled over at `segment_bytes`. Segments are deleted oldest first, once nothing
// live is left in them; when the segments hold more than twice the live bytes (plus one segment), the
// live entries of the oldest are copied forward and it is deleted. Deleting strictly oldest first keeps
// a `removed` entry until every older entry it overrides is gone, so a removed job never comes back.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "server/jobs/job_store.h"

namespace flatcut::jobs {

class FileJobStore : public JobStore {
 public:
  static constexpr std::uint64_t default_segment_bytes = 64ull << 20;

  // Reads what the folder holds (creating it if needed); throws std::runtime_error if it cannot.
  explicit FileJobStore(std::filesystem::path data_dir, std::uint64_t segment_bytes = default_segment_bytes);
  ~FileJobStore() override;
  FileJobStore(const FileJobStore&) = delete;
  FileJobStore& operator=(const FileJobStore&) = delete;

  void create(const JobRecord& record, const JobInput& input) override;
  void update(const JobRecord& record, bool durable = true) override;
  void finish(const JobRecord& record, const ResultFiles& files, bool durable = true) override;
  void keep_result(const std::string& id, const std::string& kind, const std::string& bytes) override;
  void sync() override;
  std::optional<std::string> result(const std::string& id, const std::string& kind) const override;
  JobInput input(const std::string& id) const override;
  std::vector<JobRecord> load_all() override;
  void remove(const std::string& id) override;
  void check_writable() override;
  std::vector<StoreDamage> damage() const override;

  std::size_t segment_count() const;  // for tests of reclamation

 private:
  struct Location {
    std::uint64_t segment = 0;
    std::uint64_t offset = 0;  // of the payload
    std::uint64_t size = 0;    // of the payload
    std::uint64_t entry_size = 0;  // header and payload: what the entry takes in its segment
  };
  struct Held {
    Location record;
    std::string record_json;
    Location input;
    std::map<std::string, Location> results;  // by kind
  };
  struct Segment {
    std::shared_ptr<const int> reader;  // O_RDONLY descriptor, kept open by readers past deletion
    std::uint64_t size = 0;
    std::uint64_t live = 0;  // bytes of entries still in the index
  };
  struct Entry {
    std::string kind;
    std::string id;
    std::string payload;
  };

  void scan(std::uint64_t number);
  void settle_damaged_jobs();
  void open_new_segment(std::uint64_t number);
  struct Place {
    std::shared_ptr<const int> reader;
    Location at;
  };
  // Appends the entries with one write; returns the sequence number to pass to make_durable().
  std::uint64_t append(const std::vector<Entry>& entries);
  void write_entries(const std::vector<Entry>& entries);
  void make_durable(std::uint64_t sequence);
  void index(const std::string& kind, const std::string& id, const std::string& payload, const Location& at);
  void forget(const Location& at);
  void reclaim();
  Place locate(const Location& at) const;
  std::string read(const Place& place) const;
  std::filesystem::path segment_path(std::uint64_t number) const;

  const std::filesystem::path jobs_;
  const std::uint64_t segment_bytes_;
  mutable std::mutex mutex_;  // everything below but synced_
  std::map<std::uint64_t, Segment> segments_;
  std::uint64_t current_ = 0;
  std::shared_ptr<const int> writer_;  // O_APPEND descriptor of the current segment
  std::map<std::string, Held> jobs_held_;
  std::uint64_t live_bytes_ = 0;
  std::uint64_t total_bytes_ = 0;
  std::uint64_t appended_ = 0;  // sequence of the last append
  std::vector<StoreDamage> damage_;  // found by the start-up scan
  std::map<std::uint64_t, std::uint64_t> torn_tails_;  // segment -> where its torn tail begins
  std::mutex sync_mutex_;       // one fdatasync at a time; the waiting ones find theirs done
  std::atomic<std::uint64_t> synced_{0};
};

}  // namespace flatcut::jobs
