// Jobs in DATA_DIR/jobs/: ID.input (the request as it came) and ID.result (every output kind in one
// file), each written once to a temporary name, flushed with fsync and renamed; and journal.log, where
// every change of a record is appended as one JSON line (flushed with fdatasync when durable). The last
// line of a job wins; a line cut short by a crash is ignored, which is safe because it was never
// acknowledged. A job exists once its first line is in the journal; create() writes it last. Records
// live in a journal rather than a file each because rewriting a file per change (new inode, old one
// freed) made ext4's inode allocator scan its recently freed inodes and cost more than the jobs.
// The journal is rewritten with only the live records at start and whenever it has grown to twice
// their number (plus 1,000 lines), so that it does not grow with the jobs that came and went.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "server/jobs/job_store.h"

namespace flatcut::jobs {

class FileJobStore : public JobStore {
 public:
  // Creates the folder if needed; throws std::runtime_error if it cannot.
  explicit FileJobStore(std::filesystem::path data_dir);
  ~FileJobStore() override;
  FileJobStore(const FileJobStore&) = delete;
  FileJobStore& operator=(const FileJobStore&) = delete;

  void create(const JobRecord& record, const JobInput& input) override;
  void update(const JobRecord& record, bool durable = true) override;
  void put_results(const std::string& id, const ResultFiles& files) override;
  std::optional<std::string> result(const std::string& id, const std::string& kind) const override;
  JobInput input(const std::string& id) const override;
  std::vector<JobRecord> load_all() override;
  void remove(const std::string& id) override;

 private:
  std::filesystem::path file(const std::string& id, const char* extension) const { return jobs_ / (id + extension); }
  // removal: the line records that the job is gone.
  void append(const std::string& id, const std::string& line, bool durable, bool removal);
  void open_journal();
  void rewrite_journal();
  std::filesystem::path jobs_;
  std::mutex journal_mutex_;
  std::shared_ptr<const int> journal_;  // append-only descriptor of journal.log, closed with its last holder
  std::size_t journal_lines_ = 0;
  std::map<std::string, std::string> live_lines_;  // id -> its last journal line
};

}  // namespace flatcut::jobs
