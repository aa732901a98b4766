// The file job store: what is written comes back after a restart, what a crash cut short is dropped
// without hiding what came before it, removed jobs stay removed, and the segments do not grow with
// jobs that came and went.
#include "server/jobs/file_job_store.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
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
  EXPECT_EQ(store.input("c").body, input_of("c").body);
}

TEST(FileJobStore, ADamagedEntryEndsItsSegmentsScan) {
  const TemporaryFolder data("store-damaged");
  {
    FileJobStore store(data);
    store.create(queued("a"), input_of("a"));
    store.create(queued("b"), input_of("b"));
  }
  // One byte of b's input changed: its checksum no longer matches.
  const auto path = only_segment(data);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t b_input = bytes.find("input b ");
  ASSERT_NE(b_input, std::string::npos);
  bytes[bytes.find('\n', b_input) + 3] ^= 1;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  FileJobStore store(data);
  const auto records = by_id(store.load_all());
  EXPECT_EQ(records.size(), 1u);
  EXPECT_EQ(records.count("a"), 1u);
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
