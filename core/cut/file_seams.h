// The seams a file carries (the `seams_from` parameter): the boundaries of its texture charts (an
// OBJ's `vt`) or of its groups (OBJ `o`, `g`, `usemtl`), as garment exporters mark their panels. They
// are cut as the user's own seams are (given_seams.h), reason `file`.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "core/cut/given_seams.h"
#include "core/mesh/mesh_graph.h"
#include "core/mesh/polygon_soup.h"
#include "core/mesh/surface_mesh.h"

namespace flatcut {

enum class SeamsFrom {
  none,    // the file's panels are not read
  uv,      // an edge whose two faces give an end different texture vertices is a chart's boundary
  groups,  // an edge between faces of different o, g or usemtl names
  result,  // not the file's: an earlier result's seams (earlier_seams.h, CutJobOptions::earlier)
};

const char* to_string(SeamsFrom from);
std::optional<SeamsFrom> parse_seams_from(std::string_view name);  // to_string's names

// The interior mesh edges on the file's panel boundaries, chained into paths from junction to junction
// (or end; a closed loop ends where it starts), each marked from_file. Empty for SeamsFrom::none and
// SeamsFrom::result.
// Throws Error(invalid_parameter) when the file has nothing to read them from: no corner that names a
// `vt` (uv), no group statement (groups).
std::vector<PlacedSeam> file_seams(const PolygonSoup& soup, const SurfaceMesh& mesh, const MeshGraph& graph, SeamsFrom from);

}  // namespace flatcut
