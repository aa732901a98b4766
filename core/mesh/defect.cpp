#include "core/mesh/defect.h"

namespace flatcut {

const char* to_string(DefectKind kind) {
  switch (kind) {
    case DefectKind::empty_mesh: return "empty-mesh";
    case DefectKind::index_out_of_range: return "index-out-of-range";
    case DefectKind::non_finite_coordinate: return "non-finite-coordinate";
    case DefectKind::coordinate_out_of_range: return "coordinate-out-of-range";
    case DefectKind::repeated_vertex: return "repeated-vertex";
    case DefectKind::zero_area_face: return "zero-area-face";
    case DefectKind::duplicate_face: return "duplicate-face";
    case DefectKind::duplicate_patch: return "duplicate-patch";
    case DefectKind::duplicate_vertex_position: return "duplicate-vertex-position";
    case DefectKind::unreferenced_vertex: return "unreferenced-vertex";
    case DefectKind::non_manifold_edge: return "non-manifold-edge";
    case DefectKind::non_manifold_vertex: return "non-manifold-vertex";
    case DefectKind::inconsistent_orientation: return "inconsistent-orientation";
    case DefectKind::non_orientable: return "non-orientable";
  }
  return "unknown";
}

const char* to_string(RepairKind kind) {
  switch (kind) {
    case RepairKind::merged_vertices: return "merged_vertices";
    case RepairKind::removed_unreferenced: return "removed_unreferenced";
    case RepairKind::dropped_degenerate: return "dropped_degenerate";
    case RepairKind::collapsed_zero_area: return "collapsed_zero_area";
    case RepairKind::dropped_duplicate_faces: return "dropped_duplicate_faces";
    case RepairKind::dropped_duplicate_patches: return "dropped_duplicate_patches";
    case RepairKind::split_nonmanifold_edges: return "split_nonmanifold_edges";
    case RepairKind::split_nonmanifold_vertices: return "split_nonmanifold_vertices";
    case RepairKind::reoriented_faces: return "reoriented_faces";
    case RepairKind::triangulated_polygons: return "triangulated_polygons";
  }
  return "unknown";
}

bool is_repairable(DefectKind kind) {
  switch (kind) {
    case DefectKind::empty_mesh:
    case DefectKind::index_out_of_range:
    case DefectKind::non_finite_coordinate:
    case DefectKind::coordinate_out_of_range:
    case DefectKind::non_orientable: return false;
    default: return true;
  }
}

}  // namespace flatcut
