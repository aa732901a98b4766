#include "core/mesh/intake.h"

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/mesh/component_summary.h"
#include "core/mesh/union_find.h"
#include "core/mesh/vector_math.h"

namespace flatcut {
namespace {

constexpr std::uint32_t no_index = UINT32_MAX;

using Triangle = std::array<std::uint32_t, 3>;

// Undirected edges of a triangle list, found in linear time by bucketing halfedges on their smaller
// endpoint. Halfedge h = 3·t + k runs from corner k of triangle t to corner k+1.
struct EdgeTable {
  std::vector<std::array<std::uint32_t, 2>> ends;  // per edge: smaller, larger vertex
  std::vector<std::uint32_t> halfedge_edge;       // per halfedge: its edge
  std::vector<std::uint32_t> offsets;             // edge e's halfedges: halfedges[offsets[e] .. offsets[e+1])
  std::vector<std::uint32_t> halfedges;

  std::uint32_t face_count(std::uint32_t e) const { return offsets[e + 1] - offsets[e]; }
};

std::uint32_t halfedge_from(const std::vector<Triangle>& triangles, std::uint32_t h) {
  return triangles[h / 3][h % 3];
}
std::uint32_t halfedge_to(const std::vector<Triangle>& triangles, std::uint32_t h) {
  return triangles[h / 3][(h % 3 + 1) % 3];
}

EdgeTable build_edge_table(const std::vector<Triangle>& triangles, std::size_t vertex_count) {
  const auto halfedge_count = static_cast<std::uint32_t>(3 * triangles.size());
  auto low = [&](std::uint32_t h) { return std::min(halfedge_from(triangles, h), halfedge_to(triangles, h)); };
  auto high = [&](std::uint32_t h) { return std::max(halfedge_from(triangles, h), halfedge_to(triangles, h)); };
  // Counting sort of halfedges by their smaller endpoint, straight into the table's halfedge list.
  std::vector<std::uint32_t> bucket_start(vertex_count + 1, 0);
  for (std::uint32_t h = 0; h < halfedge_count; ++h) ++bucket_start[low(h) + 1];
  std::partial_sum(bucket_start.begin(), bucket_start.end(), bucket_start.begin());
  EdgeTable table;
  table.halfedges.resize(halfedge_count);
  for (std::uint32_t h = 0; h < halfedge_count; ++h) table.halfedges[bucket_start[low(h)]++] = h;
  // Each bucket_start[v] now holds the end of bucket v, that is the start of bucket v + 1.
  table.halfedge_edge.resize(halfedge_count);
  table.offsets.reserve(halfedge_count / 2 + 2);
  table.ends.reserve(halfedge_count / 2 + 1);
  std::uint32_t bucket_begin = 0;
  for (std::size_t vertex = 0; vertex < vertex_count; ++vertex) {
    auto first = table.halfedges.begin() + bucket_begin;
    auto last = table.halfedges.begin() + bucket_start[vertex];
    bucket_begin = bucket_start[vertex];
    // Buckets hold a vertex's few edges; sorting keeps a hub vertex of a huge fan at k·log k.
    std::sort(first, last, [&](std::uint32_t a, std::uint32_t b) {
      return high(a) != high(b) ? high(a) < high(b) : a < b;
    });
    for (auto it = first; it != last;) {
      const std::uint32_t other = high(*it);
      const auto edge = static_cast<std::uint32_t>(table.ends.size());
      table.ends.push_back({static_cast<std::uint32_t>(vertex), other});
      table.offsets.push_back(static_cast<std::uint32_t>(it - table.halfedges.begin()));
      for (; it != last && high(*it) == other; ++it) table.halfedge_edge[*it] = edge;
    }
  }
  table.offsets.push_back(halfedge_count);
  return table;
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

class Intake {
 public:
  // Fills `result` in place: OpenMesh's mesh has no move constructor, so returning one would copy it.
  Intake(const PolygonSoup& soup, const IntakeOptions& options, IntakeResult& result)
      : soup_(soup), options_(options), report_(result.report), mesh_(result.mesh) {}

  void run() {
    report_.input_vertices = soup_.vertex_count();
    report_.input_faces = soup_.polygon_count();
    check_indices_and_coordinates();
    triangulate();
    weld_duplicate_positions();
    drop_degenerate_triangles();
    edges_ = build_edge_table(triangles_, soup_.vertex_count());
    drop_duplicate_triangles();
    find_non_manifold_edges();
    orient_and_label_components();
    split_fans_and_compact();
    refuse_if(options_.mode == IntakeMode::strict && !report_.defects.empty());
    build_topology();
    mesh_.components = summarise_components(mesh_.topology, mesh_.face_component, component_count_);
    if (options_.mode == IntakeMode::strict) report_.repairs.clear();
  }

 private:
  // "face 12 (line 40)" or "face 12"; the user's numbering.
  std::string face_name(std::uint32_t face) const {
    std::string name = "face " + std::to_string(face);
    if (face < soup_.polygon_lines.size()) name += " (line " + std::to_string(soup_.polygon_lines[face]) + ")";
    return name;
  }
  std::string vertex_name(std::uint32_t vertex) const {
    std::string name = "vertex " + std::to_string(vertex);
    if (vertex < soup_.vertex_lines.size()) {
      name += " (line " + std::to_string(soup_.vertex_lines[vertex]) + ")";
    }
    return name;
  }
  std::string edge_name(const std::array<std::uint32_t, 2>& edge) const {
    return "edge " + std::to_string(edge[0]) + "-" + std::to_string(edge[1]);
  }

  void add_defect(Defect defect) {
    if (defect.count > 0) report_.defects.push_back(std::move(defect));
  }
  void add_repair(RepairKind kind, Elements elements, std::uint64_t count, std::string detail) {
    if (count == 0 || options_.mode == IntakeMode::strict) return;
    report_.repairs.push_back({kind, count, std::move(elements), std::move(detail)});
  }

  // Throws with every defect so far when `refuse` holds, or when an unrepairable defect was found.
  void refuse_if(bool refuse) {
    const bool unrepairable = std::any_of(report_.defects.begin(), report_.defects.end(),
                                          [](const Defect& d) { return !is_repairable(d.kind); });
    if (refuse || unrepairable) {
      throw InvalidMeshError(ErrorCode::invalid_mesh, join_summary(report_.defects), report_.defects);
    }
  }

  void check_indices_and_coordinates() {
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
  }

  const Vec3& position(std::uint32_t v) const { return soup_.positions[v]; }


  void add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t source) {
    triangles_.push_back({a, b, c});
    triangle_source_.push_back(source);
  }

  // Quads are split along the diagonal whose two triangles agree with the quad's normal (the shorter one
  // when both do); larger polygons are fanned from their first corner, which is linear in their size and
  // exact for the convex polygons that meshes carry.
  void triangulate() {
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

  void add_quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d, std::uint32_t source) {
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

  // Welds used vertices at bit-identical positions into the lowest-numbered one (an open-addressing hash
  // on the coordinate bits; -0.0 and 0.0 are the same position).
  void weld_duplicate_positions() {
    const std::size_t vertex_count = soup_.vertex_count();
    weld_.resize(vertex_count);
    std::iota(weld_.begin(), weld_.end(), 0u);
    std::size_t capacity = 16;
    while (capacity < 2 * vertex_count) capacity *= 2;
    std::vector<std::uint32_t> table(capacity, no_index);
    auto bits = [&](std::uint32_t v, int axis) {
      double c = position(v)[static_cast<std::size_t>(axis)];
      if (c == 0.0) c = 0.0;
      return std::bit_cast<std::uint64_t>(c);
    };
    auto same = [&](std::uint32_t a, std::uint32_t b) {
      return bits(a, 0) == bits(b, 0) && bits(a, 1) == bits(b, 1) && bits(a, 2) == bits(b, 2);
    };
    Elements merged;
    std::string first_detail;
    for (std::uint32_t v = 0; v < vertex_count; ++v) {
      if (!referenced_[v]) continue;
      std::uint64_t hash = bits(v, 0) * 0x9E3779B97F4A7C15ull;
      hash = (hash ^ (hash >> 29) ^ bits(v, 1)) * 0xBF58476D1CE4E5B9ull;
      hash = (hash ^ (hash >> 32) ^ bits(v, 2)) * 0x94D049BB133111EBull;
      hash ^= hash >> 31;
      for (std::size_t slot = hash & (capacity - 1);; slot = (slot + 1) & (capacity - 1)) {
        if (table[slot] == no_index) {
          table[slot] = v;
          break;
        }
        if (same(table[slot], v)) {
          weld_[v] = table[slot];
          if (merged.vertices.empty()) {
            first_detail = vertex_name(v) + " has the same position as " + vertex_name(table[slot]);
          }
          merged.vertices.push_back(v);
          break;
        }
      }
    }
    if (merged.vertices.empty()) return;
    for (Triangle& t : triangles_) {
      for (std::uint32_t& v : t) v = weld_[v];
    }
    const auto count = merged.vertices.size();
    // STL stores every facet's corners separately: welding is how the format is read, not a defect.
    if (soup_.format != MeshFormat::stl) {
      add_defect({DefectKind::duplicate_vertex_position, count, merged, first_detail});
    }
    add_repair(RepairKind::merged_vertices, std::move(merged), count,
               std::to_string(count) + " vertices welded into an earlier vertex at the same position");
  }

  void drop_degenerate_triangles() {
    Vec3 low{DBL_MAX, DBL_MAX, DBL_MAX}, high{-DBL_MAX, -DBL_MAX, -DBL_MAX};
    for (std::uint32_t v = 0; v < soup_.vertex_count(); ++v) {
      if (!referenced_[v]) continue;
      for (std::size_t axis = 0; axis < 3; ++axis) {
        low[axis] = std::min(low[axis], position(v)[axis]);
        high[axis] = std::max(high[axis], position(v)[axis]);
      }
    }
    const double diagonal = norm(minus(high, low));
    const double tolerance = options_.zero_area_tolerance * diagonal * diagonal;
    Defect zero_area{DefectKind::zero_area_face, 0, {}, {}};
    std::size_t kept = 0;
    for (std::size_t t = 0; t < triangles_.size(); ++t) {
      const Triangle& tri = triangles_[t];
      const bool coincident = tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2];
      if (coincident || doubled_area(position(tri[0]), position(tri[1]), position(tri[2])) <= tolerance) {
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
    add_defect(std::move(zero_area));
    const auto count = dropped_degenerate_.faces.size();
    add_repair(RepairKind::dropped_degenerate, std::move(dropped_degenerate_), count,
               std::to_string(count) + " faces with a repeated vertex or zero area dropped");
    if (triangles_.empty()) {
      add_defect({DefectKind::empty_mesh, 1, {}, "no face is left once degenerate faces are dropped"});
      throw InvalidMeshError(ErrorCode::empty_mesh, join_summary(report_.defects), report_.defects);
    }
  }

  std::uint32_t opposite_corner(std::uint32_t h) const { return triangles_[h / 3][(h % 3 + 2) % 3]; }

  // Two triangles on one edge with the same opposite vertex have the same vertex set.
  void drop_duplicate_triangles() {
    std::vector<bool> duplicate(triangles_.size(), false);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> by_opposite;  // (opposite vertex, triangle)
    for (std::uint32_t e = 0; e + 1 < edges_.offsets.size(); ++e) {
      if (edges_.face_count(e) < 2) continue;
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

  void find_non_manifold_edges() {
    Defect non_manifold{DefectKind::non_manifold_edge, 0, {}, {}};
    for (std::uint32_t e = 0; e + 1 < edges_.offsets.size(); ++e) {
      const std::uint32_t faces = edges_.face_count(e);
      if (faces <= 2) continue;
      if (non_manifold.count++ == 0) {
        non_manifold.detail = edge_name(edges_.ends[e]) + " is shared by " + std::to_string(faces) + " faces";
      }
      non_manifold.elements.edges.push_back(edges_.ends[e]);
    }
    const auto count = non_manifold.count;
    Elements split = non_manifold.elements;
    add_defect(std::move(non_manifold));
    add_repair(RepairKind::split_nonmanifold_edges, std::move(split), count,
               std::to_string(count) + " edges with more than two faces split: their faces no longer join there");
  }

  // The other halfedge of a two-face edge, or no_index on a boundary or non-manifold edge.
  std::uint32_t twin(std::uint32_t h) const {
    const std::uint32_t e = edges_.halfedge_edge[h];
    if (edges_.face_count(e) != 2) return no_index;
    const std::uint32_t first = edges_.halfedges[edges_.offsets[e]];
    return first == h ? edges_.halfedges[edges_.offsets[e] + 1] : first;
  }

  // Breadth-first over faces joined by two-face edges: labels components and gives every face the
  // orientation of its component's majority. A face that would need both orientations makes its
  // component non-orientable.
  void orient_and_label_components() {
    const auto triangle_count = static_cast<std::uint32_t>(triangles_.size());
    triangle_component_.assign(triangle_count, no_index);
    flipped_.assign(triangle_count, false);
    std::vector<std::uint32_t> queue;
    std::uint64_t inconsistent_edges = 0;
    std::string inconsistent_detail;
    Defect non_orientable{DefectKind::non_orientable, 0, {}, {}};
    for (std::uint32_t seed = 0; seed < triangle_count; ++seed) {
      if (triangle_component_[seed] != no_index) continue;
      const auto component = component_count_++;
      triangle_component_[seed] = component;
      queue.assign(1, seed);
      bool orientable = true;
      std::size_t flips = 0;
      for (std::size_t head = 0; head < queue.size(); ++head) {
        const std::uint32_t t = queue[head];
        for (std::uint32_t k = 0; k < 3; ++k) {
          const std::uint32_t h = 3 * t + k;
          const std::uint32_t other = twin(h);
          if (other == no_index) continue;
          const bool same_direction = halfedge_from(triangles_, h) == halfedge_from(triangles_, other);
          const std::uint32_t u = other / 3;
          const bool wanted = flipped_[t] != same_direction;
          if (same_direction && t < u) {
            if (inconsistent_edges++ == 0) {
              inconsistent_detail = face_name(triangle_source_[t]) + " and " + face_name(triangle_source_[u]) +
                                    " run over their shared edge in the same direction";
            }
          }
          if (triangle_component_[u] == no_index) {
            triangle_component_[u] = component;
            flipped_[u] = wanted;
            flips += wanted ? 1 : 0;
            queue.push_back(u);
          } else if (flipped_[u] != wanted && orientable) {
            orientable = false;
            if (non_orientable.count++ == 0) {
              non_orientable.detail = "the piece containing " + face_name(triangle_source_[u]) +
                                      " is non-orientable (a Moebius band or similar): it cannot be flattened";
            }
            non_orientable.elements.faces.push_back(triangle_source_[u]);
          }
        }
      }
      if (2 * flips > queue.size()) {
        for (std::uint32_t t : queue) flipped_[t] = !flipped_[t];
      }
    }
    add_defect(std::move(non_orientable));
    refuse_if(false);
    Elements reoriented;
    for (std::uint32_t t = 0; t < triangle_count; ++t) {
      if (flipped_[t]) reoriented.faces.push_back(triangle_source_[t]);
    }
    const auto count = reoriented.faces.size();
    if (inconsistent_edges > 0) {
      add_defect({DefectKind::inconsistent_orientation, inconsistent_edges, reoriented, inconsistent_detail});
    }
    add_repair(RepairKind::reoriented_faces, std::move(reoriented), count,
               std::to_string(count) + " faces reoriented to agree with their piece");
  }

  // Gives every fan of faces around a vertex its own mesh vertex (splitting bowties and the ends of split
  // edges) and drops unused vertices, numbering the mesh vertices in the order of the user's vertices.
  void split_fans_and_compact() {
    const auto corner_count = static_cast<std::uint32_t>(3 * triangles_.size());
    UnionFind fans(corner_count);
    for (std::uint32_t h = 0; h < corner_count; ++h) {
      const std::uint32_t other = twin(h);
      if (other == no_index || other < h) continue;
      // Corner h sits at h's start vertex; the twin's next corner sits at the same vertex (and vice versa),
      // whichever way the two faces were oriented in the file.
      const std::uint32_t next_h = 3 * (h / 3) + (h % 3 + 1) % 3;
      const std::uint32_t next_other = 3 * (other / 3) + (other % 3 + 1) % 3;
      const bool same_direction = halfedge_from(triangles_, h) == halfedge_from(triangles_, other);
      fans.unite(h, same_direction ? other : next_other);
      fans.unite(next_h, same_direction ? next_other : other);
    }
    // Corners grouped by vertex (counting sort).
    const std::size_t vertex_count = soup_.vertex_count();
    std::vector<std::uint32_t> start(vertex_count + 1, 0);
    for (std::uint32_t c = 0; c < corner_count; ++c) ++start[triangles_[c / 3][c % 3] + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::uint32_t> corners(corner_count);
    {
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::uint32_t c = 0; c < corner_count; ++c) corners[fill[triangles_[c / 3][c % 3]]++] = c;
    }
    std::vector<bool> on_non_manifold_edge(vertex_count, false);
    for (std::uint32_t e = 0; e + 1 < edges_.offsets.size(); ++e) {
      if (edges_.face_count(e) > 2) on_non_manifold_edge[edges_.ends[e][0]] = on_non_manifold_edge[edges_.ends[e][1]] = true;
    }

    std::vector<bool> weld_target(vertex_count, false);
    for (std::uint32_t v = 0; v < vertex_count; ++v) weld_target[weld_[v]] = weld_target[weld_[v]] || weld_[v] != v;

    corner_vertex_.assign(corner_count, no_index);
    Defect bowtie{DefectKind::non_manifold_vertex, 0, {}, {}};
    Elements split_vertices;
    std::uint64_t copies = 0;
    std::vector<std::uint32_t> roots;
    for (std::uint32_t v = 0; v < vertex_count; ++v) {
      roots.clear();
      for (std::uint32_t i = start[v]; i < start[v + 1]; ++i) {
        const std::uint32_t root = fans.find(corners[i]);
        auto found = std::find(roots.begin(), roots.end(), root);
        const auto fan = static_cast<std::size_t>(found - roots.begin());
        if (found == roots.end()) {
          roots.push_back(root);
          mesh_.source_vertex.push_back(v);
        }
        corner_vertex_[corners[i]] = static_cast<std::uint32_t>(mesh_.source_vertex.size() - roots.size() + fan);
      }
      if (roots.size() <= 1) continue;
      copies += roots.size() - 1;
      split_vertices.vertices.push_back(v);
      // Fans meeting at a split edge, or brought together by welding, are the repairs' own doing.
      if (on_non_manifold_edge[v] || weld_target[v]) continue;
      if (bowtie.count++ == 0) {
        bowtie.detail = vertex_name(v) + " joins " + std::to_string(roots.size()) +
                        " separate fans of faces (a bowtie or pinch)";
      }
      bowtie.elements.vertices.push_back(v);
    }
    add_defect(std::move(bowtie));
    add_repair(RepairKind::split_nonmanifold_vertices, std::move(split_vertices), copies,
               std::to_string(copies) +
                   " vertex copies made, one per extra fan of faces (including fans that welding or edge"
                   " splitting brought together)");
    check_vertex_limit(mesh_.source_vertex.size(), options_.limits, "the cleaned mesh");

    Defect unreferenced{DefectKind::unreferenced_vertex, 0, {}, {}};
    Elements removed;
    for (std::uint32_t v = 0; v < vertex_count; ++v) {
      if (start[v] != start[v + 1] || weld_[v] != v) continue;
      removed.vertices.push_back(v);
      if (referenced_[v]) continue;
      if (unreferenced.count++ == 0) unreferenced.detail = vertex_name(v) + " is used by no face";
      unreferenced.elements.vertices.push_back(v);
    }
    add_defect(std::move(unreferenced));
    const auto count = removed.vertices.size();
    add_repair(RepairKind::removed_unreferenced, std::move(removed), count,
               std::to_string(count) + " vertices used by no remaining face removed");
  }

  void build_topology() {
    TriMesh& topology = mesh_.topology;
    // Exact edge count: every face on a split edge gets an edge of its own there.
    std::size_t edge_count = 0;
    for (std::uint32_t e = 0; e + 1 < edges_.offsets.size(); ++e) {
      edge_count += edges_.face_count(e) <= 2 ? 1 : edges_.face_count(e);
    }
    topology.reserve(mesh_.source_vertex.size(), edge_count, triangles_.size());
    for (std::uint32_t source : mesh_.source_vertex) {
      const Vec3& p = position(source);
      topology.add_vertex(TriMesh::Point(p[0], p[1], p[2]));
    }
    mesh_.source_face = std::move(triangle_source_);
    mesh_.face_component = std::move(triangle_component_);
    for (std::uint32_t t = 0; t < triangles_.size(); ++t) {
      std::array<OpenMesh::VertexHandle, 3> corners;
      for (std::uint32_t k = 0; k < 3; ++k) corners[k] = OpenMesh::VertexHandle(static_cast<int>(corner_vertex_[3 * t + k]));
      if (flipped_[t]) std::swap(corners[1], corners[2]);
      if (!topology.add_face(corners[0], corners[1], corners[2]).is_valid()) {
        // Every earlier step exists to make this impossible.
        throw std::logic_error("internal error: OpenMesh refused cleaned face " + std::to_string(t));
      }
    }
  }

  const PolygonSoup& soup_;
  const IntakeOptions& options_;
  IntakeReport& report_;
  SurfaceMesh& mesh_;

  std::vector<bool> referenced_;              // per user vertex: named by some polygon
  std::vector<std::uint32_t> weld_;           // per user vertex: the vertex it was welded into
  std::vector<Triangle> triangles_;           // in user vertex numbers (after welding)
  std::vector<std::uint32_t> triangle_source_;
  Elements dropped_degenerate_;
  EdgeTable edges_;
  std::vector<std::uint32_t> triangle_component_;
  std::vector<bool> flipped_;
  std::uint32_t component_count_ = 0;
  std::vector<std::uint32_t> corner_vertex_;  // per corner 3·t+k: its mesh vertex
};

}  // namespace

IntakeResult build_mesh(const PolygonSoup& soup, const IntakeOptions& options) {
  IntakeResult result;
  Intake(soup, options, result).run();
  return result;
}

}  // namespace flatcut
