#include "core/io/obj_reader.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <map>
#include <string>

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

// The first '/' in a face corner at or after `from`, or npos: a loop, since a corner is a few
// characters and memchr's call costs more than it saves there (every corner is searched twice).
std::size_t slash_in(std::string_view corner, std::size_t from = 0) {
  for (std::size_t i = from; i < corner.size(); ++i) {
    if (corner[i] == '/') return i;
  }
  return std::string_view::npos;
}

// The vertex part of a face corner "v", "v/t", "v//n" or "v/t/n", resolved to a 0-based index.
std::int64_t corner_vertex(const TextScanner& scanner, std::string_view corner,
                           std::size_t vertices_so_far) {
  std::string_view vertex = corner.substr(0, slash_in(corner));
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

// The texture part of a face corner "v/t" or "v/t/n", resolved to a 0-based index; -1 for "v" and
// "v//n". Not checked against the `vt` count: a reader takes a file whose corners name texture
// vertices it lacks; file_seams() refuses it when it needs them.
std::int64_t corner_texture(const TextScanner& scanner, std::string_view corner, std::size_t textures_so_far) {
  const std::size_t slash = slash_in(corner);
  if (slash == std::string_view::npos) return -1;
  const std::string_view texture = corner.substr(slash + 1, slash_in(corner, slash + 1) - slash - 1);
  if (texture.empty()) return -1;
  const std::int64_t index = scanner.parse_int(texture, "a texture index");
  if (index == 0) scanner.fail("texture index 0 in face: OBJ indices start at 1");
  if (index > 0) return index - 1;
  const std::int64_t resolved = static_cast<std::int64_t>(textures_so_far) + index;
  if (resolved < 0) {
    scanner.fail("relative texture index " + std::to_string(index) + " reaches before the first vt (" +
                 std::to_string(textures_so_far) + " defined so far)");
  }
  return resolved;
}

// The names of an `o`, `g` or `usemtl` statement, as written (a group statement may name several).
std::string statement_names(TextScanner& scanner) {
  std::string names;
  while (!scanner.at_line_end()) {
    if (!names.empty()) names.push_back(' ');
    names.append(scanner.next_token());
  }
  return names;
}

}  // namespace

PolygonSoup read_obj(std::string_view text, const ReadLimits& limits) {
  check_byte_limit(text.size(), limits);
  PolygonSoup soup;
  soup.format = MeshFormat::obj;
  TextScanner scanner(text, {.hash_comments = true, .line_continuations = true});
  std::size_t textures = 0;                     // vt statements so far
  std::string object, group, material;          // the names in force
  bool grouped = false;                         // any o, g or usemtl statement
  bool textured = false;                        // any corner that names a vt
  std::map<std::string, std::uint32_t> group_ids;
  std::uint32_t current_group = 0;
  const auto group_changed = [&] {
    grouped = true;
    const std::string name = object + "/" + group + "/" + material;
    const auto [at, added] = group_ids.emplace(name, static_cast<std::uint32_t>(soup.group_names.size()));
    if (added) soup.group_names.push_back(name);
    current_group = at->second;
  };
  soup.group_names.push_back("//");  // before any statement
  group_ids.emplace("//", 0);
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
        const std::string_view corner = scanner.next_token();
        soup.add_polygon_corner(corner_vertex(scanner, corner, soup.positions.size()));
        const std::int64_t texture = corner_texture(scanner, corner, textures);
        if (texture >= 0 && !textured) {  // the corners before this one name none
          textured = true;
          soup.corner_textures.assign(soup.polygon_vertices.size() - 1, -1);
        }
        if (textured) soup.corner_textures.push_back(texture);
      }
      if (corners < 3) {
        scanner.fail("face with " + std::to_string(corners) + " vertices: a face needs at least 3");
      }
      soup.close_polygon();
      soup.polygon_lines.push_back(static_cast<std::uint32_t>(scanner.line_number()));
      soup.polygon_groups.push_back(current_group);
    } else {
      if (keyword == "vt") ++textures;
      if (keyword == "o" || keyword == "g" || keyword == "usemtl") {
        (keyword == "o" ? object : keyword == "g" ? group : material) = statement_names(scanner);
        group_changed();
      }
      count_skipped(soup.skipped_statements, keyword, static_cast<std::uint32_t>(scanner.line_number()));
    }
  }
  soup.texture_count = textures;
  if (!grouped) {
    soup.polygon_groups.clear();
    soup.group_names.clear();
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
