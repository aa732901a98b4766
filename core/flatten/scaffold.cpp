#include "core/flatten/scaffold.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_criteria_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesher_no_edge_refinement_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <limits>

namespace flatcut {
namespace {

// A triangulation vertex's id: the piece's vertex, or the scaffold's own (numbered once meshed).
struct VertexId {
  std::uint32_t value = std::numeric_limits<std::uint32_t>::max();
};

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<VertexId, Kernel>;
using FaceBase = CGAL::Delaunay_mesh_face_base_2<Kernel>;
using Structure = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// Constraints that cross are refused (an exception), not split at a new vertex: a crossing outline has
// no scaffold.
using Triangulation = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Structure, CGAL::No_constraint_intersection_tag>;
// Shape bound 0.125: no angle under about 20.7 degrees where the outline's edges allow it (Triangle's
// "q", which Jiang et al. use), no size bound.
using Criteria = CGAL::Delaunay_mesh_criteria_2<Triangulation>;
using Mesher = CGAL::Delaunay_mesher_no_edge_refinement_2<Triangulation, Criteria>;

// Inserts the outline's vertices and edges; false if two vertices coincide or two edges cross or touch.
bool insert_outline(Triangulation& triangulation, std::span<const Vec2> uv, std::span<const std::uint32_t> outline) {
  std::vector<Triangulation::Vertex_handle> handles;
  handles.reserve(outline.size());
  try {
    for (std::uint32_t v : outline) {
      const auto handle = triangulation.insert(Kernel::Point_2(uv[v][0], uv[v][1]));
      if (triangulation.number_of_vertices() != handles.size() + 1) return false;
      handle->info().value = v;
      handles.push_back(handle);
    }
    for (std::size_t i = 0; i < handles.size(); ++i) triangulation.insert_constraint(handles[i], handles[(i + 1) % handles.size()]);
  } catch (const Triangulation::Intersection_of_constraints_exception&) {
    return false;
  }
  return true;
}

}  // namespace

bool outline_is_simple(std::span<const Vec2> uv, std::span<const std::uint32_t> outline) {
  Triangulation triangulation;
  return outline.size() >= 3 && insert_outline(triangulation, uv, outline);
}

std::optional<Scaffold> scaffold_around(std::span<const Vec2> uv, std::span<const std::uint32_t> outline, const Vec2& inside) {
  if (outline.size() < 3) return std::nullopt;
  double low_x = std::numeric_limits<double>::infinity(), low_y = low_x, high_x = -low_x, high_y = -low_x;
  for (std::uint32_t v : outline) {
    low_x = std::min(low_x, uv[v][0]);
    low_y = std::min(low_y, uv[v][1]);
    high_x = std::max(high_x, uv[v][0]);
    high_y = std::max(high_y, uv[v][1]);
  }
  // The frame: the outline's box scaled three times about its centre.
  const double mid_x = 0.5 * (low_x + high_x), mid_y = 0.5 * (low_y + high_y);
  const double half = 1.5 * std::max(high_x - low_x, high_y - low_y);
  const std::array<Vec2, 4> corners = {Vec2{mid_x - half, mid_y - half}, Vec2{mid_x + half, mid_y - half}, Vec2{mid_x + half, mid_y + half},
                                       Vec2{mid_x - half, mid_y + half}};
  constexpr int frame_points_per_side = 5;
  std::vector<Vec2> frame;
  for (std::size_t side = 0; side < 4; ++side) {
    const Vec2 &from = corners[side], &to = corners[(side + 1) % 4];
    for (int i = 0; i < frame_points_per_side; ++i) {
      const double t = static_cast<double>(i) / frame_points_per_side;
      frame.push_back({from[0] + t * (to[0] - from[0]), from[1] + t * (to[1] - from[1])});
    }
  }

  Triangulation triangulation;
  if (!insert_outline(triangulation, uv, outline)) return std::nullopt;
  try {
    // The frame is constrained too: the mesher's domain is bounded by constraints.
    std::vector<Triangulation::Vertex_handle> frame_handles;
    for (const Vec2& p : frame) frame_handles.push_back(triangulation.insert(Kernel::Point_2(p[0], p[1])));
    if (triangulation.number_of_vertices() != outline.size() + frame.size()) return std::nullopt;
    for (std::size_t i = 0; i < frame_handles.size(); ++i) {
      triangulation.insert_constraint(frame_handles[i], frame_handles[(i + 1) % frame_handles.size()]);
    }
    // The free space is meshed; the region holding `inside` (the piece) is left out.
    Mesher mesher(triangulation, Criteria(0.125));
    const std::array<Kernel::Point_2, 1> seeds = {Kernel::Point_2(inside[0], inside[1])};
    mesher.set_seeds(seeds.begin(), seeds.end(), false);
    mesher.refine_mesh();
  } catch (const Triangulation::Intersection_of_constraints_exception&) {
    return std::nullopt;
  }

  // Numbering: the Steiner points the mesher added, then the frame.
  Scaffold scaffold;
  const auto first_own = static_cast<std::uint32_t>(uv.size());
  for (auto v = triangulation.finite_vertices_begin(); v != triangulation.finite_vertices_end(); ++v) {
    if (v->info().value != VertexId{}.value) continue;
    const Kernel::Point_2& p = v->point();
    const bool on_frame = std::any_of(frame.begin(), frame.end(), [&](const Vec2& f) { return f[0] == p.x() && f[1] == p.y(); });
    if (on_frame) continue;
    v->info().value = first_own + static_cast<std::uint32_t>(scaffold.points.size());
    scaffold.points.push_back({p.x(), p.y()});
  }
  scaffold.steiner_points = scaffold.points.size();
  for (auto v = triangulation.finite_vertices_begin(); v != triangulation.finite_vertices_end(); ++v) {
    if (v->info().value != VertexId{}.value) continue;
    v->info().value = first_own + static_cast<std::uint32_t>(scaffold.points.size());
    scaffold.points.push_back({v->point().x(), v->point().y()});
  }
  for (auto face = triangulation.finite_faces_begin(); face != triangulation.finite_faces_end(); ++face) {
    if (!face->is_in_domain()) continue;
    // CGAL's faces are counter-clockwise.
    scaffold.faces.push_back({face->vertex(0)->info().value, face->vertex(1)->info().value, face->vertex(2)->info().value});
  }
  return scaffold;
}

}  // namespace flatcut
