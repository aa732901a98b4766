// The file job store: what is written comes back after a restart, what a crash cut short is dropped
// without hiding what came before it, a damaged entry costs that entry only, removed jobs stay removed,
// and the segments do not grow with jobs that came and went.
#include "server/jobs/file_job_store.h"

#include <gtest/gtest.h>

#include <zlib.h>

#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <thread>

#include "temporary_folder.h"

namespace flatcut::jobs {
namespace {

using testing::TemporaryFolder;

JobRecord queued(const std::string& id) {
  JobRecord record;
  record.id = id;
  record.created_at_ms = 1700000000000;
  record.idempotency_key = "key-" + id;
  record.body_digest = "digest-" + id;
  return record;
}

JobInput input_of(const std::string& id, std::size_t padding = 0) {
  // Bytes a text format would trip on: newlines, a NUL, a header-like line.
  return {"model/obj", {{"strategy", "auto"}, {"id", id}}, std::string("v 0 0 0\n\0record x 1 0\n", 22) + id + std::string(padding, 'p')};
}

JobRecord succeeded(JobRecord record) {
  record.state = JobState::succeeded;
  record.stage = "succeeded";
  record.progress = 1.0;
  record.started_at_ms = record.created_at_ms + 5;
  record.finished_at_ms = record.created_at_ms + 10;
  record.attempts = 1;
  return record;
}

std::map<std::string, JobRecord> by_id(std::vector<JobRecord> records) {
  std::map<std::string, JobRecord> out;
  for (JobRecord& record : records) out[record.id] = std::move(record);
  return out;
}

std::filesystem::path only_segment(const std::filesystem::path& data) {
  std::vector<std::filesystem::path> segments;
  for (const auto& file : std::filesystem::directory_iterator(data / "jobs")) segments.push_back(file.path());
  std::sort(segments.begin(), segments.end());
  return segments.back();
}

TEST(FileJobStore, KeepsRecordsInputsAndResultsAcrossARestart) {
  const TemporaryFolder data("store-restart");
  const ResultFiles files = {{"json", "{\"format\":\"flatcut.result/1\"}"}, {"svg", "<svg/>\n"}, {"pb", std::string("\x0a\x00\x01", 3)}};
  {
    FileJobStore store(data);
    store.create(queued("a"), input_of("a"));
    store.create(queued("b"), input_of("b"));
    JobRecord running = queued("a");
    running.state = JobState::running;
    store.update(running, false);
    JobRecord failed = queued("b");
    failed.state = JobState::failed;
    failed.error = JobError{ErrorCode::invalid_mesh, "face 3: index 9 is out of range"};
    store.update(failed);
    store.finish(succeeded(queued("a")), files);
    EXPECT_EQ(store.result("a", "svg"), "<svg/>\n");
    EXPECT_EQ(store.result("a", "dxf"), std::nullopt);
    EXPECT_EQ(store.result("b", "json"), std::nullopt);
  }
  FileJobStore store(data);
  const auto records = by_id(store.load_all());
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records.at("a").state, JobState::succeeded);
  EXPECT_EQ(records.at("a").attempts, 1);
  EXPECT_EQ(records.at("a").idempotency_key, "key-a");
  EXPECT_EQ(records.at("b").state, JobState::failed);
  EXPECT_EQ(records.at("b").error->detail, "face 3: index 9 is out of range");
  for (const auto& [kind, bytes] : files) EXPECT_EQ(store.result("a", kind), bytes) << kind;
  const JobInput input = store.input("b");
  EXPECT_EQ(input.body, input_of("b").body);
  EXPECT_EQ(input.content_type, "model/obj");
  EXPECT_EQ(input.query, input_of("b").query);
}

// A file made after the job finished (a pattern file rendered when first asked for) comes back after
// a restart; it is not one the job needs, so losing it runs nothing again; and a job removed while
// its file was made keeps nothing and stays removed.
TEST(FileJobStore, KeepsAFileMadeAfterTheJobFinished) {
  const TemporaryFolder data("store-kept");
  {
    FileJobStore store(data);
    for (const char* id : {"a", "b"}) {
      store.create(queued(id), input_of(id));
      store.finish(succeeded(queued(id)), {{"json", "{}"}});
    }
    store.keep_result("a", "svg", "<svg/>\n");
    EXPECT_EQ(store.result("a", "svg"), "<svg/>\n");
    store.remove("b");
    store.keep_result("b", "svg", "<svg/>\n");
    EXPECT_EQ(store.result("b", "svg"), std::nullopt);
    store.sync();
  }
  const std::filesystem::path segment = only_segment(data);
  {
    FileJobStore store(data);
    const auto records = by_id(store.load_all());
    ASSERT_EQ(records.size(), 1u);
    EXPECT_EQ(store.result("a", "svg"), "<svg/>\n");
    EXPECT_EQ(records.at("a").attempts, 1);
  }
  {
    // The kept SVG damaged: skipped, and the job stays as it was.
    std::string bytes;
    {
      std::ifstream in(segment, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::size_t kept = bytes.find("result:svg a ");
    ASSERT_NE(kept, std::string::npos);
    bytes[bytes.find('\n', kept) + 2] ^= 0x01;
    std::ofstream(segment, std::ios::binary | std::ios::trunc) << bytes;
  }
  FileJobStore store(data);
  EXPECT_EQ(store.damage().size(), 1u);
  const auto records = by_id(store.load_all());
  EXPECT_EQ(records.at("a").state, JobState::succeeded);
  EXPECT_EQ(store.result("a", "svg"), std::nullopt);
  EXPECT_EQ(store.result("a", "json"), "{}");
}

TEST(FileJobStore, AnEntryCutShortByACrashIsDroppedAndWhatCameBeforeIsKept) {
  const TemporaryFolder data("store-torn");
  {
    FileJobStore store(data);
    store.create(queued("a"), input_of("a"));
  }
  {
    // A crash in the middle of appending the next job: its header and half of its input.
    std::ofstream segment(only_segment(data), std::ios::binary | std::ios::app);
    segment << "input b 500 0badf00d\nv 0 0";
  }
  {
    FileJobStore store(data);
    EXPECT_EQ(by_id(store.load_all()).count("a"), 1u);
    EXPECT_EQ(store.load_all().size(), 1u);
    store.create(queued("c"), input_of("c"));  // goes to a new segment, not after the torn tail
  }
  FileJobStore store(data);
  const auto records = by_id(store.load_all());
  EXPECT_EQ(records.size(), 2u);
  EXPECT_EQ(records.count("c"), 1u);
  // The torn tail is reported as such, not as damage.
  const std::vector<StoreDamage> damage = store.damage();
  ASSERT_EQ(damage.size(), 1u);
  EXPECT_TRUE(damage[0].torn_tail);
  EXPECT_EQ(store.input("c").body, input_of("c").body);
}

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The offsets of every entry header in a segment, with its kind and job, as the store wrote them.
struct EntryAt {
  std::size_t offset;
  std::string kind, id;
  std::size_t payload_at, size;
};
std::vector<EntryAt> entries_of(const std::string& bytes) {
  std::vector<EntryAt> entries;
  std::size_t at = 0;
  while (at < bytes.size()) {
    const std::size_t line_end = bytes.find('\n', at);
    std::istringstream header(bytes.substr(at, line_end - at));
    EntryAt entry{at, {}, {}, line_end + 1, 0};
    std::string crc;
    header >> entry.kind >> entry.id >> entry.size >> crc;
    entries.push_back(entry);
    at = line_end + 1 + entry.size;
  }
  return entries;
}

// Twenty finished jobs; then, one store at a time, one byte flipped in one entry (each entry of the
// segment in turn, in its payload or in its header): every job is still there, as its surviving entries
// have it, and the damage is reported once.
TEST(FileJobStore, AFlippedByteCostsThatEntryOnly) {
  const TemporaryFolder data("store-flipped");
  const ResultFiles files = {{"json", "{\"format\":\"flatcut.result/1\"}"}, {"svg", "<svg/>\n"}};
  constexpr int job_count = 20;
  {
    FileJobStore store(data);
    for (int j = 0; j < job_count; ++j) {
      const std::string id = "job" + std::to_string(j);
      store.create(queued(id), input_of(id));
      store.finish(succeeded(queued(id)), files);
    }
  }
  const std::filesystem::path segment = only_segment(data);
  const std::string pristine = read_bytes(segment);
  const std::vector<EntryAt> entries = entries_of(pristine);
  ASSERT_EQ(entries.size(), static_cast<std::size_t>(job_count * 5));  // input, record, 2 results, record
  for (std::size_t e = 0; e + 1 < entries.size(); ++e) {  // the newest segment's last entry reads as a torn tail
    for (const bool in_header : {false, true}) {
      const EntryAt& hit = entries[e];
      const TemporaryFolder copy("store-flipped-copy");
      std::filesystem::create_directories(std::filesystem::path(copy) / "jobs");
      std::string bytes = pristine;
      bytes[in_header ? hit.offset + 2 : hit.payload_at + hit.size / 2] ^= 0x10;
      std::ofstream(std::filesystem::path(copy) / "jobs" / segment.filename(), std::ios::binary) << bytes;
      FileJobStore store(copy);
      const auto records = by_id(store.load_all());
      const std::string where = hit.kind + " of " + hit.id + (in_header ? " (header)" : " (payload)");
      ASSERT_EQ(records.size(), static_cast<std::size_t>(job_count)) << where;
      const std::vector<StoreDamage> damage = store.damage();
      ASSERT_EQ(damage.size(), 1u) << where;
      EXPECT_EQ(damage[0].offset, hit.offset) << where;
      EXPECT_FALSE(damage[0].torn_tail) << where;
      for (const auto& [id, record] : records) {
        // Only a lost result sends a job back to run; a lost record leaves the other one standing.
        const bool result_lost = id == hit.id && hit.kind.rfind("result:", 0) == 0;
        const bool final_record_lost = id == hit.id && hit.kind == "record" && e % 5 == 4;
        const JobState expected = result_lost || final_record_lost ? JobState::queued : JobState::succeeded;
        EXPECT_EQ(record.state, expected) << where << ": " << id;
        if (expected == JobState::succeeded) {
          EXPECT_EQ(store.result(id, "svg"), "<svg/>\n") << where << ": " << id;
        }
        if (id != hit.id || hit.kind != "input") {
          EXPECT_EQ(store.input(id).body, input_of(id).body) << where << ": " << id;
        }
      }
    }
  }
}

TEST(FileJobStore, AJobWhoseInputIsDamagedBeforeItRanFailsSayingSo) {
  const TemporaryFolder data("store-damaged-input");
  {
    FileJobStore store(data);
    store.create(queued("a"), input_of("a"));
    store.create(queued("b"), input_of("b"));
    store.create(queued("c"), input_of("c"));
    store.create(queued("d"), input_of("d"));  // so that c's record is not the segment's tail
  }
  const auto path = only_segment(data);
  std::string bytes = read_bytes(path);
  const std::vector<EntryAt> entries = entries_of(bytes);
  bytes[entries[2].payload_at + 3] ^= 1;  // b's input
  bytes[entries[5].payload_at + 3] ^= 1;  // c's only record
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  FileJobStore store(data);
  const auto records = by_id(store.load_all());
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(records.at("a").state, JobState::queued);
  EXPECT_EQ(records.at("d").state, JobState::queued);
  EXPECT_EQ(records.at("b").state, JobState::failed);
  EXPECT_NE(records.at("b").error->detail.find("input was damaged"), std::string::npos);
  EXPECT_EQ(records.at("c").state, JobState::queued);  // its record rebuilt: its input is whole
  EXPECT_EQ(store.input("c").body, input_of("c").body);
  EXPECT_EQ(store.damage().size(), 2u);
}

TEST(FileJobStore, AnEntryWhoseChecksumHoldsButDoesNotReadIsSkipped) {
  const TemporaryFolder data("store-unreadable");
  {
    FileJobStore store(data);
    store.create(queued("a"), input_of("a"));
  }
  {
    // Another program's entry, well framed: a record that is not JSON, an input without metadata.
    std::ofstream segment(only_segment(data), std::ios::binary | std::ios::app);
    segment << "record a 5 " << std::hex << ::crc32(0L, reinterpret_cast<const Bytef*>("{oops"), 5) << "\n{oops";
    segment << "input z 4 " << std::hex << ::crc32(0L, reinterpret_cast<const Bytef*>("body"), 4) << "\nbody";
  }
  FileJobStore store(data);
  const auto records = by_id(store.load_all());
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records.at("a").state, JobState::queued);
  ASSERT_EQ(store.damage().size(), 2u);
  EXPECT_NE(store.damage()[0].reason.find("does not read"), std::string::npos) << store.damage()[0].reason;
}

TEST(FileJobStore, RemovedJobsStayRemovedAndSegmentsAreReclaimed) {
  const TemporaryFolder data("store-reclaim");
  constexpr std::uint64_t segment_bytes = 8192;
  const ResultFiles files = {{"json", std::string(1500, 'j')}, {"svg", std::string(700, 's')}};
  // 400 jobs of about 3 KB each, every one removed two jobs later except one in 50 (long-lived jobs
  // spread over the whole run, which must not pin the segments between them) and the last two.
  const auto long_lived = [](int i) { return i % 50 == 7; };
  std::set<std::string> expected;
  {
    FileJobStore store(data, segment_bytes);
    for (int i = 0; i < 400; ++i) {
      const std::string id = "job" + std::to_string(i);
      store.create(queued(id), input_of(id, 600));
      store.finish(succeeded(queued(id)), files);
      if (i >= 2 && !long_lived(i - 2)) store.remove("job" + std::to_string(i - 2));
      if (long_lived(i) || i >= 398) expected.insert(id);
    }
    // About 1.3 MB went through: 160 segments if nothing were reclaimed. What is left is bounded by
    // twice the live bytes (12 jobs, about 40 KB) plus a segment.
    EXPECT_LE(store.segment_count(), 13u);
  }
  FileJobStore store(data, segment_bytes);
  std::set<std::string> ids;
  for (const JobRecord& record : store.load_all()) ids.insert(record.id);
  EXPECT_EQ(ids, expected);
  for (const std::string& id : ids) {
    EXPECT_EQ(store.result(id, "json"), files.at("json")) << id;
    EXPECT_EQ(store.input(id).body, input_of(id, 600).body) << id;
  }
  std::uintmax_t on_disk = 0;
  for (const auto& file : std::filesystem::directory_iterator(std::filesystem::path(data) / "jobs")) on_disk += file.file_size();
  EXPECT_LT(on_disk, 2 * ids.size() * 3500 + 2 * segment_bytes);
}

TEST(FileJobStore, ConcurrentWritersLoseNothing) {
  const TemporaryFolder data("store-concurrent");
  {
    FileJobStore store(data, 64 * 1024);
    std::vector<std::thread> writers;
    for (int t = 0; t < 8; ++t) {
      writers.emplace_back([&store, t] {
        for (int i = 0; i < 50; ++i) {
          const std::string id = "t" + std::to_string(t) + "-" + std::to_string(i);
          store.create(queued(id), input_of(id, 300));
          store.finish(succeeded(queued(id)), {{"json", id}});
        }
      });
    }
    for (std::thread& writer : writers) writer.join();
  }
  FileJobStore store(data, 64 * 1024);
  const auto records = by_id(store.load_all());
  ASSERT_EQ(records.size(), 400u);
  for (const auto& [id, record] : records) {
    EXPECT_EQ(record.state, JobState::succeeded) << id;
    EXPECT_EQ(store.result(id, "json"), id);
  }
}

}  // namespace
}  // namespace flatcut::jobs
