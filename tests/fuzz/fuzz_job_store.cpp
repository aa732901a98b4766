// libFuzzer entry point for the job store's start-up scan: the input is one segment file, as a crash,
// a bad disk or a flipped bit may leave it. The store must open, list its jobs, give the input of each
// job still to run and the results there are, and never crash or throw on what it read.
//
// Byte 0: when odd, every entry header that parses gets the right CRC for its payload before the scan,
// so that the fuzzer reaches the entries' contents (records, inputs) and not only the checksum test.
#include <unistd.h>

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <zlib.h>

#include "server/jobs/file_job_store.h"

namespace {

// "KIND ID BYTES CRC\n" headers get the CRC-32 of the BYTES after them, where those bytes exist.
std::string with_checksums_fixed(std::string segment) {
  std::size_t at = 0;
  while (at < segment.size()) {
    const std::size_t line_end = segment.find('\n', at);
    if (line_end == std::string::npos) break;
    const std::string_view line(segment.data() + at, line_end - at);
    const std::size_t last_space = line.rfind(' ');
    const std::size_t size_space = last_space == std::string_view::npos || last_space == 0 ? std::string_view::npos : line.rfind(' ', last_space - 1);
    std::uint64_t size = 0;
    if (size_space == std::string_view::npos ||
        std::from_chars(line.data() + size_space + 1, line.data() + last_space, size).ec != std::errc{} ||
        line.size() - last_space - 1 != 8 || size > segment.size() - line_end - 1) {
      at = line_end + 1;
      continue;
    }
    char crc[9];
    const auto* payload = reinterpret_cast<const Bytef*>(segment.data() + line_end + 1);
    std::snprintf(crc, sizeof crc, "%08lx", ::crc32(0L, payload, static_cast<uInt>(size)));
    segment.replace(at + last_space + 1, 8, crc, 8);
    at = line_end + 1 + size;
  }
  return segment;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // On tmpfs where there is one: the store's fsyncs are then free, and the fuzzer ten times faster.
  static const std::filesystem::path folder =
      (std::filesystem::is_directory("/dev/shm") ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path()) /
      ("flatcut-fuzz-store-" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder / "jobs");
  std::string segment(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] & 1) segment = with_checksums_fixed(std::move(segment));
  std::ofstream(folder / "jobs" / "000000000001.log", std::ios::binary) << segment;
  flatcut::jobs::FileJobStore store(folder);
  for (const flatcut::jobs::JobRecord& record : store.load_all()) {
    // As the service does: a job to run has its input (the store fails the ones that lost it).
    if (!flatcut::jobs::is_final(record.state)) store.input(record.id);
    for (const char* kind : {"json", "svg", "obj", "dxf", "protobuf"}) store.result(record.id, kind);
  }
  return 0;
}
