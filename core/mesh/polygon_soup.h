// The polygon soup: what a reader produces, before any validation. Indices are kept exactly as the user
// wrote them (0-based, 64-bit, unchecked) so that validation can name the offending face and value.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace flatcut {

using Vec3 = std::array<double, 3>;

enum class MeshFormat { obj, off, ply, stl, arrays };

const char* to_string(MeshFormat format);

// Statements of a text format the reader passed over (an OBJ's `vt`, `g`, or a keyword it does not
// know): one entry per keyword, in the order first seen.
struct SkippedStatement {
  std::string keyword;           // printable, at most 32 characters
  std::uint64_t count = 0;
  std::uint32_t first_line = 0;  // 1-based
};

struct PolygonSoup {
  MeshFormat format = MeshFormat::arrays;
  // positions[v]: the user's vertex v, as parsed (may be non-finite; validation checks).
  std::vector<Vec3> positions;
  // Polygon p has the corners polygon_vertices[polygon_offsets[p] .. polygon_offsets[p+1]); offsets has
  // polygon_count()+1 entries and starts with 0. Corners are 0-based vertex numbers, not yet range-checked.
  std::vector<std::uint64_t> polygon_offsets{0};
  std::vector<std::int64_t> polygon_vertices;
  // Text formats only: 1-based source line of each vertex and polygon (empty for binary and arrays).
  std::vector<std::uint32_t> vertex_lines;
  std::vector<std::uint32_t> polygon_lines;
  std::vector<SkippedStatement> skipped_statements;
  // OBJ only: each corner's texture vertex (its `vt`, 0-based), -1 where a corner names none; empty
  // when no corner names one. Laid out as polygon_vertices. Tells the file's texture charts apart.
  std::vector<std::int64_t> corner_textures;
  std::size_t texture_count = 0;  // the file's `vt` statements
  // OBJ only: each polygon's group, an index into group_names (the `o`, `g` and `usemtl` names in
  // force where it was written, joined by '/'); both empty when the file has no such statement.
  std::vector<std::uint32_t> polygon_groups;
  std::vector<std::string> group_names;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t polygon_count() const { return polygon_offsets.size() - 1; }
  std::span<const std::int64_t> polygon(std::size_t p) const {
    return {polygon_vertices.data() + polygon_offsets[p],
            static_cast<std::size_t>(polygon_offsets[p + 1] - polygon_offsets[p])};
  }
  void add_polygon_corner(std::int64_t vertex) { polygon_vertices.push_back(vertex); }
  void close_polygon() { polygon_offsets.push_back(polygon_vertices.size()); }
};

// Builds a soup from in-memory arrays: vertices[v] = position of vertex v, faces[f] = corner list of face f.
PolygonSoup soup_from_arrays(std::span<const Vec3> vertices,
                             std::span<const std::vector<std::int64_t>> faces);

}  // namespace flatcut
