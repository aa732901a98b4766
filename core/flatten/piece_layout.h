// One piece of the opened mesh as the flattening's steps work on it: its vertices numbered locally in
// the order the placement reaches them, its faces in those numbers, their 3D shapes, and the piece's
// current 2D layout. Every step (placement.h, tutte_embedding.h, unfolding.h, spring_relaxation.h,
// flip_removal.h) reads and moves this layout; spring_flattening.cpp runs them in order.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/cut/open_along_seams.h"
#include "core/mesh/vector_math.h"
#include "core/numerics/planar_solver.h"
#include "core/platform/huge_pages.h"

namespace flatcut::flattening {

// In the maps from vertices to unknowns: a vertex held where it is.
constexpr std::uint32_t held = std::numeric_limits<std::uint32_t>::max();

// A large piece's systems' entries take hundreds of megabytes, written once as they are allocated: in
// huge pages (huge_pages.h).
using Entries = HugePageVector<PlanarSolver::Entry>;

// Adds weight w on the edge between unknowns i and j to a graph Laplacian; a held end adds nothing
// (its side belongs to the right-hand side).
void add_edge(Entries& entries, std::uint32_t i, std::uint32_t j, double w);

// The point at distances (from_a, from_b) from a and b, on the left of a->b (counter-clockwise).
Vec2 apex_left_of(const Vec2& a, const Vec2& b, double from_a, double from_b);

// Relaxations that keep orientation also keep each triangle's 2D area above this share of its 3D area.
// The spring energy does not see areas: bounded by orientation alone, its steps crushed triangles to
// slivers at the edge of folds (docs/decisions.md, "min_area_ratio").
constexpr double min_area_ratio = 0.1;

// The placement's order of the piece's faces, each with its halfedge of the edge it is placed across
// (none for the seed face): breadth first across uncut edges from the face deepest inside the piece.
struct Placement {
  std::uint32_t face;
  OpenMesh::HalfedgeHandle across;
};

class PieceLayout {
 public:
  // faces: the piece's faces (ids of opened faces). Numbers the vertices in the placement's order: the
  // seed face's corners 0, 1, 2, then each face's new corner, so that the placed vertices are always
  // the first ones and the vertex every relaxation pins (0) is placed first.
  PieceLayout(const OpenedMesh& opened, std::span<const Vec3> positions, const std::vector<std::uint32_t>& faces);

  const OpenedMesh& opened() const { return opened_; }
  const std::vector<std::uint32_t>& piece_faces() const { return piece_faces_; }
  const std::vector<Placement>& placement() const { return placement_; }
  std::size_t vertex_count() const { return global_.size(); }

  // Local id of an opened vertex of the piece, and its 3D position.
  std::uint32_t local(std::uint32_t opened_vertex) const { return local_[opened_vertex]; }
  const Vec3& position(std::uint32_t opened_vertex) const { return positions_[opened_vertex]; }
  // The 3D position of local vertex v.
  const Vec3& local_position(std::uint32_t v) const { return positions_[global_[v]]; }

  // The layout, per local vertex, and the faces in local ids with their 3D areas.
  std::vector<Vec2> uv;
  const std::vector<std::array<std::uint32_t, 3>>& faces() const { return faces_; }
  // The boundary loop in local ids.
  std::vector<std::uint32_t> local_boundary_loop() const;
  const std::vector<double>& rest_areas() const { return rest_area_; }

  // Which opened faces are placed, in the order they were: the springs cover just those.
  void mark_placed(std::uint32_t face);
  bool is_placed(std::uint32_t face) const { return in_placed_[face]; }
  const std::vector<std::uint32_t>& placed_order() const { return placed_order_; }

  // The piece's part of `layout` (per opened vertex) as the layout, every face counted as placed;
  // put_layout() the other way.
  void take_layout(std::span<const Vec2> layout);
  void put_layout(std::vector<Vec2>& layout) const;

  // Each face's 3D triangle laid flat, counter-clockwise, corners in the face's order.
  std::vector<std::array<Vec2, 3>> rest_triangles() const;
  // The piece's boundary loop (a disk has one), as opened vertex ids in the order it runs.
  std::vector<std::uint32_t> boundary_loop() const;

  double signed_area(const std::vector<Vec2>& layout, const std::array<std::uint32_t, 3>& face) const {
    return 0.5 * doubled_signed_area(layout[face[0]], layout[face[1]], layout[face[2]]);
  }
  bool any_flipped(const std::vector<Vec2>& layout) const;
  // Whether going from the current layout (no flipped triangle) to `trial` keeps every triangle's 2D
  // area above min_area_ratio of its 3D area, or, for one already below, from shrinking further.
  bool keeps_shapes(const std::vector<Vec2>& trial) const;
  // From now on keeps_shapes() also refuses a layout whose outline crosses or touches itself.
  void keep_outline_simple();
  // Shortens the step from the current layout to `trial` until it keeps every triangle's shape; false
  // if even a millionth of it would not.
  bool step_keeping_shapes(std::vector<Vec2>& trial) const;

 private:
  std::uint32_t deepest_face() const;
  void order_placement();
  void number_vertices();

  const OpenedMesh& opened_;
  std::span<const Vec3> positions_;
  const std::vector<std::uint32_t>& piece_faces_;
  std::vector<Placement> placement_;
  // Opened vertex -> local id, unnumbered off the piece. An array over all opened vertices, not a hash
  // map: on a large piece the set-up is a measurable part of the job (docs/benchmarks.md).
  static constexpr std::uint32_t unnumbered = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> local_;
  std::vector<std::uint32_t> global_;                 // local id -> opened vertex
  std::vector<std::array<std::uint32_t, 3>> faces_;  // the piece's faces in local ids
  std::vector<double> rest_area_;                    // per local face, its 3D area
  std::vector<bool> in_placed_;                      // per opened face
  std::vector<std::uint32_t> placed_order_;          // faces of the piece in the order they were placed
  std::vector<std::uint32_t> simple_outline_;        // keep_outline_simple()'s loop, local ids; empty: not asked
};

}  // namespace flatcut::flattening
