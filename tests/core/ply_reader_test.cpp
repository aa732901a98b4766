#include "core/io/ply_reader.h"

#include <gtest/gtest.h>

#include <cstring>

#include "binary_builder.h"
#include "expect_error.h"

namespace flatcut {
namespace {

using testing::BinaryBuilder;
using testing::expect_error;

const std::string ascii_header =
    "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nproperty uchar red\nelement face 2\nproperty list uchar int vertex_indices\n"
    "property list uchar float texcoord\nend_header\n";

TEST(PlyReader, ReadsAsciiWithExtraPropertiesAndLinesCountedFromTheTop) {
  const PolygonSoup soup = read_ply(ascii_header +
                                    "0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n3 0 1 2 0\n4 0 1 3 2 2 0.5 0.5\n");
  EXPECT_EQ(soup.vertex_count(), 4u);
  ASSERT_EQ(soup.polygon_count(), 2u);
  EXPECT_EQ(soup.polygon(1).size(), 4u);
  EXPECT_EQ(soup.vertex_lines[0], 13u);
  EXPECT_EQ(soup.polygon_lines[1], 18u);
}

TEST(PlyReader, NamesTheBodyLineOfAMalformedRecord) {
  expect_error([] { read_ply(ascii_header + "0 0 0 1\n1 0 0 2\n0 x 0 3\n0 0 1 4\n3 0 1 2 0\n3 0 1 3 0\n"); },
               "parse-error", "line 15: expected a property value, found 'x'");
  expect_error([] { read_ply(ascii_header + "0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n2 0 1 0    \n3 0 1 3 0\n"); },
               "parse-error", "line 17: face with 2 vertices");
  expect_error([] { read_ply(ascii_header + "0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n3 0 1 2 0\n3 0 1 3 0\n9 9\n"); },
               "parse-error", "line 19: unexpected content");
}

std::string binary_mesh(std::endian order, bool truncate = false) {
  const std::string name = order == std::endian::little ? "binary_little_endian" : "binary_big_endian";
  BinaryBuilder ply(order, "ply\nformat " + name +
                               " 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                               "property short flags\nelement face 1\nproperty list uchar uint vertex_indices\n"
                               "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n");
  const double positions[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  for (const auto& p : positions) ply.put(p[0]).put(p[1]).put(p[2]).put<std::int16_t>(7);
  ply.put<std::uint8_t>(3).put<std::uint32_t>(0).put<std::uint32_t>(1).put<std::uint32_t>(2);
  if (!truncate) ply.put<std::int32_t>(0).put<std::int32_t>(1);
  return ply.bytes();
}

TEST(PlyReader, ReadsBinaryInBothByteOrdersAndSkipsOtherElements) {
  for (std::endian order : {std::endian::little, std::endian::big}) {
    const PolygonSoup soup = read_ply(binary_mesh(order));
    ASSERT_EQ(soup.vertex_count(), 3u);
    EXPECT_EQ(soup.positions[1], (Vec3{1, 0, 0}));
    EXPECT_EQ(std::vector<std::int64_t>(soup.polygon(0).begin(), soup.polygon(0).end()),
              (std::vector<std::int64_t>{0, 1, 2}));
  }
}

TEST(PlyReader, RefusesTruncatedBinaryAgainstTheDeclaredCounts) {
  expect_error([] { read_ply(binary_mesh(std::endian::little, true)); }, "truncated-file",
               "declares 1 edge records of at least 8 bytes each, but only 0 bytes remain");
}

TEST(PlyReader, ReadsTriangleStripsWithRestartsAndAlternatingOrientation) {
  BinaryBuilder ply(std::endian::little,
                    "ply\nformat binary_little_endian 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
                    "property float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n");
  for (int v = 0; v < 5; ++v) ply.put(static_cast<float>(v % 2)).put(static_cast<float>(v / 2)).put(0.0f);
  // Strip 0 1 2 3, restart, strip 2 3 4: triangles (0 1 2), (2 1 3), (2 3 4).
  ply.put<std::int32_t>(8);
  for (int item : {0, 1, 2, 3, -1, 2, 3, 4}) ply.put<std::int32_t>(item);
  const std::string bytes = ply.bytes();
  const PolygonSoup soup = read_ply(bytes);
  ASSERT_EQ(soup.polygon_count(), 3u);
  EXPECT_EQ(std::vector<std::int64_t>(soup.polygon(1).begin(), soup.polygon(1).end()),
            (std::vector<std::int64_t>{2, 1, 3}));
  EXPECT_EQ(std::vector<std::int64_t>(soup.polygon(2).begin(), soup.polygon(2).end()),
            (std::vector<std::int64_t>{2, 3, 4}));
}

TEST(PlyReader, RefusesBadHeaders) {
  expect_error([] { read_ply("plx\n"); }, "parse-error", "not a PLY file");
  expect_error([] { read_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"); }, "truncated-file",
               "no end_header");
  expect_error([] { read_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n"); },
               "parse-error", "no scalar property 'y'");
  expect_error([] { read_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n"); },
               "parse-error", "line 4: unknown property type 'quad'");
  expect_error([] { read_ply("ply\nformat ebcdic 1.0\nend_header\n"); }, "parse-error", "unknown PLY format");
  expect_error([] { read_ply("ply\nelement vertex 0\nend_header\n"); }, "parse-error", "no format line");
  expect_error([] { read_ply("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar float vertex_indices\nend_header\n"); },
               "parse-error", "integer types");
}

TEST(PlyReader, RefusesAMeshBombBeforeAllocating) {
  const std::string bomb =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  expect_error([&] { read_ply(bomb); }, "mesh-too-large", "over the limit");
  ReadLimits generous;
  generous.max_vertices = 5'000'000'000ull;
  expect_error([&] { read_ply(bomb, generous); }, "truncated-file", "declares 4000000000 vertex records");
  // Found by the fuzzer: an element with neither records nor properties once divided by zero.
  EXPECT_EQ(read_ply("ply\nformat ascii 1.0\nelement junk 0\nend_header\n").vertex_count(), 0u);
  expect_error([] { read_ply("ply\nformat ascii 1.0\nelement junk 99999999999\nend_header\n"); }, "parse-error",
               "declares records but no properties");
}

}  // namespace
}  // namespace flatcut
