#include "core/io/off_reader.h"

#include <bit>

#include "core/io/byte_reader.h"
#include "core/io/text_scanner.h"

namespace flatcut {
namespace {

// What the header keyword ([ST][C][N][4]OFF) says each vertex record carries beyond x y z.
struct OffLayout {
  bool texture = false;      // ST: u v
  bool colour = false;       // C: r g b [a]
  bool normal = false;       // N: nx ny nz
  bool homogeneous = false;  // 4: w
};

OffLayout parse_keyword(TextScanner& scanner) {
  std::string_view keyword = scanner.next_token();
  OffLayout layout;
  std::string_view rest = keyword;
  if (rest.starts_with("ST")) layout.texture = true, rest.remove_prefix(2);
  if (rest.starts_with("C")) layout.colour = true, rest.remove_prefix(1);
  if (rest.starts_with("N")) layout.normal = true, rest.remove_prefix(1);
  if (rest.starts_with("4")) layout.homogeneous = true, rest.remove_prefix(1);
  if (rest.starts_with("n")) {
    throw ParseError(ErrorCode::unsupported_format, "line " + std::to_string(scanner.line_number()) +
                                               ": n-dimensional OFF ('" + printable(keyword) +
                                               "') is not supported; flatcut reads 3D meshes");
  }
  if (rest != "OFF") {
    throw ParseError(ErrorCode::parse_error, "line " + std::to_string(scanner.line_number()) +
                                        ": not an OFF file: expected the keyword OFF, found '" +
                                        printable(keyword) + "'");
  }
  return layout;
}

int extra_vertex_numbers(const OffLayout& layout) {
  return (layout.homogeneous ? 1 : 0) + (layout.normal ? 3 : 0) + (layout.texture ? 2 : 0);
}

Vec3 dehomogenised(Vec3 position, double w) {
  if (w != 0.0) {
    for (double& c : position) c /= w;
  }
  return position;
}

void check_declared(std::uint64_t vertices, std::uint64_t faces, std::uint64_t remaining,
                    std::uint64_t vertex_bytes, std::uint64_t face_bytes, const ReadLimits& limits) {
  check_vertex_limit(vertices, limits, "the OFF header");
  check_face_limit(faces, limits, "the OFF header");
  // The caps keep both products far below 2^64.
  std::uint64_t needed = vertices * vertex_bytes + faces * face_bytes;
  if (needed > remaining) {
    throw ParseError(ErrorCode::truncated_file, "the OFF header declares " + std::to_string(vertices) +
                                           " vertices and " + std::to_string(faces) +
                                           " faces, which need at least " + std::to_string(needed) +
                                           " bytes, but only " + std::to_string(remaining) +
                                           " follow the header");
  }
}

// `first_count` is the vertex count when a writer put the counts on the keyword line, else empty.
PolygonSoup read_ascii_body(TextScanner& scanner, const OffLayout& layout, std::string_view first_count,
                            std::size_t total_bytes, const ReadLimits& limits) {
  if (first_count.empty()) {
    if (!scanner.next_line()) {
      throw ParseError(ErrorCode::truncated_file, "the OFF file ends before its vertex and face counts");
    }
    first_count = scanner.next_token();
  }
  std::int64_t vertices = scanner.parse_int(first_count, "the vertex count");
  std::int64_t faces = scanner.expect_int("the face count");
  if (!scanner.at_line_end()) scanner.expect_int("the edge count");
  scanner.expect_line_end("the counts");
  if (vertices < 0 || faces < 0) scanner.fail("negative vertex or face count");
  // Smallest records: "0 0 0\n" per vertex and "3 0 0 0\n" per face.
  check_declared(static_cast<std::uint64_t>(vertices), static_cast<std::uint64_t>(faces),
                 total_bytes - scanner.offset(), 6, 8, limits);

  PolygonSoup soup;
  soup.format = MeshFormat::off;
  soup.positions.reserve(static_cast<std::size_t>(vertices));
  soup.vertex_lines.reserve(static_cast<std::size_t>(vertices));
  soup.polygon_offsets.reserve(static_cast<std::size_t>(faces) + 1);
  soup.polygon_lines.reserve(static_cast<std::size_t>(faces));
  soup.polygon_vertices.reserve(static_cast<std::size_t>(faces) * 3);
  const int extras = extra_vertex_numbers(layout);

  for (std::int64_t v = 0; v < vertices; ++v) {
    if (!scanner.next_line()) {
      throw ParseError(ErrorCode::truncated_file, "the OFF file ends after " + std::to_string(v) + " of " +
                                             std::to_string(vertices) + " vertices");
    }
    Vec3 position{};
    for (double& c : position) c = scanner.expect_double("a vertex coordinate");
    double w = layout.homogeneous ? scanner.expect_double("the homogeneous coordinate w") : 1.0;
    for (int i = layout.homogeneous ? 1 : 0; i < extras; ++i) {
      scanner.expect_double("a vertex normal or texture coordinate");
    }
    if (layout.colour) {
      for (int i = 0; i < 4 && !scanner.at_line_end(); ++i) scanner.expect_double("a colour component");
    }
    scanner.expect_line_end("a vertex");
    soup.positions.push_back(dehomogenised(position, w));
    soup.vertex_lines.push_back(static_cast<std::uint32_t>(scanner.line_number()));
  }
  for (std::int64_t f = 0; f < faces; ++f) {
    if (!scanner.next_line()) {
      throw ParseError(ErrorCode::truncated_file, "the OFF file ends after " + std::to_string(f) + " of " +
                                             std::to_string(faces) + " faces");
    }
    std::int64_t corners = scanner.expect_int("the face's vertex count");
    if (corners < 3) scanner.fail("face with " + std::to_string(corners) + " vertices: a face needs at least 3");
    check_face_size_limit(static_cast<std::uint64_t>(corners), limits, "a face");
    for (std::int64_t i = 0; i < corners; ++i) soup.add_polygon_corner(scanner.expect_int("a vertex index"));
    // An optional colour follows the indices: up to four numbers.
    for (int i = 0; i < 4 && !scanner.at_line_end(); ++i) scanner.expect_double("a face colour component");
    scanner.expect_line_end("a face");
    soup.close_polygon();
    soup.polygon_lines.push_back(static_cast<std::uint32_t>(scanner.line_number()));
  }
  if (scanner.next_line()) scanner.fail("unexpected content after the last declared face");
  return soup;
}

// Smallest binary face record: a count and three indices (OpenMesh writes no colour count after them;
// the format's description, and pmp-library, put one there).
constexpr std::uint64_t smallest_binary_face_bytes = 16;

struct BinaryCounts {
  std::int32_t vertices = 0;
  std::int32_t faces = 0;
};

BinaryCounts read_counts(std::string_view bytes, std::size_t start, std::endian order) {
  ByteReader reader(bytes, start, order);
  BinaryCounts counts;
  counts.vertices = reader.read<std::int32_t>("the vertex count");
  counts.faces = reader.read<std::int32_t>("the face count");
  reader.read<std::int32_t>("the edge count");
  return counts;
}

// Whether the counts' smallest records fit in the bytes after them.
bool counts_fit(BinaryCounts counts, std::uint64_t remaining, std::uint64_t vertex_bytes) {
  return counts.vertices >= 0 && counts.faces >= 0 &&
         static_cast<std::uint64_t>(counts.vertices) * vertex_bytes +
                 static_cast<std::uint64_t>(counts.faces) * smallest_binary_face_bytes <=
             remaining;
}

// The format's binary OFF is big-endian, but pmp-library and others write it little-endian without
// saying so: the byte order whose counts fit the file wins, big-endian when both do.
std::endian binary_byte_order(std::string_view bytes, std::size_t start, std::uint64_t vertex_bytes) {
  const std::uint64_t remaining = bytes.size() > start + 12 ? bytes.size() - start - 12 : 0;
  const BinaryCounts big = read_counts(bytes, start, std::endian::big);
  if (counts_fit(big, remaining, vertex_bytes)) return std::endian::big;
  const BinaryCounts little = read_counts(bytes, start, std::endian::little);
  if (counts_fit(little, remaining, vertex_bytes)) return std::endian::little;
  const auto reading = [](BinaryCounts counts) {
    return std::to_string(counts.vertices) + " vertices and " + std::to_string(counts.faces) + " faces";
  };
  const std::string other_order = "; read little-endian they are " + reading(little) + ", which do not fit either";
  if (big.vertices >= 0 && big.faces >= 0) {  // most likely a file cut short
    const std::uint64_t needed = static_cast<std::uint64_t>(big.vertices) * vertex_bytes +
                                 static_cast<std::uint64_t>(big.faces) * smallest_binary_face_bytes;
    throw ParseError(ErrorCode::truncated_file, "the OFF header declares " + reading(big) +
                                                    " (read big-endian, the format's order), which need at least " +
                                                    std::to_string(needed) + " bytes, but only " + std::to_string(remaining) +
                                                    " follow the header" + other_order);
  }
  throw ParseError(ErrorCode::parse_error, "the binary OFF header's counts read big-endian (the format's order) as " + reading(big) +
                                               "; read little-endian they are " + reading(little) + "; in neither order do they fit the " +
                                               std::to_string(remaining) + " bytes that follow");
}

PolygonSoup read_binary_body(std::string_view bytes, std::size_t start, const OffLayout& layout,
                             const ReadLimits& limits) {
  const int floats_per_vertex = 3 + extra_vertex_numbers(layout) + (layout.colour ? 4 : 0);
  ByteReader reader(bytes, start, binary_byte_order(bytes, start, 4u * static_cast<std::uint64_t>(floats_per_vertex)));
  const auto vertices = reader.read<std::int32_t>("the vertex count");
  const auto faces = reader.read<std::int32_t>("the face count");
  reader.read<std::int32_t>("the edge count");
  check_declared(static_cast<std::uint64_t>(vertices), static_cast<std::uint64_t>(faces),
                 reader.remaining(), 4u * static_cast<std::uint64_t>(floats_per_vertex), smallest_binary_face_bytes, limits);

  PolygonSoup soup;
  soup.format = MeshFormat::off;
  soup.positions.reserve(static_cast<std::size_t>(vertices));
  soup.polygon_offsets.reserve(static_cast<std::size_t>(faces) + 1);
  soup.polygon_vertices.reserve(static_cast<std::size_t>(faces) * 3);
  for (std::int32_t v = 0; v < vertices; ++v) {
    reader.require(4u * static_cast<std::uint64_t>(floats_per_vertex), "a vertex record");
    Vec3 position{};
    for (double& c : position) c = reader.read_unchecked<float>();
    double w = layout.homogeneous ? static_cast<double>(reader.read_unchecked<float>()) : 1.0;
    for (int i = layout.homogeneous ? 4 : 3; i < floats_per_vertex; ++i) reader.read_unchecked<float>();
    soup.positions.push_back(dehomogenised(position, w));
  }
  // Each face as the format describes it (its indices, then a colour count and that many colours), or
  // as OpenMesh writes it (no colour count): the first layout that reads the rest of the file exactly.
  const ByteReader faces_start = reader;
  const std::size_t corners_before = soup.polygon_vertices.size();
  auto read_faces = [&](bool colour_counts) {
    reader = faces_start;
    soup.polygon_vertices.resize(corners_before);
    soup.polygon_offsets.resize(1);
    for (std::int32_t f = 0; f < faces; ++f) {
      const auto corners = reader.read<std::int32_t>("a face's vertex count");
      if (corners < 3) {
        throw ParseError(ErrorCode::parse_error, "binary OFF face " + std::to_string(f) + " has " +
                                            std::to_string(corners) + " vertices: a face needs at least 3");
      }
      check_face_size_limit(static_cast<std::uint64_t>(corners), limits, "a face");
      reader.require(4u * static_cast<std::uint64_t>(corners) + (colour_counts ? 4u : 0u), "a face record");
      for (std::int32_t i = 0; i < corners; ++i) soup.add_polygon_corner(reader.read_unchecked<std::int32_t>());
      if (colour_counts) {
        const auto colour_count = reader.read_unchecked<std::int32_t>();
        if (colour_count < 0 || colour_count > 4) {
          throw ParseError(ErrorCode::parse_error, "binary OFF face " + std::to_string(f) + " declares " +
                                              std::to_string(colour_count) + " colour components (0 to 4 allowed)");
        }
        reader.skip(4u * static_cast<std::uint64_t>(colour_count), "a face colour");
      }
      soup.close_polygon();
    }
    if (reader.remaining() != 0) {
      throw ParseError(ErrorCode::parse_error, std::to_string(reader.remaining()) +
                                          " unexpected bytes after the last declared face of the binary OFF");
    }
  };
  try {
    read_faces(true);
  } catch (const ParseError& with_colour_counts) {
    try {
      read_faces(false);
    } catch (const ParseError&) {
      throw with_colour_counts;  // the format's own layout: its error names what is wrong there
    }
  }
  return soup;
}

}  // namespace

PolygonSoup read_off(std::string_view bytes, const ReadLimits& limits) {
  check_byte_limit(bytes.size(), limits);
  TextScanner scanner(bytes, {.hash_comments = true, .line_continuations = false});
  if (!scanner.next_line()) throw ParseError(ErrorCode::parse_error, "empty file: expected the keyword OFF");
  OffLayout layout = parse_keyword(scanner);
  std::string_view next = scanner.next_token();
  if (next == "BINARY") {
    scanner.expect_line_end("OFF BINARY");
    return read_binary_body(bytes, scanner.offset(), layout, limits);
  }
  return read_ascii_body(scanner, layout, next, bytes.size(), limits);
}

}  // namespace flatcut
