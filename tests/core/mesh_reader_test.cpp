#include "core/io/mesh_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "expect_error.h"

namespace flatcut {
namespace {

TEST(MeshReader, ParsesFormatNamesAndExtensions) {
  EXPECT_EQ(parse_format("PLY"), MeshFormat::ply);
  EXPECT_EQ(parse_format("gltf"), std::nullopt);
  EXPECT_EQ(format_from_extension("a/b/cow.OBJ"), MeshFormat::obj);
  EXPECT_EQ(format_from_extension("noextension"), std::nullopt);
}

TEST(MeshReader, SniffsTheFormatFromTheBytes) {
  EXPECT_EQ(sniff_format("ply\nformat ascii 1.0\n"), MeshFormat::ply);
  EXPECT_EQ(sniff_format("\xEF\xBB\xBF" "COFF\n"), MeshFormat::off);
  EXPECT_EQ(sniff_format("solid x\n"), MeshFormat::stl);
  std::string binary_stl(84, '\0');
  EXPECT_EQ(sniff_format(binary_stl), MeshFormat::stl);
  EXPECT_EQ(sniff_format("v 0 0 0\n"), MeshFormat::obj);
}

TEST(MeshReader, RefusesAFileOverTheByteCapBeforeReadingIt) {
  const auto path = std::filesystem::temp_directory_path() / "flatcut_mesh_reader_test.obj";
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  ReadLimits limits;
  limits.max_bytes = 10;
  testing::expect_error([&] { read_mesh_file(path, std::nullopt, limits); }, "file-too-large",
                        "over the limit of 10");
  EXPECT_EQ(read_mesh_file(path).polygon_count(), 1u);
  std::filesystem::remove(path);
  testing::expect_error([&] { read_mesh_file(path); }, "io-error", "cannot read");
}

}  // namespace
}  // namespace flatcut
