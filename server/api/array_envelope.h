// The usual JSON job body, {"mesh": {"vertices": [[x, y, z], ...], "faces": [[i, j, k], ...]}, "params": {...}},
// read in one pass straight into the polygon soup. The strict parser builds a document tree first (a
// node, and for every vertex and face an allocation, per number), which made parsing a fifth of the CPU
// a small submission costs.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string_view>

#include "core/io/read_limits.h"
#include "core/mesh/polygon_soup.h"

namespace flatcut::api {

struct ArrayEnvelope {
  PolygonSoup soup;
  std::optional<nlohmann::json> params;  // as the body gives it, if it does; checked like any other params
};

// The body's mesh and params when the body is exactly that shape and within `limits`: a JSON object
// with "mesh" (holding "vertices" and "faces" only) and optionally "params", no key twice, vertices of
// three numbers, faces of 3 to max_face_vertices whole numbers in 0 .. 2^63 - 1, params no deeper than
// the strict parser allows. nullopt for anything else, which the strict parser then reads and names.
std::optional<ArrayEnvelope> read_array_envelope(std::string_view body, const ReadLimits& limits);

}  // namespace flatcut::api
