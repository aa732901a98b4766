// What the intake finds wrong with an upload (Defect) and what it changed to fix it (Repair). Both name
// the elements concerned in the user's own numbering: 0-based vertex and face numbers as in the file.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace flatcut {

enum class DefectKind {
  empty_mesh,                 // no faces at all
  index_out_of_range,         // a corner names a vertex that does not exist
  non_finite_coordinate,      // NaN or infinity
  coordinate_out_of_range,    // finite but beyond what a float holds (|x| > 3.4e38)
  repeated_vertex,            // a face uses one vertex twice
  zero_area_face,             // corners collinear or coincident
  duplicate_face,             // same vertex set as an earlier face, either orientation
  duplicate_patch,            // faces spanning the same polygon as earlier faces, triangulated another way
  duplicate_vertex_position,  // used vertices at bit-identical positions (unwelded seams)
  unreferenced_vertex,        // no face uses it
  non_manifold_edge,          // more than two faces on one edge
  non_manifold_vertex,        // faces around a vertex form several fans (bowtie, pinch)
  inconsistent_orientation,   // neighbouring faces run over their shared edge the same way
  non_orientable,             // a piece has no consistent orientation (Moebius band)
};

enum class RepairKind {
  merged_vertices,             // duplicate positions welded into the first vertex at that position
  removed_unreferenced,        // vertices no remaining face uses, dropped
  dropped_degenerate,          // faces with a repeated vertex or zero area, dropped
  collapsed_zero_area,         // zero-area faces taken out by an edge collapse or a split, leaving no hole
  dropped_duplicate_faces,     // later copies of a face, dropped
  dropped_duplicate_patches,   // later copies of a patch of faces (same rim, same vertices), dropped
  split_nonmanifold_edges,     // faces on an edge with 3+ faces no longer joined there
  split_nonmanifold_vertices,  // one vertex copy per fan of faces
  reoriented_faces,            // faces turned to agree with their piece's majority orientation
  triangulated_polygons,       // polygons with more than 3 corners split into triangles
};

// Stable lower-case identifiers, as used in JSON ("non-manifold-edge", "merged_vertices").
const char* to_string(DefectKind kind);
const char* to_string(RepairKind kind);
// Whether the intake's repair mode can fix this kind of defect.
bool is_repairable(DefectKind kind);

// The elements a defect or repair concerns, in the user's numbering.
struct Elements {
  std::vector<std::uint32_t> faces;
  std::vector<std::uint32_t> vertices;
  std::vector<std::array<std::uint32_t, 2>> edges;  // as vertex pairs
};

struct Defect {
  DefectKind kind;
  std::uint64_t count = 0;  // occurrences
  Elements elements;
  std::string detail;       // names the first occurrence and its file line, when known
};

struct Repair {
  RepairKind kind;
  std::uint64_t count = 0;  // elements changed
  Elements elements;
  std::string detail;
};

}  // namespace flatcut
