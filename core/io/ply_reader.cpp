#include "core/io/ply_reader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "core/io/byte_reader.h"
#include "core/io/text_scanner.h"

namespace flatcut {
namespace {

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

std::optional<PlyType> parse_type(std::string_view name) {
  if (name == "char" || name == "int8") return PlyType::int8;
  if (name == "uchar" || name == "uint8") return PlyType::uint8;
  if (name == "short" || name == "int16") return PlyType::int16;
  if (name == "ushort" || name == "uint16") return PlyType::uint16;
  if (name == "int" || name == "int32") return PlyType::int32;
  if (name == "uint" || name == "uint32") return PlyType::uint32;
  if (name == "float" || name == "float32") return PlyType::float32;
  if (name == "double" || name == "float64") return PlyType::float64;
  return std::nullopt;
}

std::uint64_t size_of(PlyType type) {
  switch (type) {
    case PlyType::int8:
    case PlyType::uint8: return 1;
    case PlyType::int16:
    case PlyType::uint16: return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32: return 4;
    case PlyType::float64: return 8;
  }
  return 0;
}

bool is_integer(PlyType type) { return type != PlyType::float32 && type != PlyType::float64; }

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;        // of the value, or of the list items
  std::optional<PlyType> list_count_type; // set for list properties
};

enum class ElementRole { vertices, faces, strips, other };

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  ElementRole role = ElementRole::other;
  // vertices: indices of x, y, z; faces and strips: index of the index list.
  std::array<std::size_t, 3> position_property{};
  std::size_t index_property = 0;
};

enum class PlyEncoding { ascii, binary_little_endian, binary_big_endian };

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;
};

std::size_t find_property(const PlyElement& element, std::string_view name) {
  for (std::size_t i = 0; i < element.properties.size(); ++i) {
    if (element.properties[i].name == name) return i;
  }
  return element.properties.size();
}

// Works out what each element is for and checks the properties flatcut needs are usable.
void classify(PlyElement& element, const TextScanner& scanner) {
  if (element.name == "vertex") {
    element.role = ElementRole::vertices;
    const char* axes[3] = {"x", "y", "z"};
    for (int axis = 0; axis < 3; ++axis) {
      std::size_t i = find_property(element, axes[axis]);
      if (i == element.properties.size() || element.properties[i].list_count_type) {
        scanner.fail(std::string("the vertex element has no scalar property '") + axes[axis] + "'");
      }
      element.position_property[static_cast<std::size_t>(axis)] = i;
    }
    return;
  }
  if (element.name != "face" && element.name != "tristrips") return;
  element.role = element.name == "face" ? ElementRole::faces : ElementRole::strips;
  std::size_t i = find_property(element, "vertex_indices");
  if (i == element.properties.size()) i = find_property(element, "vertex_index");
  if (i == element.properties.size() || !element.properties[i].list_count_type) {
    scanner.fail("the " + element.name + " element has no list property 'vertex_indices'");
  }
  if (!is_integer(element.properties[i].type) || !is_integer(*element.properties[i].list_count_type)) {
    scanner.fail("the " + element.name + " element's vertex_indices list must have integer types");
  }
  element.index_property = i;
}

// Fewest bytes a record of `element` can occupy, so that a declared count can be checked against the
// bytes present before allocating. Index lists are assumed to hold at least 3 (faces) or 1 (strips) items.
std::uint64_t min_record_bytes(const PlyElement& element, PlyEncoding encoding) {
  std::uint64_t bytes = 0;
  for (std::size_t i = 0; i < element.properties.size(); ++i) {
    const PlyProperty& property = element.properties[i];
    std::uint64_t items = 0;
    if (property.list_count_type && i == element.index_property && element.role != ElementRole::other) {
      items = element.role == ElementRole::faces ? 3 : 1;
    }
    if (encoding == PlyEncoding::ascii) {
      bytes += 2 * (1 + items);  // a digit and a separator per number
    } else {
      bytes += property.list_count_type ? size_of(*property.list_count_type) + items * size_of(property.type)
                                        : size_of(property.type);
    }
  }
  return bytes;
}

PlyHeader parse_header(std::string_view bytes, const ReadLimits& limits) {
  if (!bytes.starts_with("ply\n") && !bytes.starts_with("ply\r\n")) {
    throw ParseError(ErrorCode::parse_error, "line 1: not a PLY file: expected the magic line 'ply'");
  }
  TextScanner scanner(bytes, {.hash_comments = false, .line_continuations = false});
  scanner.next_line();
  PlyHeader header;
  bool have_format = false;
  for (;;) {
    if (!scanner.next_line()) {
      throw ParseError(ErrorCode::truncated_file, "the PLY header has no end_header line");
    }
    std::string_view keyword = scanner.next_token();
    if (keyword == "end_header") {
      scanner.expect_line_end("end_header");
      break;
    }
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      std::string_view encoding = scanner.expect_token("the format");
      if (encoding == "ascii") header.encoding = PlyEncoding::ascii;
      else if (encoding == "binary_little_endian") header.encoding = PlyEncoding::binary_little_endian;
      else if (encoding == "binary_big_endian") header.encoding = PlyEncoding::binary_big_endian;
      else scanner.fail("unknown PLY format '" + printable(encoding) + "'");
      if (scanner.expect_token("the format version") != "1.0") scanner.fail("unsupported PLY version");
      scanner.expect_line_end("the format");
      have_format = true;
    } else if (keyword == "element") {
      if (!header.elements.empty()) classify(header.elements.back(), scanner);
      PlyElement element;
      element.name = std::string(scanner.expect_token("the element name"));
      std::int64_t count = scanner.expect_int("the element count");
      if (count < 0) scanner.fail("negative element count");
      element.count = static_cast<std::uint64_t>(count);
      scanner.expect_line_end("the element count");
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) scanner.fail("property before any element");
      PlyProperty property;
      std::string_view type = scanner.expect_token("the property type");
      if (type == "list") {
        auto count_type = parse_type(scanner.expect_token("the list count type"));
        if (!count_type || !is_integer(*count_type)) scanner.fail("invalid list count type");
        property.list_count_type = count_type;
        type = scanner.expect_token("the list item type");
      }
      auto value_type = parse_type(type);
      if (!value_type) scanner.fail("unknown property type '" + printable(type) + "'");
      property.type = *value_type;
      property.name = std::string(scanner.expect_token("the property name"));
      scanner.expect_line_end("the property");
      header.elements.back().properties.push_back(std::move(property));
    } else {
      scanner.fail("unknown PLY header line '" + printable(keyword) + "'");
    }
  }
  if (!have_format) throw ParseError(ErrorCode::parse_error, "the PLY header has no format line");
  if (!header.elements.empty()) classify(header.elements.back(), scanner);
  header.body_offset = scanner.offset();

  const std::uint64_t remaining = bytes.size() - header.body_offset;
  std::uint64_t needed = 0;
  for (const PlyElement& element : header.elements) {
    if (element.role == ElementRole::vertices) check_vertex_limit(element.count, limits, "the PLY header");
    if (element.role == ElementRole::faces || element.role == ElementRole::strips) {
      check_face_limit(element.count, limits, "the PLY header");
    }
    if (element.count == 0) continue;
    const std::uint64_t record = min_record_bytes(element, header.encoding);
    if (record == 0) {
      throw ParseError(ErrorCode::parse_error, "PLY element '" + printable(element.name) +
                                          "' declares records but no properties");
    }
    // Dividing first keeps the check free of overflow for any declared count.
    if (element.count > (remaining - needed) / record) {
      throw ParseError(ErrorCode::truncated_file,
                       "the PLY header declares " + std::to_string(element.count) + " " +
                           printable(element.name) + " records of at least " + std::to_string(record) +
                           " bytes each, but only " + std::to_string(remaining - needed) +
                           " bytes remain for them");
    }
    needed += element.count * record;
  }
  return header;
}

// Reads one binary value stored as `type`, converted to T (double for values, int64 for indices; the
// header check admits only integer types for index lists).
template <typename T>
T read_binary(ByteReader& reader, PlyType type) {
  switch (type) {
    case PlyType::int8: return static_cast<T>(reader.read_unchecked<std::int8_t>());
    case PlyType::uint8: return static_cast<T>(reader.read_unchecked<std::uint8_t>());
    case PlyType::int16: return static_cast<T>(reader.read_unchecked<std::int16_t>());
    case PlyType::uint16: return static_cast<T>(reader.read_unchecked<std::uint16_t>());
    case PlyType::int32: return static_cast<T>(reader.read_unchecked<std::int32_t>());
    case PlyType::uint32: return static_cast<T>(reader.read_unchecked<std::uint32_t>());
    case PlyType::float32: return static_cast<T>(reader.read_unchecked<float>());
    case PlyType::float64: return static_cast<T>(reader.read_unchecked<double>());
  }
  return T{};
}

// Appends the triangles of one strip (items, -1 restarts a strip); the stitching triangles that repeat a
// vertex are part of the strip encoding, not faces of the user's mesh, and are left out.
// `line` is the strip's source line in an ASCII file.
void add_strip(PolygonSoup& soup, const std::vector<std::int64_t>& strip, const ReadLimits& limits,
               std::optional<std::uint32_t> line) {
  std::size_t run_start = 0;
  for (std::size_t i = 0; i <= strip.size(); ++i) {
    if (i < strip.size() && strip[i] != -1) continue;
    for (std::size_t k = run_start + 2; k < i; ++k) {
      std::int64_t a = strip[k - 2], b = strip[k - 1], c = strip[k];
      if (a == b || b == c || a == c) continue;
      if ((k - run_start) % 2 == 1) std::swap(a, b);  // every other triangle of a strip is reversed
      check_face_limit(soup.polygon_count() + 1, limits, "the PLY triangle strips");
      soup.add_polygon_corner(a);
      soup.add_polygon_corner(b);
      soup.add_polygon_corner(c);
      soup.close_polygon();
      if (line) soup.polygon_lines.push_back(*line);
    }
    run_start = i + 1;
  }
}

void reserve_for(PolygonSoup& soup, const PlyHeader& header) {
  for (const PlyElement& element : header.elements) {
    if (element.role == ElementRole::vertices) soup.positions.reserve(element.count);
    if (element.role == ElementRole::faces) {
      soup.polygon_offsets.reserve(element.count + 1);
      soup.polygon_vertices.reserve(3 * element.count);
    }
  }
}

PolygonSoup read_binary_body(std::string_view bytes, const PlyHeader& header, const ReadLimits& limits) {
  ByteReader reader(bytes, header.body_offset,
                    header.encoding == PlyEncoding::binary_little_endian ? std::endian::little
                                                                          : std::endian::big);
  PolygonSoup soup;
  soup.format = MeshFormat::ply;
  reserve_for(soup, header);
  std::vector<std::int64_t> items;
  for (const PlyElement& element : header.elements) {
    for (std::uint64_t r = 0; r < element.count; ++r) {
      Vec3 position{};
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (!property.list_count_type) {
          reader.require(size_of(property.type), "a PLY property");
          double value = read_binary<double>(reader, property.type);
          if (element.role == ElementRole::vertices) {
            for (std::size_t axis = 0; axis < 3; ++axis) {
              if (element.position_property[axis] == p) position[axis] = value;
            }
          }
          continue;
        }
        reader.require(size_of(*property.list_count_type), "a PLY list count");
        const std::int64_t count = read_binary<std::int64_t>(reader, *property.list_count_type);
        if (count < 0) {
          throw ParseError(ErrorCode::parse_error, "negative list length in PLY element '" + printable(element.name) +
                                              "' record " + std::to_string(r));
        }
        const auto length = static_cast<std::uint64_t>(count);
        const bool indices = element.role != ElementRole::other && p == element.index_property;
        if (!indices) {
          reader.skip(length * size_of(property.type), "a PLY list");
          continue;
        }
        if (element.role == ElementRole::faces) {
          if (length < 3) {
            throw ParseError(ErrorCode::parse_error, "PLY face " + std::to_string(r) + " has " + std::to_string(length) +
                                                " vertices: a face needs at least 3");
          }
          check_face_size_limit(length, limits, "a PLY face");
        }
        reader.require(length * size_of(property.type), "a PLY index list");
        items.clear();
        for (std::uint64_t i = 0; i < length; ++i) items.push_back(read_binary<std::int64_t>(reader, property.type));
        if (element.role == ElementRole::faces) {
          for (std::int64_t v : items) soup.add_polygon_corner(v);
          soup.close_polygon();
        } else {
          add_strip(soup, items, limits, std::nullopt);
        }
      }
      if (element.role == ElementRole::vertices) soup.positions.push_back(position);
    }
  }
  if (reader.remaining() != 0) {
    throw ParseError(ErrorCode::parse_error, std::to_string(reader.remaining()) +
                                        " unexpected bytes after the last declared PLY element");
  }
  return soup;
}

PolygonSoup read_ascii_body(std::string_view bytes, const PlyHeader& header, const ReadLimits& limits) {
  // Lines are counted from the start of the file, so messages match what an editor shows.
  const auto header_lines = static_cast<std::uint64_t>(
      std::count(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(header.body_offset), '\n'));
  TextScanner scanner(bytes.substr(header.body_offset),
                      {.hash_comments = false, .line_continuations = false, .first_line = header_lines + 1});
  PolygonSoup soup;
  soup.format = MeshFormat::ply;
  reserve_for(soup, header);
  std::vector<std::int64_t> items;
  for (const PlyElement& element : header.elements) {
    for (std::uint64_t r = 0; r < element.count; ++r) {
      if (!scanner.next_line()) {
        throw ParseError(ErrorCode::truncated_file, "the PLY file ends after " + std::to_string(r) + " of " +
                                               std::to_string(element.count) + " " +
                                               printable(element.name) + " records");
      }
      const auto line = static_cast<std::uint32_t>(scanner.line_number());
      Vec3 position{};
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (!property.list_count_type) {
          double value = scanner.expect_double("a property value");
          if (element.role == ElementRole::vertices) {
            for (std::size_t axis = 0; axis < 3; ++axis) {
              if (element.position_property[axis] == p) position[axis] = value;
            }
          }
          continue;
        }
        const std::int64_t count = scanner.expect_int("a list length");
        if (count < 0) scanner.fail("negative list length");
        const bool indices = element.role != ElementRole::other && p == element.index_property;
        if (element.role == ElementRole::faces && indices) {
          if (count < 3) scanner.fail("face with " + std::to_string(count) + " vertices: a face needs at least 3");
          check_face_size_limit(static_cast<std::uint64_t>(count), limits, "a PLY face");
        }
        items.clear();
        for (std::int64_t i = 0; i < count; ++i) {
          if (indices) items.push_back(scanner.expect_int("a vertex index"));
          else scanner.expect_double("a list item");
        }
        if (!indices) continue;
        if (element.role == ElementRole::faces) {
          for (std::int64_t v : items) soup.add_polygon_corner(v);
          soup.close_polygon();
          soup.polygon_lines.push_back(line);
        } else {
          add_strip(soup, items, limits, line);
        }
      }
      scanner.expect_line_end("the record");
      if (element.role == ElementRole::vertices) {
        soup.positions.push_back(position);
        soup.vertex_lines.push_back(line);
      }
    }
  }
  if (scanner.next_line()) {
    scanner.fail("unexpected content after the last declared PLY element");
  }
  return soup;
}

}  // namespace

PolygonSoup read_ply(std::string_view bytes, const ReadLimits& limits) {
  check_byte_limit(bytes.size(), limits);
  const PlyHeader header = parse_header(bytes, limits);
  if (header.encoding == PlyEncoding::ascii) return read_ascii_body(bytes, header, limits);
  return read_binary_body(bytes, header, limits);
}

}  // namespace flatcut
