#include "server/jobs/file_job_store.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace flatcut::jobs {

namespace {

[[noreturn]] void fail(const std::string& what, const std::filesystem::path& path) {
  throw std::runtime_error(what + " " + path.string() + ": " + std::strerror(errno));
}

void sync_folder(const std::filesystem::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) fail("cannot open folder", folder);
  ::fsync(fd);
  ::close(fd);
}

// Temporary file, fsync, rename, fsync of the folder.
void write_durably(const std::filesystem::path& path, const std::string& bytes) {
  const std::filesystem::path temporary = path.string() + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) fail("cannot create", temporary);
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      fail("cannot write", temporary);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("cannot flush", temporary);
  }
  ::close(fd);
  if (::rename(temporary.c_str(), path.c_str()) != 0) fail("cannot rename", temporary);
  sync_folder(path.parent_path());
}

std::optional<std::string> read_whole(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

nlohmann::json record_json(const JobRecord& r) {
  nlohmann::json out = {{"id", r.id},
                        {"state", to_string(r.state)},
                        {"progress", r.progress},
                        {"stage", r.stage},
                        {"created_at_ms", r.created_at_ms},
                        {"started_at_ms", r.started_at_ms},
                        {"finished_at_ms", r.finished_at_ms},
                        {"idempotency_key", r.idempotency_key},
                        {"body_digest", r.body_digest},
                        {"attempts", r.attempts}};
  if (r.error) out["error"] = {{"code", r.error->code}, {"detail", r.error->detail}};
  return out;
}

JobRecord record_from(const nlohmann::json& in) {
  JobRecord r;
  r.id = in.at("id").get<std::string>();
  r.state = parse_job_state(in.at("state").get<std::string>()).value();
  r.progress = in.at("progress").get<double>();
  r.stage = in.at("stage").get<std::string>();
  r.created_at_ms = in.at("created_at_ms").get<std::int64_t>();
  r.started_at_ms = in.at("started_at_ms").get<std::int64_t>();
  r.finished_at_ms = in.at("finished_at_ms").get<std::int64_t>();
  r.idempotency_key = in.at("idempotency_key").get<std::string>();
  r.body_digest = in.at("body_digest").get<std::string>();
  r.attempts = in.at("attempts").get<int>();
  if (in.contains("error")) r.error = JobError{in["error"].at("code").get<std::string>(), in["error"].at("detail").get<std::string>()};
  return r;
}

}  // namespace

FileJobStore::FileJobStore(std::filesystem::path data_dir) : jobs_(std::move(data_dir) / "jobs") {
  std::filesystem::create_directories(jobs_);
}

void FileJobStore::create(const JobRecord& record, const JobInput& input) {
  const auto dir = folder(record.id);
  std::filesystem::create_directories(dir);
  write_durably(dir / "input.json", nlohmann::json{{"content_type", input.content_type}, {"query", input.query}}.dump());
  write_durably(dir / "input.body", input.body);
  write_durably(dir / "job.json", record_json(record).dump());
  sync_folder(jobs_);
}

void FileJobStore::update(const JobRecord& record) { write_durably(folder(record.id) / "job.json", record_json(record).dump()); }

void FileJobStore::put_results(const std::string& id, const ResultFiles& files) {
  for (const auto& [kind, bytes] : files) write_durably(folder(id) / ("result." + kind), bytes);
}

std::optional<std::string> FileJobStore::result(const std::string& id, const std::string& kind) const {
  return read_whole(folder(id) / ("result." + kind));
}

JobInput FileJobStore::input(const std::string& id) const {
  const auto meta = read_whole(folder(id) / "input.json");
  const auto body = read_whole(folder(id) / "input.body");
  if (!meta || !body) throw std::runtime_error("the input of job " + id + " is missing from " + folder(id).string());
  const nlohmann::json parsed = nlohmann::json::parse(*meta);
  return {parsed.at("content_type").get<std::string>(), parsed.at("query").get<std::map<std::string, std::string>>(), *body};
}

std::vector<JobRecord> FileJobStore::load_all() {
  std::vector<JobRecord> records;
  std::vector<std::filesystem::path> half_written;
  for (const auto& entry : std::filesystem::directory_iterator(jobs_)) {
    if (!entry.is_directory()) continue;
    const auto text = read_whole(entry.path() / "job.json");
    if (!text) {  // created but never acknowledged
      half_written.push_back(entry.path());
      continue;
    }
    try {
      records.push_back(record_from(nlohmann::json::parse(*text)));
    } catch (const std::exception&) {
      half_written.push_back(entry.path());  // cannot happen with rename; refuse to trust it anyway
    }
  }
  for (const auto& path : half_written) std::filesystem::remove_all(path);
  return records;
}

void FileJobStore::remove(const std::string& id) {
  std::filesystem::remove_all(folder(id));
  sync_folder(jobs_);
}

}  // namespace flatcut::jobs
