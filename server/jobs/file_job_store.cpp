#include "server/jobs/file_job_store.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <map>
#include <memory>
#include <set>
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

// Temporary file, fsync (when durable), rename. The caller syncs the folder.
void write_file(const std::filesystem::path& path, const std::string& bytes, bool durable) {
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
  if (durable && ::fsync(fd) != 0) {
    ::close(fd);
    fail("cannot flush", temporary);
  }
  ::close(fd);
  if (::rename(temporary.c_str(), path.c_str()) != 0) fail("cannot rename", temporary);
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
  open_journal();
}

FileJobStore::~FileJobStore() = default;

void FileJobStore::open_journal() {
  const auto path = jobs_ / "journal.log";
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) fail("cannot open", path);
  journal_ = std::shared_ptr<const int>(new int(fd), [](const int* descriptor) {
    ::close(*descriptor);
    delete descriptor;
  });
}

void FileJobStore::append(const std::string& id, const std::string& line, bool durable, bool removal) {
  const std::string text = line + "\n";
  std::shared_ptr<const int> journal;
  {
    const std::lock_guard lock(journal_mutex_);
    std::size_t written = 0;
    while (written < text.size()) {
      const ssize_t n = ::write(*journal_, text.data() + written, text.size() - written);
      if (n < 0) {
        if (errno == EINTR) continue;
        fail("cannot append to", jobs_ / "journal.log");
      }
      written += static_cast<std::size_t>(n);
    }
    ++journal_lines_;
    if (removal) {
      live_lines_.erase(id);
    } else {
      live_lines_[id] = line;
    }
    if (journal_lines_ > 2 * live_lines_.size() + 1000) rewrite_journal();
    journal = journal_;
  }
  // Flushed outside the lock, so that appends from other threads go on meanwhile and one flush covers
  // them all. A rewrite only swaps journal_; this descriptor stays open while it is held here.
  if (durable && ::fdatasync(*journal) != 0) fail("cannot flush", jobs_ / "journal.log");
}

// Under journal_mutex_ (or before any other thread exists).
void FileJobStore::rewrite_journal() {
  std::string compacted;
  for (const auto& [id, line] : live_lines_) compacted += line + "\n";
  write_file(jobs_ / "journal.log", compacted, true);
  sync_folder(jobs_);
  open_journal();
  journal_lines_ = live_lines_.size();
}

void FileJobStore::create(const JobRecord& record, const JobInput& input) {
  // The input file: a JSON line of metadata, then the body's bytes as they came.
  write_file(file(record.id, ".input"), nlohmann::json{{"content_type", input.content_type}, {"query", input.query}}.dump() + "\n" + input.body, true);
  sync_folder(jobs_);
  append(record.id, record_json(record).dump(), true, false);
}

void FileJobStore::update(const JobRecord& record, bool durable) { append(record.id, record_json(record).dump(), durable, false); }

// The result file: for each kind, a line "KIND BYTES", then that many bytes.
void FileJobStore::put_results(const std::string& id, const ResultFiles& files) {
  std::string packed;
  for (const auto& [kind, bytes] : files) packed += kind + " " + std::to_string(bytes.size()) + "\n" + bytes;
  write_file(file(id, ".result"), packed, true);
  sync_folder(jobs_);
}

std::optional<std::string> FileJobStore::result(const std::string& id, const std::string& kind) const {
  const auto packed = read_whole(file(id, ".result"));
  if (!packed) return std::nullopt;
  std::size_t at = 0;
  while (at < packed->size()) {
    const std::size_t line_end = packed->find('\n', at);
    if (line_end == std::string::npos) break;
    const std::string header = packed->substr(at, line_end - at);
    const std::size_t space = header.find(' ');
    if (space == std::string::npos) break;
    const std::size_t size = std::stoull(header.substr(space + 1));
    if (header.substr(0, space) == kind) return packed->substr(line_end + 1, size);
    at = line_end + 1 + size;
  }
  return std::nullopt;
}

JobInput FileJobStore::input(const std::string& id) const {
  const auto bytes = read_whole(file(id, ".input"));
  const std::size_t line_end = bytes ? bytes->find('\n') : std::string::npos;
  if (line_end == std::string::npos) throw std::runtime_error("the input of job " + id + " is missing or damaged in " + jobs_.string());
  const nlohmann::json meta = nlohmann::json::parse(bytes->substr(0, line_end));
  return {meta.at("content_type").get<std::string>(), meta.at("query").get<std::map<std::string, std::string>>(), bytes->substr(line_end + 1)};
}

std::vector<JobRecord> FileJobStore::load_all() {
  std::map<std::string, JobRecord> latest;
  if (const auto journal = read_whole(jobs_ / "journal.log")) {
    std::istringstream lines(*journal);
    std::string line;
    while (std::getline(lines, line)) {
      try {
        const nlohmann::json parsed = nlohmann::json::parse(line);
        if (parsed.value("removed", false)) {
          latest.erase(parsed.at("id").get<std::string>());
        } else {
          JobRecord record = record_from(parsed);
          latest[record.id] = std::move(record);
        }
      } catch (const std::exception&) {
        // The last line, cut short by a crash: it was never acknowledged.
      }
    }
  }
  // Compact: the journal again with one line per live job, swapped in atomically.
  live_lines_.clear();
  for (const auto& [id, record] : latest) live_lines_[id] = record_json(record).dump();
  rewrite_journal();
  // What a crash left behind: temporary files; inputs whose record was never written (never
  // acknowledged, so nobody is waiting for them); the rest of a job whose removal was cut short.
  for (const auto& entry : std::filesystem::directory_iterator(jobs_)) {
    const std::string name = entry.path().filename().string();
    const std::string id = name.substr(0, name.find('.'));
    const auto extension = entry.path().extension();
    if (extension == ".tmp" || ((extension == ".input" || extension == ".result") && !latest.count(id))) {
      std::filesystem::remove(entry.path());
    }
  }
  std::vector<JobRecord> records;
  for (auto& [id, record] : latest) records.push_back(std::move(record));
  return records;
}

void FileJobStore::remove(const std::string& id) {
  // The journal line first: without it the files are debris that load_all() clears.
  append(id, nlohmann::json{{"id", id}, {"removed", true}}.dump(), false, true);
  std::filesystem::remove(file(id, ".result"));
  std::filesystem::remove(file(id, ".input"));
}

}  // namespace flatcut::jobs
