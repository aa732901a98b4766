// Jobs as files under DATA_DIR/jobs/ID/: job.json (the record), input.json and input.body (the request
// as it came), result.KIND (outputs). Each file is written to a temporary name, flushed with fsync and
// renamed, and the directory is synced, so a crash (kill -9 included) leaves the old file or the new
// one, never half of one. A job exists once its job.json does; create() writes it last.
#pragma once

#include <filesystem>

#include "server/jobs/job_store.h"

namespace flatcut::jobs {

class FileJobStore : public JobStore {
 public:
  // Creates the folder if needed; throws std::runtime_error if it cannot.
  explicit FileJobStore(std::filesystem::path data_dir);

  void create(const JobRecord& record, const JobInput& input) override;
  void update(const JobRecord& record) override;
  void put_results(const std::string& id, const ResultFiles& files) override;
  std::optional<std::string> result(const std::string& id, const std::string& kind) const override;
  JobInput input(const std::string& id) const override;
  std::vector<JobRecord> load_all() override;
  void remove(const std::string& id) override;

 private:
  std::filesystem::path folder(const std::string& id) const { return jobs_ / id; }
  std::filesystem::path jobs_;
};

}  // namespace flatcut::jobs
