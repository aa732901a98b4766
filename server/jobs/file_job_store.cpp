#include "server/jobs/file_job_store.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace flatcut::jobs {

namespace {

constexpr std::size_t max_header_bytes = 256;  // "result:json ID BYTES CRC" is under 80

[[noreturn]] void fail(const std::string& what, const std::filesystem::path& path) {
  throw std::runtime_error(what + " " + path.string() + ": " + std::strerror(errno));
}

// A write, flush or new segment refused (ENOSPC, EIO, ...): what clients may hear, and where, for the log.
[[noreturn]] void fail_to_write(const std::string& what, const std::filesystem::path& path) {
  const int error = errno;
  throw StoreUnwritable(std::string("the job store cannot write: ") + std::strerror(error), what + " " + path.string());
}

std::shared_ptr<const int> shared_descriptor(int fd) {
  return std::shared_ptr<const int>(new int(fd), [](const int* descriptor) {
    ::close(*descriptor);
    delete descriptor;
  });
}

void sync_folder(const std::filesystem::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) fail_to_write("cannot open folder", folder);
  const int synced = ::fsync(fd);
  ::close(fd);
  if (synced != 0) fail_to_write("cannot flush folder", folder);
}

std::uint32_t checksum(std::string_view bytes) {
  return static_cast<std::uint32_t>(::crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

std::string header(std::string_view kind, std::string_view id, std::string_view payload) {
  char crc[9];
  std::snprintf(crc, sizeof crc, "%08x", checksum(payload));
  return std::string(kind) + " " + std::string(id) + " " + std::to_string(payload.size()) + " " + crc + "\n";
}

// Parses "KIND ID BYTES CRC" into its fields; false if it is not such a line.
bool parse_header(std::string_view line, std::string& kind, std::string& id, std::uint64_t& bytes, std::uint32_t& crc) {
  std::string_view fields[4];
  for (auto& field : fields) {
    const std::size_t space = line.find(' ');
    field = line.substr(0, space);
    if (field.empty()) return false;
    line = space == std::string_view::npos ? std::string_view{} : line.substr(space + 1);
  }
  if (!line.empty()) return false;
  const auto [bytes_end, bytes_error] = std::from_chars(fields[2].data(), fields[2].data() + fields[2].size(), bytes);
  const auto [crc_end, crc_error] = std::from_chars(fields[3].data(), fields[3].data() + fields[3].size(), crc, 16);
  if (bytes_error != std::errc{} || bytes_end != fields[2].data() + fields[2].size()) return false;
  if (crc_error != std::errc{} || crc_end != fields[3].data() + fields[3].size()) return false;
  kind = fields[0];
  id = fields[1];
  return true;
}

// An entry at `offset` whose header parses with a kind the store writes, whose payload is all there and
// whose checksum holds.
struct WholeEntry {
  std::string kind, id;
  std::size_t payload_at = 0, size = 0;
};

std::optional<WholeEntry> whole_entry_at(std::string_view bytes, std::size_t offset) {
  const std::size_t line_end = bytes.find('\n', offset);
  if (line_end == std::string_view::npos || line_end - offset > max_header_bytes) return std::nullopt;
  WholeEntry entry;
  std::uint64_t size = 0;
  std::uint32_t crc = 0;
  if (!parse_header(bytes.substr(offset, line_end - offset), entry.kind, entry.id, size, crc)) return std::nullopt;
  // Only the kinds the store writes: a mesh line such as "v 0 0 0" parses as a header of an empty entry.
  const bool known = entry.kind == "input" || entry.kind == "record" || entry.kind == "removed" || entry.kind.rfind("result:", 0) == 0;
  if (!known) return std::nullopt;
  // Ids are the service's own (hex and a dash): printable ASCII, which the records' JSON can hold.
  if (!std::all_of(entry.id.begin(), entry.id.end(), [](char c) { return c > ' ' && c <= '~'; })) return std::nullopt;
  entry.payload_at = line_end + 1;
  if (size > bytes.size() - entry.payload_at) return std::nullopt;
  entry.size = static_cast<std::size_t>(size);
  if (checksum(bytes.substr(entry.payload_at, entry.size)) != crc) return std::nullopt;
  return entry;
}

// Where the first whole entry at or after `from` begins (the end of `bytes` if none does). Entries
// follow each other without a separator and payloads need not end in a newline, so a header may begin
// anywhere: every place a kind's name begins is tried.
std::size_t next_whole_entry(std::string_view bytes, std::size_t from) {
  for (std::size_t at = from; at < bytes.size(); ++at) {
    std::size_t candidate = bytes.size();
    for (const std::string_view kind : {"input ", "record ", "removed ", "result:"}) candidate = std::min(candidate, bytes.find(kind, at));
    if (candidate == std::string_view::npos || candidate >= bytes.size()) return bytes.size();
    if (whole_entry_at(bytes, candidate)) return candidate;
    at = candidate;
  }
  return bytes.size();
}

std::string read_file(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) fail("cannot open", path);
  std::string bytes;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      fail("cannot read", path);
    }
    if (n == 0) break;
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return bytes;
}

// Why a whole entry still cannot be used (empty if it can): a record that is not a job's record, an
// input without its metadata line. Their checksums hold, so only a bug or another program wrote them.
std::string why_unusable(const WholeEntry& entry, std::string_view payload) {
  try {
    if (entry.kind == "record") {
      if (record_from(nlohmann::json::parse(payload)).id != entry.id) return "a record of another job than its header names";
    } else if (entry.kind == "input") {
      const std::size_t line_end = payload.find('\n');
      if (line_end == std::string_view::npos) return "an input without its metadata line";
      const nlohmann::json meta = nlohmann::json::parse(payload.substr(0, line_end));
      meta.at("content_type").get<std::string>();
      meta.at("query").get<std::map<std::string, std::string>>();
    }
  } catch (const std::exception& error) {  // nlohmann's errors, an unknown state
    return "a " + entry.kind + " entry that does not read: " + error.what();
  }
  return {};
}

// Segment numbers are the file names: 12 decimal digits, so that they sort as numbers do.
std::optional<std::uint64_t> segment_number(const std::filesystem::path& path) {
  const std::string stem = path.stem().string();
  if (path.extension() != ".log" || stem.size() != 12 || !std::all_of(stem.begin(), stem.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  return std::stoull(stem);
}

}  // namespace

FileJobStore::FileJobStore(std::filesystem::path data_dir, std::uint64_t segment_bytes)
    : jobs_(std::move(data_dir) / "jobs"), segment_bytes_(segment_bytes) {
  std::filesystem::create_directories(jobs_);
  std::vector<std::uint64_t> numbers;
  for (const auto& file : std::filesystem::directory_iterator(jobs_)) {
    if (const auto number = segment_number(file.path())) numbers.push_back(*number);
  }
  std::sort(numbers.begin(), numbers.end());
  const std::lock_guard lock(mutex_);
  for (const std::uint64_t number : numbers) scan(number);
  settle_damaged_jobs();
  open_new_segment(numbers.empty() ? 1 : numbers.back() + 1);
  reclaim();
}

FileJobStore::~FileJobStore() = default;

std::filesystem::path FileJobStore::segment_path(std::uint64_t number) const {
  char name[32];
  std::snprintf(name, sizeof name, "%012llu.log", static_cast<unsigned long long>(number));
  return jobs_ / name;
}

// Under mutex_ (in the constructor).
void FileJobStore::scan(std::uint64_t number) {
  const auto path = segment_path(number);
  const std::string bytes = read_file(path);
  const int reader = ::open(path.c_str(), O_RDONLY);
  if (reader < 0) fail("cannot open", path);
  segments_[number] = Segment{shared_descriptor(reader), bytes.size(), 0};
  total_bytes_ += bytes.size();
  std::size_t at = 0;
  while (at < bytes.size()) {
    const std::optional<WholeEntry> entry = whole_entry_at(bytes, at);
    const std::string_view payload = entry ? std::string_view(bytes).substr(entry->payload_at, entry->size) : std::string_view{};
    const std::string unusable = entry ? why_unusable(*entry, payload) : "its header or checksum does not hold";
    if (unusable.empty()) {
      index(entry->kind, entry->id, std::string(payload), Location{number, entry->payload_at, entry->size, entry->payload_at + entry->size - at});
      at = entry->payload_at + entry->size;
      continue;
    }
    const std::size_t next = next_whole_entry(bytes, at + 1);
    // A segment's end with no whole entry in it: a crash cut its last append short (each start appends
    // to a new segment, so any segment may end so), or damage there, which cannot be told apart.
    const bool torn_tail = next == bytes.size() && !entry;
    if (torn_tail) torn_tails_[number] = at;
    damage_.push_back({path.filename().string(), at, next - at, torn_tail ? "cut short at the end of the segment" : unusable, torn_tail});
    at = next;
  }
}

// Under mutex_ (in the constructor), after the scan: what each job's surviving entries make of it.
void FileJobStore::settle_damaged_jobs() {
  for (auto it = jobs_held_.begin(); it != jobs_held_.end();) {
    const std::string& id = it->first;
    Held& held = it->second;
    const bool has_input = held.input.entry_size != 0;
    // create() appends the input and the first record together: an input that ends where the torn tail
    // begins lost its record to a crash before the job was acknowledged.
    const auto tail = torn_tails_.find(held.input.segment);
    const bool torn_create = has_input && tail != torn_tails_.end() && held.input.offset + held.input.size == tail->second;
    if (held.record.entry_size == 0 && (!has_input || torn_create)) {
      forget(held.input);
      for (const auto& [kind, at] : held.results) forget(at);
      it = jobs_held_.erase(it);
      continue;
    }
    JobRecord record;
    nlohmann::json stored = nlohmann::json::object();
    if (held.record.entry_size == 0) {  // every record of it damaged: it starts again from its input
      record.id = id;
      record.created_at_ms = created_at_of_id(id).value_or(0);
    } else {
      stored = nlohmann::json::parse(held.record_json);
      record = record_from(stored);
    }
    bool result_lost = false;
    if (record.state == JobState::succeeded && stored.contains("results")) {
      for (const auto& kind : stored["results"]) result_lost = result_lost || !held.results.count(kind.get<std::string>());
    }
    const bool needs_input = record.state == JobState::queued || record.state == JobState::running || result_lost;
    if (result_lost && has_input) {
      record.state = JobState::queued;  // deterministic: run again for the result
      record.stage = "requeued";
      record.progress = 0.0;
      record.finished_at_ms = 0;
    } else if (needs_input && !has_input) {
      record.state = JobState::failed;
      record.stage = "failed";
      record.error = JobError{ErrorCode::internal_error, "the job's input was damaged in the job store and cannot be run"};
    }
    held.record_json = record_json(record).dump();
    ++it;
  }
}

// Under mutex_ (or in the constructor).
void FileJobStore::open_new_segment(std::uint64_t number) {
  const auto path = segment_path(number);
  const int writer = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND, 0644);
  if (writer < 0) fail_to_write("cannot create", path);
  writer_ = shared_descriptor(writer);
  sync_folder(jobs_);  // the segment's name must outlive a crash as its entries will
  const int reader = ::open(path.c_str(), O_RDONLY);
  if (reader < 0) fail("cannot open", path);
  segments_[number] = Segment{shared_descriptor(reader), 0, 0};
  current_ = number;
}

// Under mutex_.
void FileJobStore::index(const std::string& kind, const std::string& id, const std::string& payload, const Location& at) {
  const auto remember = [this, &at](Location& slot) {
    forget(slot);
    slot = at;
    segments_[at.segment].live += at.entry_size;
    live_bytes_ += at.entry_size;
  };
  if (kind == "removed") {
    const auto held = jobs_held_.find(id);
    if (held == jobs_held_.end()) return;
    forget(held->second.record);
    forget(held->second.input);
    for (const auto& [result_kind, location] : held->second.results) forget(location);
    jobs_held_.erase(held);
  } else if (kind == "record") {
    Held& held = jobs_held_[id];
    remember(held.record);
    held.record_json = payload;
  } else if (kind == "input") {
    remember(jobs_held_[id].input);
  } else if (kind.rfind("result:", 0) == 0) {
    remember(jobs_held_[id].results[kind.substr(7)]);
  }
}

// Under mutex_.
void FileJobStore::forget(const Location& at) {
  if (at.entry_size == 0) return;
  const auto segment = segments_.find(at.segment);
  if (segment != segments_.end()) segment->second.live -= at.entry_size;
  live_bytes_ -= at.entry_size;
}

std::uint64_t FileJobStore::append(const std::vector<Entry>& entries) {
  const std::lock_guard lock(mutex_);
  write_entries(entries);
  const std::uint64_t sequence = ++appended_;
  reclaim();
  return sequence;
}

// Under mutex_.
void FileJobStore::write_entries(const std::vector<Entry>& entries) {
  std::string bytes;
  std::vector<std::pair<std::size_t, std::size_t>> spans;  // (entry start, payload start) in bytes
  for (const Entry& entry : entries) {
    const std::size_t start = bytes.size();
    bytes += header(entry.kind, entry.id, entry.payload);
    spans.emplace_back(start, bytes.size());
    bytes += entry.payload;
  }
  if (segments_.at(current_).size > 0 && segments_.at(current_).size + bytes.size() > segment_bytes_) {
    // Roll over. What went into the old segment is made durable first: later flushes see only the new one.
    if (::fdatasync(*writer_) != 0) fail_to_write("cannot flush", segment_path(current_));
    synced_.store(std::max(synced_.load(), appended_));
    open_new_segment(current_ + 1);
  }
  Segment& segment = segments_.at(current_);
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(*writer_, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      // A half-written entry would end the segment's scan at the next start and hide every entry after it.
      if (::ftruncate(*writer_, static_cast<off_t>(segment.size)) != 0) open_new_segment(current_ + 1);
      errno = error;
      fail_to_write("cannot append to", segment_path(current_));
    }
    written += static_cast<std::size_t>(n);
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto [entry_start, payload_start] = spans[i];
    const std::uint64_t payload_size = entries[i].payload.size();
    index(entries[i].kind, entries[i].id, entries[i].payload,
          Location{current_, segment.size + payload_start, payload_size, payload_start + payload_size - entry_start});
  }
  segment.size += bytes.size();
  total_bytes_ += bytes.size();
}

void FileJobStore::make_durable(std::uint64_t sequence) {
  if (synced_.load() >= sequence) return;
  // Group commit: whoever holds sync_mutex_ flushes every append made so far, so the threads queued
  // behind it mostly find their append flushed already.
  const std::lock_guard sync_lock(sync_mutex_);
  if (synced_.load() >= sequence) return;
  std::uint64_t covered = 0;
  std::shared_ptr<const int> writer;
  std::uint64_t number = 0;
  {
    const std::lock_guard lock(mutex_);
    covered = appended_;
    writer = writer_;
    number = current_;
  }
  if (::fdatasync(*writer) != 0) fail_to_write("cannot flush", segment_path(number));
  std::uint64_t previous = synced_.load();
  while (previous < covered && !synced_.compare_exchange_weak(previous, covered)) {
  }
}

// Under mutex_.
void FileJobStore::reclaim() {
  while (segments_.begin()->first != current_) {
    const auto oldest = segments_.begin();
    if (oldest->second.live > 0) {
      if (total_bytes_ <= 2 * live_bytes_ + segment_bytes_) return;
      // Mostly dead: its live entries go forward, made durable before the segment is deleted.
      std::vector<Entry> moved;
      for (const auto& [id, held] : jobs_held_) {
        if (held.input.segment == oldest->first) moved.push_back({"input", id, read(locate(held.input))});
        for (const auto& [kind, at] : held.results) {
          if (at.segment == oldest->first) moved.push_back({"result:" + kind, id, read(locate(at))});
        }
        if (held.record.segment == oldest->first) moved.push_back({"record", id, held.record_json});
      }
      write_entries(moved);
      if (::fdatasync(*writer_) != 0) fail_to_write("cannot flush", segment_path(current_));
      synced_.store(std::max(synced_.load(), appended_));
    }
    std::filesystem::remove(segment_path(oldest->first));
    total_bytes_ -= oldest->second.size;
    segments_.erase(oldest);
  }
}

// Under mutex_: the descriptor travels with the place, so that reading can be done outside the lock
// (the descriptor stays open even if the segment is deleted meanwhile).
FileJobStore::Place FileJobStore::locate(const Location& at) const { return {segments_.at(at.segment).reader, at}; }

std::string FileJobStore::read(const Place& place) const {
  std::string bytes(place.at.size, '\0');
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::pread(*place.reader, bytes.data() + done, bytes.size() - done, static_cast<off_t>(place.at.offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("cannot read", segment_path(place.at.segment));
    done += static_cast<std::size_t>(n);
  }
  return bytes;
}

void FileJobStore::create(const JobRecord& record, const JobInput& input) {
  const std::string meta = nlohmann::json{{"content_type", input.content_type}, {"query", input.query}}.dump();
  make_durable(append({{"input", record.id, meta + "\n" + input.body}, {"record", record.id, record_json(record).dump()}}));
}

void FileJobStore::update(const JobRecord& record, bool durable) {
  const std::uint64_t sequence = append({{"record", record.id, record_json(record).dump()}});
  if (durable) make_durable(sequence);
}

void FileJobStore::finish(const JobRecord& record, const ResultFiles& files, bool durable) {
  std::vector<Entry> entries;
  nlohmann::json stored = record_json(record);
  stored["results"] = nlohmann::json::array();
  for (const auto& [kind, bytes] : files) {
    entries.push_back({"result:" + kind, record.id, bytes});
    stored["results"].push_back(kind);  // so that a start can tell a result lost to damage
  }
  entries.push_back({"record", record.id, stored.dump()});
  const std::uint64_t sequence = append(entries);
  if (durable) make_durable(sequence);
}

void FileJobStore::keep_result(const std::string& id, const std::string& kind, const std::string& bytes) {
  const std::lock_guard lock(mutex_);
  if (!jobs_held_.count(id)) return;  // removed while the file was made: indexing it would bring the job back
  write_entries({{"result:" + kind, id, bytes}});
  ++appended_;
  reclaim();
}

void FileJobStore::sync() {
  std::uint64_t last = 0;
  {
    const std::lock_guard lock(mutex_);
    last = appended_;
  }
  make_durable(last);
}

std::optional<std::string> FileJobStore::result(const std::string& id, const std::string& kind) const {
  std::optional<Place> place;
  {
    const std::lock_guard lock(mutex_);
    const auto held = jobs_held_.find(id);
    if (held == jobs_held_.end()) return std::nullopt;
    const auto at = held->second.results.find(kind);
    if (at == held->second.results.end()) return std::nullopt;
    place = locate(at->second);
  }
  return read(*place);
}

JobInput FileJobStore::input(const std::string& id) const {
  std::optional<Place> place;
  {
    const std::lock_guard lock(mutex_);
    const auto held = jobs_held_.find(id);
    if (held == jobs_held_.end() || held->second.input.entry_size == 0) throw std::runtime_error("the input of job " + id + " is not in " + jobs_.string());
    place = locate(held->second.input);
  }
  const std::string bytes = read(*place);
  const std::size_t line_end = bytes.find('\n');
  if (line_end == std::string::npos) throw std::runtime_error("the input of job " + id + " is damaged in " + jobs_.string());
  const nlohmann::json meta = nlohmann::json::parse(bytes.substr(0, line_end));
  return {meta.at("content_type").get<std::string>(), meta.at("query").get<std::map<std::string, std::string>>(), bytes.substr(line_end + 1)};
}

std::vector<JobRecord> FileJobStore::load_all() {
  const std::lock_guard lock(mutex_);
  std::vector<JobRecord> records;
  for (const auto& [id, held] : jobs_held_) records.push_back(record_from(nlohmann::json::parse(held.record_json)));
  return records;
}

void FileJobStore::remove(const std::string& id) {
  // Not durable: a removal lost in a crash only brings back an expired job, which expires again.
  append({{"removed", id, ""}});
}

void FileJobStore::check_writable() {
  // A removal of no job, which the scan reads as an entry and the index ignores, with a job's worth of
  // bytes: on a full disk a few bytes still fit in a file's last page, a job's input and result do not.
  make_durable(append({{"removed", "-", std::string(256 * 1024, '\0')}}));
}

std::vector<StoreDamage> FileJobStore::damage() const {
  const std::lock_guard lock(mutex_);
  return damage_;
}

std::size_t FileJobStore::segment_count() const {
  const std::lock_guard lock(mutex_);
  return segments_.size();
}

}  // namespace flatcut::jobs
