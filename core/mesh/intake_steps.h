// The intake's steps (intake.h) as one object over the soup being cleaned: the checks, repairs and
// triangulation in intake.cpp, the topology (non-manifold edges, orientation, components, fans, the
// OpenMesh mesh) in intake_topology.cpp. Internal to those two files.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/mesh/intake.h"
#include "core/mesh/vector_math.h"
#include "core/mesh/union_find.h"

namespace flatcut::intake_steps {

constexpr std::uint32_t no_index = UINT32_MAX;

using Triangle = std::array<std::uint32_t, 3>;

// Undirected edges of a triangle list, found in linear time by bucketing halfedges on their smaller
// endpoint. Halfedge h = 3·t + k runs from corner k of triangle t to corner k+1.
struct EdgeTable {
  std::vector<std::array<std::uint32_t, 2>> ends;  // per edge: smaller, larger vertex
  std::vector<std::uint32_t> halfedge_edge;        // per halfedge: its edge
  std::vector<std::uint32_t> offsets;              // edge e's halfedges: halfedges[offsets[e] .. offsets[e+1])
  std::vector<std::uint32_t> halfedges;

  std::uint32_t face_count(std::uint32_t e) const { return offsets[e + 1] - offsets[e]; }
  // Whether some edge has three or more faces (a manifold mesh has none).
  bool any_shared_edge() const {
    for (std::uint32_t e = 0; e + 1 < offsets.size(); ++e) {
      if (face_count(e) > 2) return true;
    }
    return false;
  }
};

inline std::uint32_t halfedge_from(const std::vector<Triangle>& triangles, std::uint32_t h) {
  return triangles[h / 3][h % 3];
}
inline std::uint32_t halfedge_to(const std::vector<Triangle>& triangles, std::uint32_t h) {
  return triangles[h / 3][(h % 3 + 1) % 3];
}

EdgeTable build_edge_table(const std::vector<Triangle>& triangles, std::size_t vertex_count);

// The corners 3·t+k of a triangle list grouped by their vertex, in linear time (a counting sort):
// vertex v's are corners[start[v] .. start[v+1]), in increasing order.
struct CornersByVertex {
  std::vector<std::uint32_t> start;
  std::vector<std::uint32_t> corners;

  std::uint32_t face(std::uint32_t i) const { return corners[i] / 3; }  // the face of the i-th corner
};

CornersByVertex group_corners_by_vertex(const std::vector<Triangle>& triangles, std::size_t vertex_count);

// "mesh refused: " and every defect's detail.
std::string join_summary(const std::vector<Defect>& defects);

class Intake {
 public:
  // Fills `result` in place: OpenMesh's mesh has no move constructor, so returning one would copy it.
  Intake(const PolygonSoup& soup, const IntakeOptions& options, IntakeResult& result)
      : soup_(soup), options_(options), report_(result.report), mesh_(result.mesh) {}

  // The steps in order; throws InvalidMeshError (see intake.h).
  void run();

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

  // Also takes the used vertices' bounding box, which the tolerances are relative to.
  void check_indices_and_coordinates();

  // A repeated corner, or doubled area at most zero_area_tolerance times the squared box diagonal: what
  // collapse_zero_area_faces takes out and drop_degenerate_triangles drops.
  bool is_degenerate(const Triangle& t) const {
    return t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
           doubled_area(position(t[0]), position(t[1]), position(t[2])) <= zero_area_limit_;
  }

  const Vec3& position(std::uint32_t v) const { return soup_.positions[v]; }

  void add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t source);

  // Quads are split along the diagonal whose two triangles agree with the quad's normal (the shorter one
  // when both do); larger polygons are fanned from their first corner, which is linear in their size and
  // exact for the convex polygons that meshes carry.
  void triangulate();

  void add_quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d, std::uint32_t source);

  // Per stored vertex, the lowest-numbered used vertex at its position (itself if none is): bit-identical
  // positions, or with weld=tolerance positions within weld_tolerance, chained.
  std::vector<std::uint32_t> coincident_vertices() const;

  // Fills weld_ by options_.weld (exact for an STL) and rewrites triangles_ in the welded numbering;
  // reports the welds (count_coincident_vertices_kept counts what stayed apart, after the collapse).
  void weld_duplicate_positions();

  // weld=auto and tolerance: welds only the coincident clusters (from coincident_vertices) whose weld
  // repairs, into weld_. See intake_weld.cpp.
  void weld_where_it_repairs(const std::vector<std::uint32_t>& first);

  // Repair mode: zero-area faces taken out of the surface without a hole (intake_collapse.cpp).
  void collapse_zero_area_faces();

  // report_.coincident_vertices_kept once welds and collapses are done: per cluster of coincident
  // vertices, its distinct vertices left but one (intake_weld.cpp).
  void count_coincident_vertices_kept();

  void drop_degenerate_triangles();

  std::uint32_t opposite_corner(std::uint32_t h) const { return triangles_[h / 3][(h % 3 + 2) % 3]; }
  // The texture vertex that triangle t's polygon names at its corner on (welded) vertex v, or -1.
  std::int64_t corner_texture(std::uint32_t t, std::uint32_t v) const;

  // Two triangles on one edge with the same opposite vertex have the same vertex set.
  void drop_duplicate_triangles();

  // A patch (faces joined across two-face edges) with the same rim edges and the same vertices as an
  // earlier patch is the same polygon triangulated another way (a quad stored twice, once per
  // diagonal): dropped, where it would otherwise be detached at every rim edge as a crumb.
  void drop_duplicate_patches();

  // Fills twin_: the two faces of an ordinary edge, and the faces of every edge of three or more faces
  // paired into sheets; see intake_topology.cpp.
  void find_non_manifold_edges();

  // Faces joined across edges of exactly two faces: each set is one patch.
  UnionFind face_patches() const;

  // Corners joined across twin() edges: per vertex, each set is one fan of faces.
  UnionFind corner_fans() const;

  // Unpairs the sheets that would leave a split edge (one of `split_edges`, the edges of 3+ faces)
  // with three faces after all (intake_topology.cpp).
  void drop_unsound_sheets(const std::vector<std::uint32_t>& split_edges);

  // The other halfedge of a two-face edge, or of h's sheet on an edge of three or more faces; no_index
  // on a boundary edge or for a face detached there. Set by find_non_manifold_edges.
  std::uint32_t twin(std::uint32_t h) const { return twin_[h]; }

  // Breadth-first over faces joined by two-face edges: labels components and gives every face the
  // orientation of its component's majority. A face that would need both orientations makes its
  // component non-orientable.
  void orient_and_label_components();

  // Gives every fan of faces around a vertex its own mesh vertex (splitting bowties and the ends of split
  // edges) and drops unused vertices, numbering the mesh vertices in the order of the user's vertices.
  void split_fans_and_compact();

  void build_topology();

  const PolygonSoup& soup_;
  const IntakeOptions& options_;
  IntakeReport& report_;
  SurfaceMesh& mesh_;

  std::vector<bool> referenced_;     // per user vertex: named by some polygon
  Vec3 used_low_{}, used_high_{};    // the bounding box of the used vertices
  double zero_area_limit_ = 0.0;     // is_degenerate's doubled-area bound
  std::vector<std::uint32_t> weld_;  // per user vertex: the vertex it was welded into
  std::vector<std::uint32_t> coincident_first_;  // per user vertex: coincident_vertices()
  std::vector<Triangle> triangles_;  // in user vertex numbers (after welding)
  std::vector<std::uint32_t> triangle_source_;
  Elements dropped_degenerate_;
  Defect zero_area_collapsed_{DefectKind::zero_area_face, 0, {}, {}};  // collapse_zero_area_faces' finds
  EdgeTable edges_;
  std::vector<std::uint32_t> twin_;  // per halfedge: twin()
  std::vector<std::uint32_t> triangle_component_;
  std::vector<bool> flipped_;
  std::uint32_t component_count_ = 0;
  std::vector<std::uint32_t> corner_vertex_;  // per corner 3·t+k: its mesh vertex
};

}  // namespace flatcut::intake_steps
