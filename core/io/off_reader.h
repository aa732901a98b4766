// Strict OFF reader, ASCII and binary ("OFF BINARY", big-endian as in the Princeton/Geomview spec), with
// the optional ST, C, N and 4 header prefixes. Declared counts are checked against the bytes present
// before anything is allocated.
#pragma once

#include <string_view>

#include "core/io/read_limits.h"
#include "core/mesh/polygon_soup.h"

namespace flatcut {

// Throws ParseError ("parse-error", "truncated-file", "unsupported-format") naming the line or byte,
// LimitError past `limits`.
PolygonSoup read_off(std::string_view bytes, const ReadLimits& limits = {});

}  // namespace flatcut
