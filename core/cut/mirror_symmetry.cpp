#include "core/cut/mirror_symmetry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <stdexcept>
#include <string>

#include "core/errors.h"
#include "core/mesh/vector_math.h"
#include "core/mesh/vertex_grid.h"

namespace flatcut {
namespace {

std::string point_text(const Vec3& p) {
  return "(" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) + ")";
}

std::array<std::uint32_t, 3> sorted(std::array<std::uint32_t, 3> corners) {
  std::sort(corners.begin(), corners.end());
  return corners;
}

// The image of `seam` as the runs of its edges that `seam_edge` does not cut and that are no boundary.
std::vector<Seam> image_runs(const MeshGraph& graph, const MeshMirror& mirror, const std::vector<bool>& seam_edge, const Seam& seam) {
  std::vector<Seam> runs;
  Seam run{{}, seam.reason, mirror.vertex[seam.vertex], seam.kappa};
  for (std::size_t i = 0; i + 1 < seam.vertices.size(); ++i) {
    const std::uint32_t a = mirror.vertex[seam.vertices[i]], b = mirror.vertex[seam.vertices[i + 1]];
    const std::uint32_t edge = graph.edge_between(a, b);
    if (edge == no_edge) throw std::logic_error("mirror: the image of a seam edge is no edge");
    if (seam_edge[edge] || graph.boundary_edge[edge]) {
      if (run.vertices.size() > 1) runs.push_back(run);
      run.vertices.clear();
      continue;
    }
    if (run.vertices.empty()) run.vertices.push_back(a);
    run.vertices.push_back(b);
  }
  if (run.vertices.size() > 1) runs.push_back(std::move(run));
  return runs;
}

}  // namespace

MeshMirror mirror_mesh(const SurfaceMesh& mesh, const MeshGraph& graph, const SymmetryPlane& plane) {
  const double length = norm(plane.normal);
  if (!(length > 0.0) || !std::isfinite(length) || !std::isfinite(plane.offset)) {
    throw Error(ErrorCode::invalid_parameter, "symmetry: the plane's normal has no length", {.parameter = "symmetry"});
  }
  MeshMirror mirror;
  mirror.normal = {plane.normal[0] / length, plane.normal[1] / length, plane.normal[2] / length};
  mirror.offset = plane.offset / length;
  const std::size_t n = graph.vertex_count();
  // Per vertex, how far its image may lie from its reflection.
  std::vector<double> tolerance(n, 0.0);
  double largest = 0.0;
  for (std::uint32_t v = 0; v < n; ++v) {
    double shortest = std::numeric_limits<double>::infinity();
    for (std::uint32_t e : graph.neighbour_edges(v)) shortest = std::min(shortest, graph.edge_length[e]);
    tolerance[v] = std::isfinite(shortest) ? mirror_tolerance * shortest : 0.0;
    largest = std::max(largest, tolerance[v]);
  }
  const VertexGrid grid(graph, largest);
  mirror.vertex.assign(n, UINT32_MAX);
  std::size_t unpaired = 0;
  std::uint32_t first_unpaired = UINT32_MAX;
  const auto reflection = [&](const Vec3& x) {
    const double d = mirror.signed_distance(x);
    return Vec3{x[0] - 2.0 * d * mirror.normal[0], x[1] - 2.0 * d * mirror.normal[1], x[2] - 2.0 * d * mirror.normal[2]};
  };
  for (std::uint32_t v = 0; v < n; ++v) {
    mirror.vertex[v] = grid.nearest(reflection(graph.positions[v]), tolerance[v]).value_or(UINT32_MAX);
    if (mirror.vertex[v] == UINT32_MAX) {
      if (unpaired++ == 0) first_unpaired = v;
    }
  }
  for (std::uint32_t v = 0; v < n && unpaired == 0; ++v) {
    if (mirror.vertex[mirror.vertex[v]] != v) {  // two vertices share an image: the pairing is no mirror
      ++unpaired;
      first_unpaired = v;
    }
  }
  if (unpaired > 0) {
    const Vec3& x = graph.positions[first_unpaired];
    throw Error(ErrorCode::invalid_parameter,
                "symmetry: the mesh is not its own mirror image across the plane: input vertex " +
                    std::to_string(mesh.source_vertex[first_unpaired]) + " at " + point_text(x) + ": no vertex lies at its reflection " +
                    point_text(reflection(x)) + " (within a hundredth of its shortest edge); " + std::to_string(unpaired) + " of " +
                    std::to_string(n) + " vertices are like it", {.parameter = "symmetry"});
  }
  std::vector<std::uint32_t> by_corners(graph.face_count());
  for (std::uint32_t f = 0; f < by_corners.size(); ++f) by_corners[f] = f;
  const auto corners_less = [&](std::uint32_t a, std::uint32_t b) { return sorted(graph.faces[a]) < sorted(graph.faces[b]); };
  std::sort(by_corners.begin(), by_corners.end(), corners_less);
  mirror.face.assign(graph.face_count(), UINT32_MAX);
  std::size_t unmatched = 0;
  std::uint32_t first_unmatched = UINT32_MAX;
  for (std::uint32_t f = 0; f < graph.face_count(); ++f) {
    const auto& c = graph.faces[f];
    const std::array<std::uint32_t, 3> image = sorted({mirror.vertex[c[0]], mirror.vertex[c[1]], mirror.vertex[c[2]]});
    const auto found = std::lower_bound(by_corners.begin(), by_corners.end(), image,
                                        [&](std::uint32_t g, const std::array<std::uint32_t, 3>& key) { return sorted(graph.faces[g]) < key; });
    if (found != by_corners.end() && sorted(graph.faces[*found]) == image) {
      mirror.face[f] = *found;
    } else if (unmatched++ == 0) {
      first_unmatched = f;
    }
  }
  if (unmatched > 0) {
    throw Error(ErrorCode::invalid_parameter, "symmetry: the mesh is not its own mirror image across the plane: input face " +
                                                  std::to_string(mesh.source_face[first_unmatched]) +
                                                  "'s reflection is no face of the mesh (its corners' images are not one triangle), " +
                                                  std::to_string(unmatched) + " of " + std::to_string(graph.face_count()) +
                                                  " faces are like it", {.parameter = "symmetry"});
  }
  mirror.edge.resize(graph.edge_count());
  for (std::uint32_t e = 0; e < graph.edge_count(); ++e) {
    mirror.edge[e] = graph.edge_between(mirror.vertex[graph.edges[e][0]], mirror.vertex[graph.edges[e][1]]);
  }
  return mirror;
}

std::size_t add_mirror_images(const MeshGraph& graph, const MeshMirror& mirror, CutGraph& cut, std::size_t first) {
  const std::size_t end = cut.seams.size();
  std::size_t added = 0;
  for (std::size_t s = first; s < end; ++s) {
    for (Seam& run : image_runs(graph, mirror, cut.seam_edge, cut.seams[s])) {
      for (std::size_t i = 0; i + 1 < run.vertices.size(); ++i) cut.seam_edge[graph.edge_between(run.vertices[i], run.vertices[i + 1])] = true;
      cut.seams.push_back(std::move(run));
      ++added;
    }
  }
  cut.mirror_images += added;
  return added;
}

bool cut_is_symmetric(const MeshGraph& graph, const MeshMirror& mirror, const CutGraph& cut) {
  for (std::uint32_t e = 0; e < graph.edge_count(); ++e) {
    if (cut.seam_edge[e] != cut.seam_edge[mirror.edge[e]]) return false;
  }
  return true;
}

PieceMirrors mirror_pieces(const MeshMirror& mirror, const OpenedMesh& opened) {
  PieceMirrors mirrors;
  mirrors.piece.assign(opened.pieces.size(), UINT32_MAX);
  mirrors.vertex.assign(opened.source_vertex.size(), UINT32_MAX);
  const auto pair = [](std::vector<std::uint32_t>& of, std::uint32_t item, std::uint32_t image) {
    if (of[item] != UINT32_MAX && of[item] != image) throw std::logic_error("mirror: the opening is not symmetric");
    of[item] = image;
  };
  for (std::uint32_t f = 0; f < opened.faces.size(); ++f) {
    const std::uint32_t g = mirror.face[f];
    pair(mirrors.piece, opened.piece[f], opened.piece[g]);
    for (std::uint32_t v : opened.faces[f]) pair(mirrors.vertex, v, opened_copy(opened, g, mirror.vertex[opened.source_vertex[v]]));
  }
  return mirrors;
}

std::vector<bool> leading_vertices(const MeshGraph& graph, const MeshMirror& mirror, const OpenedMesh& opened,
                                   const PieceMirrors& mirrors) {
  std::vector<bool> leading(graph.vertex_count(), false);
  for (std::uint32_t f = 0; f < opened.faces.size(); ++f) {
    const std::uint32_t p = opened.piece[f];
    if (!mirrors.leads(p)) continue;
    for (std::uint32_t v : graph.faces[f]) {
      if (mirrors.piece[p] != p || mirror.vertex[v] == v || mirror.signed_distance(graph.positions[v]) > 0.0) leading[v] = true;
    }
  }
  return leading;
}

std::vector<double> make_layout_symmetric(const OpenedMesh& opened, const PieceMirrors& mirrors, std::span<const Vec3> positions,
                                          Flattening& flattening) {
  const std::size_t piece_count = opened.pieces.size();
  std::vector<std::vector<std::uint32_t>> piece_vertices(piece_count);
  std::vector<std::vector<std::uint32_t>> piece_faces(piece_count);
  std::vector<bool> seen(opened.source_vertex.size(), false);
  for (std::uint32_t f = 0; f < opened.faces.size(); ++f) {
    piece_faces[opened.piece[f]].push_back(f);
    for (std::uint32_t v : opened.faces[f]) {
      if (!seen[v]) piece_vertices[opened.piece[f]].push_back(v);
      seen[v] = true;
    }
  }
  std::vector<double> deviation(piece_count, 0.0);
  std::vector<Vec2>& uv = flattening.uv;
  for (std::uint32_t p = 0; p < piece_count; ++p) {
    const std::uint32_t image = mirrors.piece[p];
    if (image != p) {
      if (mirrors.leads(p)) continue;  // laid out when its image, the leader, is
      for (std::uint32_t w : piece_vertices[p]) uv[w] = {-uv[mirrors.vertex[w]][0], uv[mirrors.vertex[w]][1]};
      flattening.pieces[p] = flattening.pieces[image];
      continue;
    }
    // Its own image: the reflection R (across a line) that takes each vertex's image nearest to the
    // vertex, by the Procrustes fit with determinant -1; then each vertex at the mean of itself and
    // R of its image, which R takes to the mean for its image, R being its own inverse.
    const std::vector<std::uint32_t>& vertices = piece_vertices[p];
    Vec2 centre{0.0, 0.0};
    for (std::uint32_t v : vertices) centre = {centre[0] + uv[v][0], centre[1] + uv[v][1]};
    centre = {centre[0] / static_cast<double>(vertices.size()), centre[1] / static_cast<double>(vertices.size())};
    double even = 0.0, odd = 0.0;  // sums of ax bx - ay by and ax by + ay bx
    for (std::uint32_t v : vertices) {
      const Vec2& b = uv[mirrors.vertex[v]];
      const double ax = uv[v][0] - centre[0], ay = uv[v][1] - centre[1], bx = b[0] - centre[0], by = b[1] - centre[1];
      even += ax * bx - ay * by;
      odd += ax * by + ay * bx;
    }
    const double angle = std::atan2(odd, even);  // twice the mirror line's angle
    const double c = std::cos(angle), s = std::sin(angle);
    const auto reflect = [&](const Vec2& q) {
      const double x = q[0] - centre[0], y = q[1] - centre[1];
      return Vec2{centre[0] + c * x + s * y, centre[1] + s * x - c * y};
    };
    std::vector<Vec2> mean(vertices.size());
    double largest_gap = 0.0;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const Vec2 image_reflected = reflect(uv[mirrors.vertex[vertices[i]]]);
      largest_gap = std::max(largest_gap, distance(uv[vertices[i]], image_reflected));
      mean[i] = {0.5 * (uv[vertices[i]][0] + image_reflected[0]), 0.5 * (uv[vertices[i]][1] + image_reflected[1])};
    }
    const auto upright = [&](std::uint32_t f) {
      const auto& t = opened.faces[f];
      return doubled_signed_area(uv[t[0]], uv[t[1]], uv[t[2]]) > 0.0;
    };
    std::vector<bool> was_upright(piece_faces[p].size());
    for (std::size_t k = 0; k < was_upright.size(); ++k) was_upright[k] = upright(piece_faces[p][k]);
    std::vector<Vec2> before(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) before[i] = std::exchange(uv[vertices[i]], mean[i]);
    bool turns_over = false;
    for (std::size_t k = 0; k < was_upright.size() && !turns_over; ++k) turns_over = was_upright[k] && !upright(piece_faces[p][k]);
    if (!turns_over) continue;
    for (std::size_t i = 0; i < vertices.size(); ++i) uv[vertices[i]] = before[i];
    Vec3 low = positions[vertices[0]], high = low;
    for (std::uint32_t v : vertices) {
      for (int k = 0; k < 3; ++k) {
        low[k] = std::min(low[k], positions[v][k]);
        high[k] = std::max(high[k], positions[v][k]);
      }
    }
    deviation[p] = largest_gap / std::max(distance(low, high), std::numeric_limits<double>::min());
  }
  return deviation;
}

}  // namespace flatcut
