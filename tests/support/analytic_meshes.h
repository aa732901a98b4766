// Meshes whose answers are known, generated in code, and the invariants every cut must satisfy.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <tuple>

#include "core/cut/cut_graph.h"
#include "core/mesh/intake.h"
#include "core/mesh/vector_math.h"
#include "core/mesh/polygon_soup.h"
#include "core/pipeline/cut_pipeline.h"

namespace flatcut::testing {

struct Soup {
  std::vector<Vec3> vertices;
  std::vector<std::vector<std::int64_t>> faces;

  std::int64_t add(Vec3 p) {
    vertices.push_back(p);
    return static_cast<std::int64_t>(vertices.size() - 1);
  }
  void append(const Soup& other) {
    const auto base = static_cast<std::int64_t>(vertices.size());
    vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
    for (auto face : other.faces) {
      for (auto& v : face) v += base;
      faces.push_back(face);
    }
  }
  PolygonSoup polygon_soup() const { return soup_from_arrays(vertices, faces); }
};

// An (n+1) x (n+1) grid of points point(i, j), each cell split into two triangles along alternating
// diagonals or all along the same one.
inline Soup grid_surface(int n, const std::function<Vec3(int, int)>& point, bool alternate_diagonals) {
  Soup soup;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) soup.add(point(i, j));
  }
  auto id = [n](int i, int j) { return static_cast<std::int64_t>(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (!alternate_diagonals || (i + j) % 2 == 0) {
        soup.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        soup.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        soup.faces.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        soup.faces.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  }
  return soup;
}

// An (n+1) x (n+1) grid over [0, size]^2 lifted by height(x, y), split into triangles along alternating
// diagonals. warp spaces the columns (the identity: uniformly).
inline Soup height_field(int n, double size, const std::function<double(double, double)>& height,
                         const std::function<double(double)>& warp = [](double t) { return t; }) {
  return grid_surface(
      n,
      [&](int i, int j) -> Vec3 {
        const double x = size * warp(static_cast<double>(i) / n), y = size * static_cast<double>(j) / n;
        return {x, y, height(x, y)};
      },
      true);
}

// The unit sphere over the square [-0.7, 0.7]^2, n x n cells each split along the same diagonal: a
// cap curved evenly and tessellated regularly, where nearly every vertex's kappa is within a fifth of
// the largest (height_field's alternating diagonals give its vertices two valences, and kappa two
// levels).
inline Soup spherical_cap(int n) {
  return grid_surface(
      n,
      [n](int i, int j) -> Vec3 {
        const double x = 1.4 * i / n - 0.7, y = 1.4 * j / n - 0.7;
        return {x, y, std::sqrt(1.0 - x * x - y * y)};
      },
      false);
}

// A cone over a disk of `rings` rings and `sectors` sectors: apex at height h above the centre. Every
// face of a sector lies in one plane, so all curvature sits at the apex.
inline Soup cone(int rings, int sectors, double radius, double h) {
  Soup soup;
  const std::int64_t apex = soup.add({0, 0, h});
  for (int r = 1; r <= rings; ++r) {
    for (int s = 0; s < sectors; ++s) {
      const double t = static_cast<double>(r) / rings, a = 2 * std::numbers::pi * s / sectors;
      soup.add({radius * t * std::cos(a), radius * t * std::sin(a), h * (1 - t)});
    }
  }
  auto id = [&](int r, int s) { return r == 0 ? apex : 1 + (r - 1) * sectors + (s % sectors); };
  for (int s = 0; s < sectors; ++s) soup.faces.push_back({apex, id(1, s), id(1, s + 1)});
  for (int r = 1; r < rings; ++r) {
    for (int s = 0; s < sectors; ++s) {
      soup.faces.push_back({id(r, s), id(r + 1, s), id(r + 1, s + 1)});
      soup.faces.push_back({id(r, s), id(r + 1, s + 1), id(r, s + 1)});
    }
  }
  return soup;
}

// An open cylinder: `rings` + 1 circles of `sides` vertices, two boundary loops.
inline Soup open_cylinder(int rings, int sides, double radius, double height) {
  Soup soup;
  for (int r = 0; r <= rings; ++r) {
    for (int s = 0; s < sides; ++s) {
      const double a = 2 * std::numbers::pi * s / sides;
      soup.add({radius * std::cos(a), radius * std::sin(a), height * r / rings});
    }
  }
  auto id = [&](int r, int s) { return static_cast<std::int64_t>(r * sides + (s % sides)); };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < sides; ++s) {
      soup.faces.push_back({id(r, s), id(r, s + 1), id(r + 1, s + 1)});
      soup.faces.push_back({id(r, s), id(r + 1, s + 1), id(r + 1, s)});
    }
  }
  return soup;
}

// A flat strip [0, length] x [0, width] in the plane z = 0, `segments` quads long and one wide.
inline Soup strip(int segments, double length, double width) {
  Soup soup;
  for (int i = 0; i <= segments; ++i) {
    const double s = length * i / segments;
    soup.add({s, 0.0, 0.0});
    soup.add({s, width, 0.0});
  }
  for (int i = 0; i < segments; ++i) {
    const std::int64_t a = 2 * i, b = 2 * i + 1, c = 2 * i + 2, d = 2 * i + 3;
    soup.faces.push_back({a, c, d});
    soup.faces.push_back({a, d, b});
  }
  return soup;
}

// Where the strip's point (s, t) goes when the strip is laid along a spiral: angle s, radius growing by
// 0.1 a turn, its width running inwards so that every triangle stays counter-clockwise. A strip 0.2
// wide and 1.5 turns long runs over itself for half a turn: its ends lie over its middle.
inline Vec2 on_spiral(double s, double t) {
  const double radius = 1.2 - t + 0.1 * s / (2 * std::numbers::pi);
  return {radius * std::cos(s), radius * std::sin(s)};
}

// A torus of `rings` x `sides` quads, genus 1.
inline Soup torus(int rings, int sides, double major, double minor) {
  Soup soup;
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < sides; ++j) {
      const double u = 2 * std::numbers::pi * i / rings, v = 2 * std::numbers::pi * j / sides;
      soup.add({(major + minor * std::cos(v)) * std::cos(u), (major + minor * std::cos(v)) * std::sin(u), minor * std::sin(v)});
    }
  }
  auto id = [&](int i, int j) { return static_cast<std::int64_t>((i % rings) * sides + (j % sides)); };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < sides; ++j) soup.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  }
  return soup;
}

// The surface of a set of unit voxels (filled[x][y][z]), as outward quads with shared corners. With no
// two voxels touching along an edge only, the surface is manifold.
inline Soup voxel_surface(const std::vector<std::tuple<int, int, int>>& voxels) {
  std::map<std::tuple<int, int, int>, bool> filled;
  for (const auto& v : voxels) filled[v] = true;
  Soup soup;
  std::map<std::tuple<int, int, int>, std::int64_t> corner;
  auto vertex = [&](int x, int y, int z) {
    auto [it, inserted] = corner.try_emplace({x, y, z}, 0);
    if (inserted) it->second = soup.add({double(x), double(y), double(z)});
    return it->second;
  };
  for (const auto& [x, y, z] : voxels) {
    // Each face: neighbour offset and its corners in counter-clockwise order seen from outside.
    const int faces[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const auto& d : faces) {
      if (filled.count({x + d[0], y + d[1], z + d[2]})) continue;
      std::vector<std::int64_t> quad;
      if (d[0] == 1) quad = {vertex(x + 1, y, z), vertex(x + 1, y + 1, z), vertex(x + 1, y + 1, z + 1), vertex(x + 1, y, z + 1)};
      if (d[0] == -1) quad = {vertex(x, y, z), vertex(x, y, z + 1), vertex(x, y + 1, z + 1), vertex(x, y + 1, z)};
      if (d[1] == 1) quad = {vertex(x, y + 1, z), vertex(x, y + 1, z + 1), vertex(x + 1, y + 1, z + 1), vertex(x + 1, y + 1, z)};
      if (d[1] == -1) quad = {vertex(x, y, z), vertex(x + 1, y, z), vertex(x + 1, y, z + 1), vertex(x, y, z + 1)};
      if (d[2] == 1) quad = {vertex(x, y, z + 1), vertex(x + 1, y, z + 1), vertex(x + 1, y + 1, z + 1), vertex(x, y + 1, z + 1)};
      if (d[2] == -1) quad = {vertex(x, y, z), vertex(x, y + 1, z), vertex(x + 1, y + 1, z), vertex(x + 1, y, z)};
      soup.faces.push_back(quad);
    }
  }
  return soup;
}

// A slab of 5 x 3 voxels with two holes: a closed surface of genus 2.
inline Soup two_holed_slab() {
  std::vector<std::tuple<int, int, int>> voxels;
  for (int x = 0; x < 5; ++x) {
    for (int y = 0; y < 3; ++y) {
      if (y == 1 && (x == 1 || x == 3)) continue;
      voxels.emplace_back(x, y, 0);
    }
  }
  return voxel_surface(voxels);
}

// Quads with corners on an integer lattice, each split into n x n quads; corners shared across quads
// stay shared.
inline Soup subdivided_quads(const Soup& quads, int n) {
  Soup soup;
  std::map<std::tuple<long, long, long>, std::int64_t> lattice;
  auto vertex = [&](const Vec3& p) {
    const std::tuple<long, long, long> key{std::lround(p[0] * n), std::lround(p[1] * n), std::lround(p[2] * n)};
    auto [it, inserted] = lattice.try_emplace(key, 0);
    if (inserted) it->second = soup.add(p);
    return it->second;
  };
  for (const auto& quad : quads.faces) {
    const Vec3 &a = quads.vertices[quad[0]], &b = quads.vertices[quad[1]], &d = quads.vertices[quad[3]];
    auto at = [&](int i, int j) {
      const double u = double(i) / n, v = double(j) / n;
      return vertex({a[0] + u * (b[0] - a[0]) + v * (d[0] - a[0]), a[1] + u * (b[1] - a[1]) + v * (d[1] - a[1]),
                     a[2] + u * (b[2] - a[2]) + v * (d[2] - a[2])});
    };
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) soup.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return soup;
}

// A plate of (2 columns + 1) x (2 rows + 1) x 1 voxels with a square hole through every other voxel
// of its inner rows and columns: a closed surface of genus columns x rows (a vented CAD part), each
// voxel face split into n x n quads.
inline Soup perforated_plate(int columns, int rows, int n) {
  std::vector<std::tuple<int, int, int>> voxels;
  for (int x = 0; x < 2 * columns + 1; ++x) {
    for (int y = 0; y < 2 * rows + 1; ++y) {
      if (x % 2 == 1 && y % 2 == 1) continue;
      voxels.emplace_back(x, y, 0);
    }
  }
  return subdivided_quads(voxel_surface(voxels), n);
}

// A cube whose every side is split into 4 triangles around its centre: all 8 corners alike.
inline Soup symmetric_cube() {
  std::vector<std::tuple<int, int, int>> one = {{0, 0, 0}};
  Soup quads = voxel_surface(one);
  Soup soup;
  soup.vertices = quads.vertices;
  for (const auto& quad : quads.faces) {
    Vec3 centre{0, 0, 0};
    for (auto v : quad) {
      for (int k = 0; k < 3; ++k) centre[static_cast<std::size_t>(k)] += quads.vertices[static_cast<std::size_t>(v)][static_cast<std::size_t>(k)] / 4;
    }
    const std::int64_t c = soup.add(centre);
    for (std::size_t i = 0; i < 4; ++i) soup.faces.push_back({quad[i], quad[(i + 1) % 4], c});
  }
  return soup;
}

// A closed surface of rings x sectors latitude-longitude cells (a pole vertex at each end), vertex
// point(theta, phi) at polar angle theta and longitude phi. Each cell is split along the same diagonal,
// or with mirrored_diagonals along alternating ones, so that with sectors a multiple of 4 the image
// of each across the plane x = 0 (phi -> pi - phi) is a diagonal too.
inline Soup latitude_longitude(int rings, int sectors, const std::function<Vec3(double, double)>& point, bool mirrored_diagonals) {
  Soup soup;
  const std::int64_t north = soup.add(point(0, 0));
  for (int i = 1; i < rings; ++i) {
    for (int j = 0; j < sectors; ++j) soup.add(point(M_PI * i / rings, 2 * M_PI * j / sectors));
  }
  const std::int64_t south = soup.add(point(M_PI, 0));
  auto id = [&](int i, int j) { return static_cast<std::int64_t>(1 + (i - 1) * sectors + j % sectors); };
  for (int j = 0; j < sectors; ++j) soup.faces.push_back({north, id(1, j), id(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i) {
    for (int j = 0; j < sectors; ++j) {
      if (!mirrored_diagonals || j % 2 == 0) {
        soup.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        soup.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        soup.faces.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        soup.faces.push_back({id(i, j + 1), id(i + 1, j), id(i + 1, j + 1)});
      }
    }
  }
  for (int j = 0; j < sectors; ++j) soup.faces.push_back({id(rings - 1, j), south, id(rings - 1, j + 1)});
  return soup;
}

// The unit sphere as rings x sectors latitude-longitude cells, its positions rounded to multiples of
// `step` as a scanner's fixed-point output is: near the poles neighbouring vertices fall onto one
// position and rows of faces get zero area (needles where two corners meet, caps where a corner lands
// on the opposite edge). step 0 keeps the exact positions.
inline Soup quantised_sphere(int rings, int sectors, double step) {
  auto rounded = [&](double x) { return step > 0 ? std::round(x / step) * step : x; };
  return latitude_longitude(
      rings, sectors,
      [&](double theta, double phi) {
        return Vec3{rounded(std::sin(theta) * std::cos(phi)), rounded(std::sin(theta) * std::sin(phi)), rounded(std::cos(theta))};
      },
      false);
}

// A closed body that is its own mirror image across the plane x = 0, vertex for vertex, and curved
// unevenly: an ellipsoid (semi-axes 1.2, 2, 1) of rings x sectors latitude-longitude cells (sectors a
// multiple of 4), raised by a pair of bumps mirrored across the plane and one bump on it.
inline Soup mirrored_body(int rings, int sectors) {
  const auto bump = [](const Vec3& p, const Vec3& centre, double height, double width) {
    return height * std::exp(-squared_distance(p, centre) / width);
  };
  return latitude_longitude(
      rings, sectors,
      [&](double theta, double phi) {
        const Vec3 p{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
        const double r = 1.0 + bump({std::abs(p[0]), p[1], p[2]}, {0.6, 0.5, 0.3}, 0.5, 0.05) + bump(p, {0.0, -0.8, 0.3}, 0.4, 0.08);
        return Vec3{1.2 * r * p[0], 2.0 * r * p[1], r * p[2]};
      },
      true);
}

// The unit sphere as an icosahedron whose faces are split in 4 `levels` times, the new vertices pushed
// out onto the sphere (20 * 4^levels triangles): closed and curved evenly, every vertex's kappa within
// a fifth of the largest.
inline Soup icosphere(int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  Soup soup;
  const auto on_sphere = [&](Vec3 p) { return soup.add({p[0] / norm(p), p[1] / norm(p), p[2] / norm(p)}); };
  for (const Vec3& p : {Vec3{-1, t, 0}, Vec3{1, t, 0}, Vec3{-1, -t, 0}, Vec3{1, -t, 0}, Vec3{0, -1, t}, Vec3{0, 1, t},
                        Vec3{0, -1, -t}, Vec3{0, 1, -t}, Vec3{t, 0, -1}, Vec3{t, 0, 1}, Vec3{-t, 0, -1}, Vec3{-t, 0, 1}}) {
    on_sphere(p);
  }
  soup.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::int64_t, std::int64_t>, std::int64_t> middle;
    const auto between = [&](std::int64_t a, std::int64_t b) {
      const auto key = std::minmax(a, b);
      auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      const Vec3 &p = soup.vertices[static_cast<std::size_t>(a)], &q = soup.vertices[static_cast<std::size_t>(b)];
      return middle[key] = on_sphere({(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2});
    };
    std::vector<std::vector<std::int64_t>> finer;
    for (const auto& f : soup.faces) {
      const std::int64_t ab = between(f[0], f[1]), bc = between(f[1], f[2]), ca = between(f[2], f[0]);
      finer.insert(finer.end(), {{f[0], ab, ca}, {ab, f[1], bc}, {ca, bc, f[2]}, {ab, bc, ca}});
    }
    soup.faces = std::move(finer);
  }
  return soup;
}

// The invariants of every cut: seams run along mesh edges, every candidate lies on a seam or the
// boundary, and every opened piece is a topological disk (V - E + F = 1, one boundary loop).
inline void expect_disks_through_candidates(const CutJobResult& result) {
  const MeshGraph& graph = result.graph;
  std::vector<bool> on_cut(graph.vertex_count(), false);
  for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) on_cut[v] = graph.boundary_vertex[v];
  for (std::uint32_t e = 0; e < graph.edge_count(); ++e) {
    if (result.cut.seam_edge[e]) on_cut[graph.edges[e][0]] = on_cut[graph.edges[e][1]] = true;
  }
  for (const Seam& seam : result.cut.seams) {
    for (std::size_t i = 0; i + 1 < seam.vertices.size(); ++i) {
      EXPECT_NE(graph.edge_between(seam.vertices[i], seam.vertices[i + 1]), no_edge)
          << "seam step " << seam.vertices[i] << "-" << seam.vertices[i + 1] << " is not an edge";
    }
  }
  for (std::uint32_t v : result.cut.candidates) EXPECT_TRUE(on_cut[v]) << "candidate " << v << " is not cut";
  for (std::size_t p = 0; p < result.opened.pieces.size(); ++p) {
    const ComponentInfo& piece = result.opened.pieces[p];
    EXPECT_EQ(piece.euler_characteristic, 1) << "piece " << p << " is not a disk";
    EXPECT_EQ(piece.boundary_loops, 1u) << "piece " << p << " has " << piece.boundary_loops << " boundary loops";
  }
  EXPECT_EQ(result.opened.faces.size(), graph.face_count());
}

inline std::size_t count_seams(const CutGraph& cut, SeamReason reason) {
  return static_cast<std::size_t>(std::count_if(cut.seams.begin(), cut.seams.end(), [&](const Seam& s) { return s.reason == reason; }));
}

}  // namespace flatcut::testing
