// Strict STL reader, ASCII and binary. Binary and ASCII are told apart by the binary size formula
// (84 + 50·n bytes), not by the "solid" prefix, which many binary writers also emit. STL is a triangle
// soup: every facet gets three vertices of its own, and the intake welds them.
#pragma once

#include <string_view>

#include "core/io/read_limits.h"
#include "core/mesh/polygon_soup.h"

namespace flatcut {

// Throws ParseError ("truncated-file" with expected and actual sizes for a short binary file),
// LimitError past `limits`.
PolygonSoup read_stl(std::string_view bytes, const ReadLimits& limits = {});

}  // namespace flatcut
