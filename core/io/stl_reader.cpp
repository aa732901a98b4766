#include "core/io/stl_reader.h"

#include <bit>

#include "core/io/byte_reader.h"
#include "core/io/text_scanner.h"

namespace flatcut {
namespace {

constexpr std::uint64_t binary_header_bytes = 84;
constexpr std::uint64_t binary_facet_bytes = 50;

void add_facet_polygon(PolygonSoup& soup) {
  const auto first = static_cast<std::int64_t>(soup.positions.size()) - 3;
  for (std::int64_t corner = 0; corner < 3; ++corner) soup.add_polygon_corner(first + corner);
  soup.close_polygon();
}

PolygonSoup read_binary(std::string_view bytes, std::uint32_t facets, const ReadLimits& limits) {
  check_face_limit(facets, limits, "the binary STL header");
  PolygonSoup soup;
  soup.format = MeshFormat::stl;
  soup.positions.reserve(3ull * facets);
  soup.polygon_offsets.reserve(facets + 1ull);
  soup.polygon_vertices.reserve(3ull * facets);
  ByteReader reader(bytes, binary_header_bytes, std::endian::little);
  for (std::uint32_t f = 0; f < facets; ++f) {
    reader.require(binary_facet_bytes, "a facet");
    reader.skip(12, "a facet normal");
    for (int corner = 0; corner < 3; ++corner) {
      Vec3 position{};
      for (double& c : position) c = reader.read_unchecked<float>();
      soup.positions.push_back(position);
    }
    reader.skip(2, "a facet attribute");
    add_facet_polygon(soup);
  }
  return soup;
}

void expect_keywords(TextScanner& scanner, std::string_view first, std::string_view second) {
  if (!scanner.next_line()) {
    throw ParseError(ErrorCode::truncated_file, "the ASCII STL ends before '" + std::string(first) + "'");
  }
  std::string_view token = scanner.next_token();
  if (token != first) scanner.fail("expected '" + std::string(first) + "', found '" + printable(token) + "'");
  if (!second.empty()) {
    token = scanner.expect_token(second.data());
    if (token != second) scanner.fail("expected '" + std::string(second) + "', found '" + printable(token) + "'");
  }
}

PolygonSoup read_ascii(std::string_view bytes, const ReadLimits& limits) {
  PolygonSoup soup;
  soup.format = MeshFormat::stl;
  TextScanner scanner(bytes, {.hash_comments = false, .line_continuations = false});
  bool in_solid = false;
  while (scanner.next_line()) {
    std::string_view keyword = scanner.next_token();
    if (keyword == "solid" && !in_solid) {
      in_solid = true;  // the rest of the line is the solid's name
      while (!scanner.next_token().empty()) {
      }
      continue;
    }
    if (keyword == "endsolid" && in_solid) {
      in_solid = false;
      while (!scanner.next_token().empty()) {
      }
      continue;
    }
    if (keyword != "facet" || !in_solid) {
      scanner.fail(std::string("expected '") + (in_solid ? "facet' or 'endsolid" : "solid") + "', found '" +
                   printable(keyword) + "'");
    }
    check_face_limit(soup.polygon_count() + 1, limits, "the ASCII STL");
    const auto facet_line = static_cast<std::uint32_t>(scanner.line_number());
    if (scanner.expect_token("'normal'") != "normal") scanner.fail("expected 'facet normal'");
    for (int i = 0; i < 3; ++i) scanner.expect_double("a normal component");
    scanner.expect_line_end("the facet normal");
    expect_keywords(scanner, "outer", "loop");
    scanner.expect_line_end("outer loop");
    for (int corner = 0; corner < 3; ++corner) {
      expect_keywords(scanner, "vertex", "");
      Vec3 position{};
      for (double& c : position) c = scanner.expect_double("a vertex coordinate");
      scanner.expect_line_end("a vertex");
      soup.positions.push_back(position);
      soup.vertex_lines.push_back(static_cast<std::uint32_t>(scanner.line_number()));
    }
    expect_keywords(scanner, "endloop", "");
    scanner.expect_line_end("endloop");
    expect_keywords(scanner, "endfacet", "");
    scanner.expect_line_end("endfacet");
    add_facet_polygon(soup);
    soup.polygon_lines.push_back(facet_line);
  }
  if (in_solid) throw ParseError(ErrorCode::truncated_file, "the ASCII STL ends without 'endsolid'");
  return soup;
}

}  // namespace

PolygonSoup read_stl(std::string_view bytes, const ReadLimits& limits) {
  check_byte_limit(bytes.size(), limits);
  if (bytes.size() >= binary_header_bytes) {
    ByteReader count_reader(bytes, 80, std::endian::little);
    const auto facets = count_reader.read<std::uint32_t>("the facet count");
    if (binary_header_bytes + binary_facet_bytes * facets == bytes.size()) {
      return read_binary(bytes, facets, limits);
    }
    // Binary writers often start the header with "solid" too; binary facets always hold NUL bytes.
    const bool looks_binary = bytes.find('\0') != std::string_view::npos;
    if (looks_binary || !bytes.starts_with("solid")) {
      throw ParseError(ErrorCode::truncated_file,
                       "binary STL declares " + std::to_string(facets) + " facets, which take " +
                           std::to_string(binary_header_bytes + binary_facet_bytes * facets) +
                           " bytes, but the file has " + std::to_string(bytes.size()));
    }
  } else if (!bytes.starts_with("solid")) {
    throw ParseError(ErrorCode::truncated_file, "binary STL is " + std::to_string(bytes.size()) +
                                           " bytes long, shorter than its 84-byte header");
  }
  return read_ascii(bytes, limits);
}

}  // namespace flatcut
