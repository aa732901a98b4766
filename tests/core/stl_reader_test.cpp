#include "core/io/stl_reader.h"

#include <gtest/gtest.h>

#include "binary_builder.h"
#include "expect_error.h"

namespace flatcut {
namespace {

using testing::BinaryBuilder;
using testing::expect_error;

std::string binary_stl(std::uint32_t declared, std::uint32_t written, const std::string& header_text = "") {
  std::string header = header_text;
  header.resize(80, ' ');
  BinaryBuilder stl(std::endian::little, header);
  stl.put(declared);
  for (std::uint32_t f = 0; f < written; ++f) {
    stl.put(0.0f).put(0.0f).put(1.0f);
    const float z = static_cast<float>(f);
    stl.put(0.0f).put(0.0f).put(z).put(1.0f).put(0.0f).put(z).put(0.0f).put(1.0f).put(z);
    stl.put<std::uint16_t>(0);
  }
  return stl.bytes();
}

TEST(StlReader, ReadsBinaryAsASoupEvenWhenTheHeaderSaysSolid) {
  const PolygonSoup soup = read_stl(binary_stl(2, 2, "solid but binary"));
  EXPECT_EQ(soup.vertex_count(), 6u);
  ASSERT_EQ(soup.polygon_count(), 2u);
  EXPECT_EQ(soup.positions[4], (Vec3{1, 0, 1}));
  EXPECT_EQ(soup.polygon(1)[0], 3);
}

TEST(StlReader, RefusesBinaryWhoseCountDoesNotMatchItsSize) {
  expect_error([] { read_stl(binary_stl(3, 2)); }, "truncated-file",
               "declares 3 facets, which take 234 bytes, but the file has 184");
  expect_error([] { read_stl(binary_stl(3, 2, "solid x")); }, "truncated-file", "declares 3 facets");
  expect_error([] { read_stl("abc"); }, "truncated-file", "shorter than its 84-byte header");
}

const std::string ascii_facet =
    "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n      vertex 0 1 0\n"
    "    endloop\n  endfacet\n";

TEST(StlReader, ReadsAsciiWithSeveralSolids) {
  const PolygonSoup soup = read_stl("solid a\r\n" + ascii_facet + "endsolid a\nsolid b\n" + ascii_facet + ascii_facet + "endsolid b\n");
  EXPECT_EQ(soup.polygon_count(), 3u);
  EXPECT_EQ(soup.polygon_lines[1], 11u);
  EXPECT_EQ(soup.vertex_lines[0], 4u);
}

TEST(StlReader, RefusesMalformedAscii) {
  expect_error([] { read_stl("solid a\n" + ascii_facet); }, "truncated-file", "without 'endsolid'");
  expect_error([] { read_stl("solid a\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0\n"); },
               "parse-error", "line 5: expected a vertex coordinate");
  expect_error([] { read_stl("solid a\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n    endloop\n"); },
               "parse-error", "line 5: expected 'vertex', found 'endloop'");
  expect_error([] { read_stl("solid a\n  fact normal 0 0 1\n"); }, "parse-error", "line 2: expected 'facet' or 'endsolid'");
}

}  // namespace
}  // namespace flatcut
