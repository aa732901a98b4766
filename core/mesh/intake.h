// Intake: polygon soup in, cleaned SurfaceMesh out. Validates, repairs what can safely be repaired,
// builds the OpenMesh topology and labels the connected pieces. Every finding names the elements in the
// user's numbering; every change is reported.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "core/errors.h"
#include "core/io/read_limits.h"
#include "core/mesh/defect.h"
#include "core/mesh/polygon_soup.h"
#include "core/mesh/surface_mesh.h"

namespace flatcut {

enum class IntakeMode {
  strict,  // any defect refuses the mesh, with the full list
  repair,  // fix what can be fixed safely, report each repair; refuse only what cannot be fixed
};

// Whether vertices stored at the same position become one vertex (core/mesh/intake_weld.cpp).
enum class WeldMode {
  // "auto": coincident vertices on the boundary are welded where that repairs, joining boundary edges
  // in pairs into interior edges, with no non-manifold edge or vertex, collapsed or duplicate face, or
  // non-orientable piece made; the rest (vertices inside the surface, welds that would harm) stay apart
  // and are counted (coincident_vertices_kept). A mesh that is fine as stored is left as stored.
  automatic,
  tolerance,  // as auto, with positions within weld_tolerance of each other counting as coincident
  exact,      // every used vertex at a bit-identical position welded, whatever it makes (an STL is read so)
  off,        // every stored vertex stays a vertex of its own; coincident ones are only counted
};

const char* to_string(WeldMode mode);
std::optional<WeldMode> parse_weld_mode(std::string_view name);

struct IntakeOptions {
  IntakeMode mode = IntakeMode::repair;
  WeldMode weld = WeldMode::automatic;
  // weld=tolerance: the largest distance between vertices that count as coincident, as a share of the
  // bounding box's diagonal.
  double weld_tolerance = 1e-6;
  // A triangle whose doubled area is at most this times the squared bounding-box diagonal counts as zero
  // area: it is rounding noise on collinear corners, not a real (if thin) triangle.
  double zero_area_tolerance = 1e-14;
  // Caps on the cleaned mesh (after triangulation and splitting); a reader's caps bound the file.
  ReadLimits limits = {};
  // At an edge of three or more faces, pair first the faces whose corners there name the same
  // texture vertices (the file's own texture chart continues across the edge), so that each chart
  // stays whole where it can (seams_from=uv). Off: by their dihedral angles alone.
  bool pair_by_texture = false;
};

struct IntakeReport {
  std::uint64_t input_vertices = 0;  // as in the file
  std::uint64_t input_faces = 0;     // polygons as in the file
  std::vector<Defect> defects;       // every defect found, repaired or not
  std::vector<Repair> repairs;       // every change made (empty in strict mode)
  std::vector<SkippedStatement> skipped_statements;  // the reader's, as in the soup
  // Used vertices left apart at another's position (weld auto, tolerance or off): per cluster of
  // coincident vertices, its vertices after welding but one.
  std::uint64_t coincident_vertices_kept = 0;
};

struct IntakeResult {
  SurfaceMesh mesh;
  IntakeReport report;
};

// Thrown when the mesh is refused: unrepairable defects, or any defect in strict mode. Code
// "invalid-mesh" ("empty-mesh" when there is no face); defects() lists everything found.
class InvalidMeshError : public MeshError {
 public:
  InvalidMeshError(ErrorCode code, const std::string& message, std::vector<Defect> defects)
      : MeshError(code, message), defects_(std::move(defects)) {}
  const std::vector<Defect>& defects() const noexcept { return defects_; }

 private:
  std::vector<Defect> defects_;
};

// Validates and cleans `soup`, then builds the mesh. Throws InvalidMeshError as described above, and
// LimitError when the cleaned mesh exceeds options.limits.
IntakeResult build_mesh(const PolygonSoup& soup, const IntakeOptions& options = {});

}  // namespace flatcut
