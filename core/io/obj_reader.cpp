#include "core/io/obj_reader.h"

#include <algorithm>
#include <array>
#include <charconv>

#include "core/io/text_scanner.h"

namespace flatcut {
namespace {

// Statements of the OBJ specification (and ARCSim's `nl`) that carry nothing flatcut uses. Others
// (a simulator's `vv`, an exporter's own) are skipped as well, as OBJ readers do: the format is a
// family. A file with no face whose statements are all unknown to the specification is no OBJ file.
constexpr std::array<std::string_view, 31> specified_statements = {
    "vt", "vn", "vp", "mtllib", "usemtl", "o", "g", "s", "l", "p", "mg", "nl",
    "cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm", "trim", "hole",
    "scrv", "sp", "end", "con", "bevel", "c_interp", "d_interp", "lod", "maplib"};

bool is_specified(std::string_view keyword) {
  return std::find(specified_statements.begin(), specified_statements.end(), keyword) != specified_statements.end();
}

// Distinct keywords kept in the report; the rest of a garbage file counts under the last entry.
constexpr std::size_t most_skipped_keywords = 32;
constexpr std::size_t longest_reported_keyword = 32;

void count_skipped(std::vector<SkippedStatement>& skipped, std::string_view keyword, std::uint32_t line) {
  const std::string name = printable(keyword.substr(0, longest_reported_keyword));
  for (SkippedStatement& entry : skipped) {
    if (entry.keyword == name) {
      ++entry.count;
      return;
    }
  }
  if (skipped.size() < most_skipped_keywords) {
    skipped.push_back({name, 1, line});
  } else if (skipped.size() == most_skipped_keywords) {
    skipped.push_back({"(other)", 1, line});
  } else {
    ++skipped.back().count;
  }
}

// The vertex part of a face corner "v", "v/t", "v//n" or "v/t/n", resolved to a 0-based index.
std::int64_t corner_vertex(const TextScanner& scanner, std::string_view corner,
                           std::size_t vertices_so_far) {
  std::string_view vertex = corner.substr(0, corner.find('/'));
  std::int64_t index = scanner.parse_int(vertex, "a vertex index");
  if (index == 0) scanner.fail("vertex index 0 in face: OBJ indices start at 1");
  if (index > 0) return index - 1;
  // Relative index: -1 is the latest vertex defined above this line.
  std::int64_t resolved = static_cast<std::int64_t>(vertices_so_far) + index;
  if (resolved < 0) {
    scanner.fail("relative vertex index " + std::to_string(index) + " reaches before the first vertex (" +
                 std::to_string(vertices_so_far) + " defined so far)");
  }
  return resolved;
}

}  // namespace

PolygonSoup read_obj(std::string_view text, const ReadLimits& limits) {
  check_byte_limit(text.size(), limits);
  PolygonSoup soup;
  soup.format = MeshFormat::obj;
  TextScanner scanner(text, {.hash_comments = true, .line_continuations = true});
  while (scanner.next_line()) {
    std::string_view keyword = scanner.next_token();
    if (keyword == "v") {
      check_vertex_limit(soup.positions.size() + 1, limits, "the OBJ file");
      Vec3 position{};
      for (double& coordinate : position) coordinate = scanner.expect_double("a vertex coordinate");
      // Optional w, or r g b vertex colours (a common extension): numbers, at most four more.
      for (int extra = 0; !scanner.at_line_end(); ++extra) {
        if (extra == 4) scanner.fail("too many numbers in a vertex statement (at most 7)");
        scanner.expect_double("a vertex weight or colour");
      }
      soup.positions.push_back(position);
      soup.vertex_lines.push_back(static_cast<std::uint32_t>(scanner.line_number()));
    } else if (keyword == "f") {
      check_face_limit(soup.polygon_count() + 1, limits, "the OBJ file");
      std::size_t corners = 0;
      while (!scanner.at_line_end()) {
        check_face_size_limit(++corners, limits, "a face");
        soup.add_polygon_corner(corner_vertex(scanner, scanner.next_token(), soup.positions.size()));
      }
      if (corners < 3) {
        scanner.fail("face with " + std::to_string(corners) + " vertices: a face needs at least 3");
      }
      soup.close_polygon();
      soup.polygon_lines.push_back(static_cast<std::uint32_t>(scanner.line_number()));
    } else {
      count_skipped(soup.skipped_statements, keyword, static_cast<std::uint32_t>(scanner.line_number()));
    }
  }
  const bool only_unknown = std::none_of(soup.skipped_statements.begin(), soup.skipped_statements.end(),
                                         [](const SkippedStatement& s) { return is_specified(s.keyword); });
  if (soup.polygon_count() == 0 && soup.positions.empty() && !soup.skipped_statements.empty() && only_unknown) {
    const SkippedStatement& first = soup.skipped_statements.front();
    throw ParseError(ErrorCode::parse_error, "line " + std::to_string(first.first_line) + ": not an OBJ file: no vertex or face, and no statement "
                                             "of the OBJ format (the first is '" + first.keyword + "')");
  }
  return soup;
}

}  // namespace flatcut
