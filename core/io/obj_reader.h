// Strict Wavefront OBJ reader: `v` and `f` statements only. Texture coordinates, normals, materials,
// groups, smoothing groups, lines and free-form statements are skipped; referenced files (mtllib) are never
// opened. Negative (relative) indices are resolved; index 0 and unknown statements are parse errors.
#pragma once

#include <string_view>

#include "core/io/read_limits.h"
#include "core/mesh/polygon_soup.h"

namespace flatcut {

// Parses `text` into a soup with 0-based indices and source lines. Throws ParseError (line named) on any
// malformed statement, LimitError past `limits`.
PolygonSoup read_obj(std::string_view text, const ReadLimits& limits = {});

}  // namespace flatcut
