#include "core/platform/huge_pages.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace flatcut {
namespace {

// The VmFlags line of the mapping of this process that holds `address` (from /proc/self/smaps), or
// "" if none does.
std::string flags_of_mapping_holding(const void* address) {
  std::ifstream smaps("/proc/self/smaps");
  const auto at = reinterpret_cast<std::uintptr_t>(address);
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    std::uintptr_t start = 0, end = 0;
    char dash = 0;
    std::istringstream range(line);
    if (range >> std::hex >> start >> dash >> end && dash == '-') {
      inside = start <= at && at < end;
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      return line;
    }
  }
  return "";
}

bool advised_for_huge_pages(const void* address) {
  std::istringstream flags(flags_of_mapping_holding(address));
  for (std::string flag; flags >> flag;) {
    if (flag == "hg") return true;
  }
  return false;
}

TEST(HugePages, AVectorOfSeveralHugePagesIsAdvisedAcrossThem) {
  if (!std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled")) GTEST_SKIP() << "a kernel without transparent huge pages";
  HugePageVector<double> values(std::size_t{8} << 20);  // 64 MiB
  // The middle of the block lies inside a whole 2 MiB page of it, which the advice covers.
  EXPECT_TRUE(advised_for_huge_pages(values.data() + values.size() / 2));
  for (std::size_t i = 0; i < values.size(); i += 512) values[i] = static_cast<double>(i);
  EXPECT_EQ(values[values.size() / 2], static_cast<double>(values.size() / 2));
}

TEST(HugePages, AdviceOnASmallBlockChangesNothing) {
  // Smaller than one huge page: no whole 2 MiB page inside, so the heap's mapping keeps its flags.
  std::vector<char> block(4096);
  const bool before = advised_for_huge_pages(block.data());
  advise_huge_pages(block.data(), block.size());
  EXPECT_EQ(advised_for_huge_pages(block.data()), before);
}

}  // namespace
}  // namespace flatcut
