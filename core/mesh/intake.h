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

// Whether vertices stored at the same position become one vertex.
enum class WeldMode {
  exact,  // used vertices at bit-identical positions are welded (an STL is read this way whatever is set)
  off,    // every stored vertex stays a vertex of its own; coincident ones are only counted
};

const char* to_string(WeldMode mode);
std::optional<WeldMode> parse_weld_mode(std::string_view name);

struct IntakeOptions {
  IntakeMode mode = IntakeMode::repair;
  // exact: what every earlier release did. off: for a mesh that is manifold and consistently oriented
  // as stored, whose coincident vertices welding would damage (a closed surface with a vertex stored
  // twice gains a 4-face edge; a body mesh loses faces as duplicates).
  WeldMode weld = WeldMode::exact;
  // A triangle whose doubled area is at most this times the squared bounding-box diagonal counts as zero
  // area: it is rounding noise on collinear corners, not a real (if thin) triangle.
  double zero_area_tolerance = 1e-14;
  // Caps on the cleaned mesh (after triangulation and splitting); a reader's caps bound the file.
  ReadLimits limits = {};
};

struct IntakeReport {
  std::uint64_t input_vertices = 0;  // as in the file
  std::uint64_t input_faces = 0;     // polygons as in the file
  std::vector<Defect> defects;       // every defect found, repaired or not
  std::vector<Repair> repairs;       // every change made (empty in strict mode)
  std::vector<SkippedStatement> skipped_statements;  // the reader's, as in the soup
  std::uint64_t coincident_vertices_kept = 0;        // weld off: used vertices left apart at another's position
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
