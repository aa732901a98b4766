#include "core/io/mesh_reader.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <string>

#include "core/errors.h"
#include "core/io/obj_reader.h"
#include "core/io/off_reader.h"
#include "core/io/ply_reader.h"
#include "core/io/stl_reader.h"

namespace flatcut {

std::optional<MeshFormat> parse_format(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "obj") return MeshFormat::obj;
  if (lower == "off") return MeshFormat::off;
  if (lower == "ply") return MeshFormat::ply;
  if (lower == "stl") return MeshFormat::stl;
  return std::nullopt;
}

std::optional<MeshFormat> format_from_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  if (extension.empty()) return std::nullopt;
  return parse_format(std::string_view(extension).substr(1));
}

MeshFormat sniff_format(std::string_view bytes) {
  if (bytes.starts_with("\xEF\xBB\xBF")) bytes.remove_prefix(3);
  if (bytes.starts_with("ply\n") || bytes.starts_with("ply\r\n")) return MeshFormat::ply;
  if (bytes.starts_with("solid")) return MeshFormat::stl;
  const std::size_t keyword_end = bytes.find_first_of(" \t\r\n");
  const std::string_view keyword = bytes.substr(0, keyword_end);
  if (keyword.ends_with("OFF")) return MeshFormat::off;
  if (bytes.size() >= 84) {
    std::uint32_t facets = 0;
    for (int i = 3; i >= 0; --i) {
      facets = (facets << 8) | static_cast<unsigned char>(bytes[80 + static_cast<std::size_t>(i)]);
    }
    if (84ull + 50ull * facets == bytes.size()) return MeshFormat::stl;
  }
  return MeshFormat::obj;
}

PolygonSoup read_mesh(std::string_view bytes, MeshFormat format, const ReadLimits& limits) {
  switch (format) {
    case MeshFormat::obj: return read_obj(bytes, limits);
    case MeshFormat::off: return read_off(bytes, limits);
    case MeshFormat::ply: return read_ply(bytes, limits);
    case MeshFormat::stl: return read_stl(bytes, limits);
    case MeshFormat::arrays: break;
  }
  throw ParseError(ErrorCode::unsupported_format, "in-memory arrays are not a file format");
}

PolygonSoup read_mesh_file(const std::filesystem::path& path, std::optional<MeshFormat> format,
                           const ReadLimits& limits) {
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (error) throw ParseError(ErrorCode::io_error, "cannot read " + path.string() + ": " + error.message());
  check_byte_limit(size, limits);
  std::ifstream file(path, std::ios::binary);
  std::string bytes(size, '\0');
  if (!file.read(bytes.data(), static_cast<std::streamsize>(size))) {
    throw ParseError(ErrorCode::io_error, "cannot read " + path.string());
  }
  if (!format) format = format_from_extension(path);
  if (!format) format = sniff_format(bytes);
  return read_mesh(bytes, *format, limits);
}

}  // namespace flatcut
