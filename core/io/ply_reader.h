// Strict PLY reader: ASCII, binary little- and big-endian; vertex x/y/z of any scalar type, faces as
// `vertex_indices` (or `vertex_index`) lists, triangle strips as `tristrips` with -1 restarts. Other
// elements and properties are skipped. Every declared count is checked against the bytes present before
// anything is allocated.
#pragma once

#include <string_view>

#include "core/io/read_limits.h"
#include "core/mesh/polygon_soup.h"

namespace flatcut {

// Throws ParseError naming the header line or the body line/byte, LimitError past `limits`.
PolygonSoup read_ply(std::string_view bytes, const ReadLimits& limits = {});

}  // namespace flatcut
