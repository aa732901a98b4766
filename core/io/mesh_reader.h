// Entry point of the readers: picks the format (named, from the file extension, or sniffed) and hands the
// bytes to the strict reader for it.
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>

#include "core/io/read_limits.h"
#include "core/mesh/polygon_soup.h"

namespace flatcut {

// "obj", "off", "ply", "stl" (any case) to a format; nullopt for anything else.
std::optional<MeshFormat> parse_format(std::string_view name);

// The format a file's extension names, if any.
std::optional<MeshFormat> format_from_extension(const std::filesystem::path& path);

// Guesses the format from the first bytes: "ply" magic, an OFF keyword, an STL ("solid" or the binary
// size formula); anything else is taken for OBJ, whose reader then refuses what it cannot parse.
MeshFormat sniff_format(std::string_view bytes);

// Parses `bytes` as `format`. Throws ParseError or LimitError (see each reader).
PolygonSoup read_mesh(std::string_view bytes, MeshFormat format, const ReadLimits& limits = {});

// Reads a whole file, refusing it before reading when it is over limits.max_bytes. The format is
// `format` if given, else the extension's, else sniffed. Throws ParseError "io-error" if unreadable.
PolygonSoup read_mesh_file(const std::filesystem::path& path, std::optional<MeshFormat> format = std::nullopt,
                           const ReadLimits& limits = {});

}  // namespace flatcut
