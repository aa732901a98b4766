#include "core/mesh/intake.h"

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>

#include "core/mesh/component_summary.h"
#include "core/mesh/intake_steps.h"
#include "core/mesh/union_find.h"
#include "core/mesh/vector_math.h"

namespace flatcut {

const char* to_string(WeldMode mode) {
  switch (mode) {
    case WeldMode::automatic: return "auto";
    case WeldMode::tolerance: return "tolerance";
    case WeldMode::exact: return "exact";
    case WeldMode::off: return "off";
  }
  return "auto";
}

std::optional<WeldMode> parse_weld_mode(std::string_view name) {
  for (WeldMode mode : {WeldMode::automatic, WeldMode::tolerance, WeldMode::exact, WeldMode::off}) {
    if (name == to_string(mode)) return mode;
  }
  return std::nullopt;
}
namespace intake_steps {

EdgeTable build_edge_table(const std::vector<Triangle>& triangles, std::size_t vertex_count) {
  const auto halfedge_count = static_cast<std::uint32_t>(3 * triangles.size());
  // Counting sort of halfedges by their smaller endpoint, each as one key (larger endpoint, halfedge)
  // so that sorting a bucket orders it by edge and the table needs no second look at the triangles.
  std::vector<std::uint32_t> bucket_start(vertex_count + 1, 0);
  for (std::uint32_t h = 0; h < halfedge_count; ++h) {
    ++bucket_start[std::min(halfedge_from(triangles, h), halfedge_to(triangles, h)) + 1];
  }
  std::partial_sum(bucket_start.begin(), bucket_start.end(), bucket_start.begin());
  std::vector<std::uint64_t> keys(halfedge_count);
  for (std::uint32_t h = 0; h < halfedge_count; ++h) {
    const std::uint32_t from = halfedge_from(triangles, h), to = halfedge_to(triangles, h);
    keys[bucket_start[std::min(from, to)]++] = std::uint64_t{std::max(from, to)} << 32 | h;
  }
  // Each bucket_start[v] now holds the end of bucket v, that is the start of bucket v + 1.
  EdgeTable table;
  table.halfedges.resize(halfedge_count);
  table.halfedge_edge.resize(halfedge_count);
  table.offsets.reserve(halfedge_count / 2 + 2);
  table.ends.reserve(halfedge_count / 2 + 1);
  std::uint32_t begin = 0;
  for (std::size_t vertex = 0; vertex < vertex_count; ++vertex) {
    const std::uint32_t end = bucket_start[vertex];
    // Buckets hold a vertex's few edges; sorting keeps a hub vertex of a huge fan at k·log k.
    std::sort(keys.begin() + begin, keys.begin() + end);
    for (std::uint32_t i = begin; i < end;) {
      const auto other = static_cast<std::uint32_t>(keys[i] >> 32);
      const auto edge = static_cast<std::uint32_t>(table.ends.size());
      table.ends.push_back({static_cast<std::uint32_t>(vertex), other});
      table.offsets.push_back(i);
      for (; i < end && static_cast<std::uint32_t>(keys[i] >> 32) == other; ++i) {
        const auto h = static_cast<std::uint32_t>(keys[i]);
        table.halfedges[i] = h;
        table.halfedge_edge[h] = edge;
      }
    }
    begin = end;
  }
  table.offsets.push_back(halfedge_count);
  return table;
}

CornersByVertex group_corners_by_vertex(const std::vector<Triangle>& triangles, std::size_t vertex_count) {
  const auto corner_count = static_cast<std::uint32_t>(3 * triangles.size());
  CornersByVertex grouped;
  grouped.start.assign(vertex_count + 1, 0);
  for (std::uint32_t c = 0; c < corner_count; ++c) ++grouped.start[triangles[c / 3][c % 3] + 1];
  std::partial_sum(grouped.start.begin(), grouped.start.end(), grouped.start.begin());
  grouped.corners.resize(corner_count);
  std::vector<std::uint32_t> fill(grouped.start.begin(), grouped.start.end() - 1);
  for (std::uint32_t c = 0; c < corner_count; ++c) grouped.corners[fill[triangles[c / 3][c % 3]]++] = c;
  return grouped;
}

std::string join_summary(const std::vector<Defect>& defects) {
  std::string message = "mesh refused: ";
  for (std::size_t i = 0; i < defects.size(); ++i) {
    if (i > 0) message += "; ";
    message += defects[i].detail;
    if (defects[i].count > 1) message += " (" + std::to_string(defects[i].count) + " in all)";
  }
  return message;
}

void Intake::run() {
  report_.input_vertices = soup_.vertex_count();
  report_.input_faces = soup_.polygon_count();
  report_.skipped_statements = soup_.skipped_statements;
  check_indices_and_coordinates();
  triangulate();
  weld_duplicate_positions();
  collapse_zero_area_faces();
  count_coincident_vertices_kept();
  drop_degenerate_triangles();
  edges_ = build_edge_table(triangles_, soup_.vertex_count());
  drop_duplicate_triangles();
  drop_duplicate_patches();
  find_non_manifold_edges();
  orient_and_label_components();
  split_fans_and_compact();
  refuse_if(options_.mode == IntakeMode::strict && !report_.defects.empty());
  build_topology();
  mesh_.components = summarise_components(mesh_.topology, mesh_.face_component, component_count_);
  if (options_.mode == IntakeMode::strict) report_.repairs.clear();
}

void Intake::check_indices_and_coordinates() {
  const std::size_t vertex_count = soup_.vertex_count();
  if (soup_.polygon_count() == 0) {
    Defect empty{DefectKind::empty_mesh, 1, {},
                 "the mesh has no faces (" + std::to_string(vertex_count) + " vertices)"};
    throw InvalidMeshError(ErrorCode::empty_mesh, empty.detail, {empty});
  }
  check_vertex_limit(vertex_count, options_.limits, "the mesh");
  check_face_limit(soup_.polygon_count(), options_.limits, "the mesh");

  Defect out_of_range{DefectKind::index_out_of_range, 0, {}, {}};
  referenced_.assign(vertex_count, false);
  for (std::uint32_t p = 0; p < soup_.polygon_count(); ++p) {
    for (std::int64_t corner : soup_.polygon(p)) {
      if (corner >= 0 && static_cast<std::uint64_t>(corner) < vertex_count) {
        referenced_[static_cast<std::size_t>(corner)] = true;
        continue;
      }
      if (out_of_range.count++ == 0) {
        // OBJ users count from 1; quote the index as they wrote it.
        const bool one_based = soup_.format == MeshFormat::obj;
        out_of_range.detail = face_name(p) + ": vertex index " +
                              std::to_string(one_based ? corner + 1 : corner) + " is out of range; the mesh has " +
                              std::to_string(vertex_count) + " vertices (" + (one_based ? "1" : "0") + " to " +
                              std::to_string(one_based ? vertex_count : vertex_count - 1) + ")";
      }
      if (out_of_range.elements.faces.empty() || out_of_range.elements.faces.back() != p) {
        out_of_range.elements.faces.push_back(p);
      }
    }
  }
  add_defect(std::move(out_of_range));

  Defect non_finite{DefectKind::non_finite_coordinate, 0, {}, {}};
  Defect too_large{DefectKind::coordinate_out_of_range, 0, {}, {}};
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    const Vec3& p = soup_.positions[v];
    const bool finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    if (!finite) {
      if (non_finite.count++ == 0) non_finite.detail = vertex_name(v) + " has a NaN or infinite coordinate";
      non_finite.elements.vertices.push_back(v);
      continue;
    }
    const double largest = std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
    if (largest > static_cast<double>(FLT_MAX)) {
      if (too_large.count++ == 0) {
        too_large.detail = vertex_name(v) + " has a coordinate of magnitude " + std::to_string(largest) +
                           ", beyond the single-precision range (3.4e38)";
      }
      too_large.elements.vertices.push_back(v);
    }
  }
  add_defect(std::move(non_finite));
  add_defect(std::move(too_large));
  refuse_if(false);
  used_low_ = {DBL_MAX, DBL_MAX, DBL_MAX};
  used_high_ = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    if (!referenced_[v]) continue;
    for (std::size_t axis = 0; axis < 3; ++axis) {
      used_low_[axis] = std::min(used_low_[axis], position(v)[axis]);
      used_high_[axis] = std::max(used_high_[axis], position(v)[axis]);
    }
  }
  const double diagonal = norm(minus(used_high_, used_low_));
  zero_area_limit_ = options_.zero_area_tolerance * diagonal * diagonal;
}

void Intake::add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t source) {
  triangles_.push_back({a, b, c});
  triangle_source_.push_back(source);
}

// Quads are split along the diagonal whose two triangles agree with the quad's normal (the shorter one
// when both do); larger polygons are fanned from their first corner, which is linear in their size and
// exact for the convex polygons that meshes carry.
void Intake::triangulate() {
  Defect repeated{DefectKind::repeated_vertex, 0, {}, {}};
  Elements split;
  std::uint64_t split_count = 0;
  triangles_.reserve(soup_.polygon_count());
  triangle_source_.reserve(soup_.polygon_count());
  std::vector<std::int64_t> sorted;
  for (std::uint32_t p = 0; p < soup_.polygon_count(); ++p) {
    auto polygon = soup_.polygon(p);
    sorted.assign(polygon.begin(), polygon.end());
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      if (repeated.count++ == 0) {
        repeated.detail = face_name(p) + " uses vertex " + std::to_string(*std::adjacent_find(sorted.begin(), sorted.end())) + " twice";
      }
      repeated.elements.faces.push_back(p);
      dropped_degenerate_.faces.push_back(p);
      continue;
    }
    auto corner = [&](std::size_t i) { return static_cast<std::uint32_t>(polygon[i]); };
    if (polygon.size() == 3) {
      add_triangle(corner(0), corner(1), corner(2), p);
      continue;
    }
    ++split_count;
    split.faces.push_back(p);
    if (polygon.size() == 4) {
      add_quad(corner(0), corner(1), corner(2), corner(3), p);
      continue;
    }
    for (std::size_t i = 1; i + 1 < polygon.size(); ++i) add_triangle(corner(0), corner(i), corner(i + 1), p);
  }
  check_face_limit(triangles_.size(), options_.limits, "the triangulated mesh");
  add_defect(std::move(repeated));
  add_repair(RepairKind::triangulated_polygons, std::move(split), split_count,
             std::to_string(split_count) + " polygons with more than 3 corners split into triangles");
}

void Intake::add_quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d, std::uint32_t source) {
  const Vec3 normal = cross(minus(position(c), position(a)), minus(position(d), position(b)));
  auto agrees = [&](std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    return dot(cross(minus(position(y), position(x)), minus(position(z), position(x))), normal) > 0.0;
  };
  const bool diagonal_ac = agrees(a, b, c) && agrees(a, c, d);
  const bool diagonal_bd = agrees(a, b, d) && agrees(b, c, d);
  const bool ac_shorter = norm(minus(position(c), position(a))) <= norm(minus(position(d), position(b)));
  if (diagonal_ac && (!diagonal_bd || ac_shorter)) {
    add_triangle(a, b, c, source);
    add_triangle(a, c, d, source);
  } else if (diagonal_bd) {
    add_triangle(a, b, d, source);
    add_triangle(b, c, d, source);
  } else {
    add_triangle(a, b, c, source);
    add_triangle(a, c, d, source);
  }
}

void Intake::drop_degenerate_triangles() {
  Defect zero_area = std::move(zero_area_collapsed_);
  std::size_t kept = 0;
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const Triangle& tri = triangles_[t];
    if (is_degenerate(tri)) {
      const bool coincident = tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2];
      const std::uint32_t source = triangle_source_[t];
      if (zero_area.count++ == 0) {
        zero_area.detail = face_name(source) + (coincident ? " has coincident corners" : " has zero area");
      }
      zero_area.elements.faces.push_back(source);
      dropped_degenerate_.faces.push_back(source);
      continue;
    }
    triangles_[kept] = tri;
    triangle_source_[kept] = triangle_source_[t];
    ++kept;
  }
  triangles_.resize(kept);
  triangle_source_.resize(kept);
  // A face split by a cap's collapse can be found again through its halves: each face once.
  auto& zero_faces = zero_area.elements.faces;
  std::sort(zero_faces.begin(), zero_faces.end());
  zero_faces.erase(std::unique(zero_faces.begin(), zero_faces.end()), zero_faces.end());
  zero_area.count = zero_faces.size();
  add_defect(std::move(zero_area));
  const auto count = dropped_degenerate_.faces.size();
  add_repair(RepairKind::dropped_degenerate, std::move(dropped_degenerate_), count,
             std::to_string(count) + " faces with a repeated vertex or zero area dropped");
  if (triangles_.empty()) {
    add_defect({DefectKind::empty_mesh, 1, {}, "no face is left once degenerate faces are dropped"});
    throw InvalidMeshError(ErrorCode::empty_mesh, join_summary(report_.defects), report_.defects);
  }
}

// Two triangles on one edge with the same opposite vertex have the same vertex set.
void Intake::drop_duplicate_triangles() {
  std::vector<bool> duplicate(triangles_.size(), false);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> by_opposite;  // (opposite vertex, triangle)
  for (std::uint32_t e = 0; e + 1 < edges_.offsets.size(); ++e) {
    if (edges_.face_count(e) < 2) continue;
    if (edges_.face_count(e) == 2) {
      const std::uint32_t first = edges_.halfedges[edges_.offsets[e]], second = edges_.halfedges[edges_.offsets[e] + 1];
      if (opposite_corner(first) == opposite_corner(second)) duplicate[std::max(first, second) / 3] = true;
      continue;
    }
    by_opposite.clear();
    for (std::uint32_t i = edges_.offsets[e]; i < edges_.offsets[e + 1]; ++i) {
      by_opposite.emplace_back(opposite_corner(edges_.halfedges[i]), edges_.halfedges[i] / 3);
    }
    std::sort(by_opposite.begin(), by_opposite.end());
    for (std::size_t i = 1; i < by_opposite.size(); ++i) {
      if (by_opposite[i].first == by_opposite[i - 1].first) duplicate[by_opposite[i].second] = true;
    }
  }
  Defect duplicates{DefectKind::duplicate_face, 0, {}, {}};
  std::size_t kept = 0;
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    if (duplicate[t]) {
      if (duplicates.count++ == 0) {
        duplicates.detail = face_name(triangle_source_[t]) + " repeats the vertices of an earlier face";
      }
      duplicates.elements.faces.push_back(triangle_source_[t]);
      continue;
    }
    triangles_[kept] = triangles_[t];
    triangle_source_[kept] = triangle_source_[t];
    ++kept;
  }
  if (duplicates.count == 0) return;
  triangles_.resize(kept);
  triangle_source_.resize(kept);
  const auto count = duplicates.count;
  Elements dropped = duplicates.elements;
  add_defect(std::move(duplicates));
  add_repair(RepairKind::dropped_duplicate_faces, std::move(dropped), count,
             std::to_string(count) + " duplicate faces dropped");
  edges_ = build_edge_table(triangles_, soup_.vertex_count());
}

void Intake::drop_duplicate_patches() {
  const auto triangle_count = static_cast<std::uint32_t>(triangles_.size());
  const auto edge_count = static_cast<std::uint32_t>(edges_.ends.size());
  if (!edges_.any_shared_edge()) return;
  UnionFind patches = face_patches();
  // A patch can only repeat another if its rim lies on edges of three or more faces.
  std::vector<bool> candidate(triangle_count, false);
  for (std::uint32_t e = 0; e < edge_count; ++e) {
    if (edges_.face_count(e) <= 2) continue;
    for (std::uint32_t i = edges_.offsets[e]; i < edges_.offsets[e + 1]; ++i) candidate[patches.find(edges_.halfedges[i] / 3)] = true;
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> faces_by_patch;  // (patch, face), sorted
  for (std::uint32_t t = 0; t < triangle_count; ++t) {
    const std::uint32_t patch = patches.find(t);
    if (candidate[patch]) faces_by_patch.emplace_back(patch, t);
  }
  std::sort(faces_by_patch.begin(), faces_by_patch.end());
  struct Patch {
    std::size_t begin, end;            // its faces in faces_by_patch
    std::vector<std::uint32_t> rim;    // sorted edges with other than two faces
    std::vector<std::uint32_t> corners;  // sorted vertices
  };
  std::vector<Patch> candidates;
  for (std::size_t begin = 0; begin < faces_by_patch.size();) {
    std::size_t end = begin;
    Patch patch{begin, 0, {}, {}};
    for (; end < faces_by_patch.size() && faces_by_patch[end].first == faces_by_patch[begin].first; ++end) {
      const std::uint32_t t = faces_by_patch[end].second;
      for (std::uint32_t k = 0; k < 3; ++k) {
        const std::uint32_t e = edges_.halfedge_edge[3 * t + k];
        if (edges_.face_count(e) != 2) patch.rim.push_back(e);
        patch.corners.push_back(triangles_[t][k]);
      }
    }
    patch.end = end;
    for (auto* list : {&patch.rim, &patch.corners}) {
      std::sort(list->begin(), list->end());
      list->erase(std::unique(list->begin(), list->end()), list->end());
    }
    candidates.push_back(std::move(patch));
    begin = end;
  }
  // Within a group of equal rims and vertices, the patch holding the earliest face is kept.
  std::sort(candidates.begin(), candidates.end(), [&](const Patch& a, const Patch& b) {
    return std::tie(a.rim, a.corners, faces_by_patch[a.begin].second) <
           std::tie(b.rim, b.corners, faces_by_patch[b.begin].second);
  });
  std::vector<bool> duplicate(triangle_count, false);
  Defect duplicates{DefectKind::duplicate_patch, 0, {}, {}};
  for (std::size_t i = 1, first_kept = 0; i < candidates.size(); ++i) {
    const Patch& repeat = candidates[i];
    if (repeat.rim.empty() || repeat.rim != candidates[first_kept].rim || repeat.corners != candidates[first_kept].corners) {
      first_kept = i;  // the first of the next group
      continue;
    }
    if (duplicates.count++ == 0) {
      const auto faces = repeat.end - repeat.begin;
      duplicates.detail = face_name(triangle_source_[faces_by_patch[repeat.begin].second]) +
                          (faces > 1 ? " and " + std::to_string(faces - 1) + (faces == 2 ? " face" : " faces") + " joined to it" : std::string()) +
                          (faces > 1 ? " span" : " spans") + " the same polygon as " +
                          face_name(triangle_source_[faces_by_patch[candidates[first_kept].begin].second]) +
                          ", triangulated another way";
    }
    for (std::size_t j = repeat.begin; j < repeat.end; ++j) duplicate[faces_by_patch[j].second] = true;
  }
  if (duplicates.count == 0) return;
  Elements dropped;
  std::size_t kept = 0;
  for (std::uint32_t t = 0; t < triangle_count; ++t) {
    if (duplicate[t]) {
      if (dropped.faces.empty() || dropped.faces.back() != triangle_source_[t]) dropped.faces.push_back(triangle_source_[t]);
      continue;
    }
    triangles_[kept] = triangles_[t];
    triangle_source_[kept] = triangle_source_[t];
    ++kept;
  }
  triangles_.resize(kept);
  triangle_source_.resize(kept);
  duplicates.elements = dropped;
  const auto patch_count = duplicates.count;
  const auto face_count = dropped.faces.size();
  add_defect(std::move(duplicates));
  add_repair(RepairKind::dropped_duplicate_patches, std::move(dropped), face_count,
             std::to_string(face_count) + " faces dropped that repeat " + std::to_string(patch_count) +
                 " polygons of the surface triangulated another way");
  edges_ = build_edge_table(triangles_, soup_.vertex_count());
}

}  // namespace intake_steps

IntakeResult build_mesh(const PolygonSoup& soup, const IntakeOptions& options) {
  IntakeResult result;
  intake_steps::Intake(soup, options, result).run();
  return result;
}

}  // namespace flatcut
