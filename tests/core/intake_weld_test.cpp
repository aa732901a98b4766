// The intake's welding (core/mesh/intake_weld.cpp): weld=auto welds coincident vertices only where
// that repairs, tolerance does so for near positions, exact welds every coincident vertex, off none.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analytic_meshes.h"
#include "core/io/stl_reader.h"
#include "core/mesh/intake.h"
#include "intake_report.h"

namespace flatcut {
namespace {

using testing::find_defect;
using testing::find_repair;
using testing::Soup;

IntakeResult intake(const Soup& soup, WeldMode weld, IntakeMode mode = IntakeMode::repair) {
  IntakeOptions options;
  options.weld = weld;
  options.mode = mode;
  return build_mesh(soup.polygon_soup(), options);
}

// Two closed octahedra that touch along an edge, each with its own vertices: manifold as stored.
Soup two_octahedra_touching_along_an_edge() {
  Soup soup;
  soup.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  soup.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  // The mirror image across the plane x + y = 1, which holds the edge from (1,0,0) to (0,1,0): its
  // faces reversed, since a mirror turns them inside out.
  for (std::size_t v = 0; v < 6; ++v) soup.vertices.push_back({1 - soup.vertices[v][1], 1 - soup.vertices[v][0], soup.vertices[v][2]});
  for (std::size_t f = 0; f < 8; ++f) soup.faces.push_back({soup.faces[f][2] + 6, soup.faces[f][1] + 6, soup.faces[f][0] + 6});
  return soup;
}

// A unit square grid of n x n cells in the plane z = 0, lifted by `z`.
Soup square_grid(int n, double z = 0) {
  return testing::grid_surface(n, [&](int i, int j) { return Vec3{double(i) / n, double(j) / n, z}; }, true);
}

// Issue 22: welding the octahedra made a 4-face edge (split back, but reported as defects, so strict
// mode refused a valid mesh). auto and off leave them as stored; exact still welds.
TEST(IntakeWeld, TwoClosedSurfacesTouchingAlongAnEdgeStayApart) {
  const Soup soup = two_octahedra_touching_along_an_edge();
  for (WeldMode weld : {WeldMode::automatic, WeldMode::off}) {
    const IntakeResult apart = intake(soup, weld, IntakeMode::strict);
    ASSERT_EQ(apart.mesh.components.size(), 2u) << to_string(weld);
    for (const ComponentInfo& c : apart.mesh.components) {
      EXPECT_EQ(c.boundary_loops, 0u);
      EXPECT_EQ(c.euler_characteristic, 2);
    }
    EXPECT_EQ(apart.mesh.topology.n_faces(), 16u);
    EXPECT_EQ(apart.report.coincident_vertices_kept, 2u);
    EXPECT_TRUE(apart.report.defects.empty());
  }
  const IntakeResult welded = intake(soup, WeldMode::exact);
  EXPECT_NE(find_defect(welded.report, DefectKind::non_manifold_edge), nullptr);
  EXPECT_EQ(find_repair(welded.report, RepairKind::merged_vertices)->count, 2u);
}

// A closed sphere with one vertex stored twice, each copy used by faces on both sides (a pinch of the
// surface onto itself, as a quantised scan has): no edge is a boundary, so nothing is welded and the
// sphere stays closed; exact welding makes it a bowtie that is then split.
TEST(IntakeWeld, AClosedSphereWithAVertexStoredTwiceStaysClosed) {
  Soup soup = testing::icosphere(2);
  soup.vertices[3] = soup.vertices[0];  // 0's antipode moved onto it: the surface pinched through itself
  const IntakeResult kept = intake(soup, WeldMode::automatic);
  ASSERT_EQ(kept.mesh.components.size(), 1u);
  EXPECT_EQ(kept.mesh.components[0].boundary_loops, 0u);
  EXPECT_EQ(kept.mesh.components[0].euler_characteristic, 2);
  EXPECT_EQ(kept.mesh.topology.n_faces(), soup.faces.size());
  EXPECT_EQ(kept.report.coincident_vertices_kept, 1u);
  EXPECT_EQ(find_repair(kept.report, RepairKind::merged_vertices), nullptr);
  EXPECT_EQ(find_defect(kept.report, DefectKind::non_manifold_vertex), nullptr);
  const IntakeResult welded = intake(soup, WeldMode::exact);
  EXPECT_NE(find_repair(welded.report, RepairKind::merged_vertices), nullptr);
  EXPECT_NE(find_repair(welded.report, RepairKind::split_nonmanifold_vertices), nullptr);
}

// The same sphere exported in two halves, each with its own copy of the vertices on the cut: the
// seam is two boundary loops at the same positions, and auto welds it shut.
TEST(IntakeWeld, ASphereExportedInTwoHalvesIsWeldedShut) {
  const Soup sphere = testing::icosphere(2);
  Soup halves;
  halves.vertices = sphere.vertices;
  std::vector<std::int64_t> copy(sphere.vertices.size(), -1);
  for (const auto& face : sphere.faces) {
    const double z = (sphere.vertices[face[0]][2] + sphere.vertices[face[1]][2] + sphere.vertices[face[2]][2]) / 3;
    auto f = face;
    if (z < 0) {
      for (auto& v : f) {
        if (copy[v] < 0) copy[v] = halves.add(sphere.vertices[v]);
        v = copy[v];
      }
    }
    halves.faces.push_back(f);
  }
  const IntakeResult apart = intake(halves, WeldMode::off);
  EXPECT_EQ(apart.mesh.components.size(), 2u);
  const IntakeResult welded = intake(halves, WeldMode::automatic);
  ASSERT_EQ(welded.mesh.components.size(), 1u);
  EXPECT_EQ(welded.mesh.components[0].boundary_loops, 0u);
  EXPECT_EQ(welded.mesh.components[0].euler_characteristic, 2);
  EXPECT_EQ(welded.mesh.topology.n_vertices(), sphere.vertices.size());
  const Repair* merged = find_repair(welded.report, RepairKind::merged_vertices);
  ASSERT_NE(merged, nullptr);
  EXPECT_EQ(merged->count, apart.mesh.topology.n_vertices() - sphere.vertices.size());
  EXPECT_EQ(welded.report.coincident_vertices_kept, 0u);
}

// Issue 22: on a body mesh, welding made faces duplicates, which were dropped. Two sheets at the same
// positions (a pocket's two layers, the second facing the other way): exact welds every vertex and
// drops half the faces; auto welds only where the rims' boundary edges pair up and keeps every face.
TEST(IntakeWeld, TwoLayersAtOnePlaceKeepEveryFace) {
  Soup layers = square_grid(4);
  Soup back = square_grid(4);
  for (auto& face : back.faces) std::reverse(face.begin(), face.end());
  layers.append(back);
  const IntakeResult welded = intake(layers, WeldMode::exact);
  EXPECT_NE(find_defect(welded.report, DefectKind::duplicate_face), nullptr);
  EXPECT_EQ(welded.mesh.topology.n_faces(), layers.faces.size() / 2);

  const IntakeResult kept = intake(layers, WeldMode::automatic);
  EXPECT_EQ(find_defect(kept.report, DefectKind::duplicate_face), nullptr);
  EXPECT_EQ(kept.mesh.topology.n_faces(), layers.faces.size());
  for (auto v : kept.mesh.topology.vertices()) EXPECT_TRUE(kept.mesh.topology.is_manifold(v));
  EXPECT_GT(kept.report.coincident_vertices_kept, 0u);
}

// Two panels that meet only at one corner: welding would make a bowtie, so they stay apart.
TEST(IntakeWeld, PanelsTouchingAtACornerStayApart) {
  Soup panels = square_grid(2);
  Soup other = testing::grid_surface(2, [](int i, int j) { return Vec3{1 + i / 2.0, 1 + j / 2.0, 0}; }, true);
  panels.append(other);
  const IntakeResult result = intake(panels, WeldMode::automatic, IntakeMode::strict);
  EXPECT_EQ(result.mesh.components.size(), 2u);
  EXPECT_EQ(result.report.coincident_vertices_kept, 1u);
  EXPECT_TRUE(result.report.defects.empty());
}

// A strip whose ends are stored at each other's positions with a half twist: welding them would make
// a Moebius band, which cannot be flattened. auto keeps the strip; exact refuses, naming the weld.
TEST(IntakeWeld, AWeldThatWouldMakeAMoebiusBandIsNotMade) {
  const int n = 12;
  Soup strip;
  for (int i = 0; i <= n; ++i) {
    const double u = 2 * M_PI * i / n;
    for (double w : {-0.3, 0.3}) {
      strip.add({(1 + w * std::cos(u / 2)) * std::cos(u), (1 + w * std::cos(u / 2)) * std::sin(u), w * std::sin(u / 2)});
    }
  }
  // The last column at the first column's positions, swapped (the half twist), bit for bit.
  strip.vertices[2 * n] = strip.vertices[1];
  strip.vertices[2 * n + 1] = strip.vertices[0];
  for (int i = 0; i < n; ++i) {
    const std::int64_t a = 2 * i, b = 2 * i + 1, c = 2 * i + 2, d = 2 * i + 3;
    strip.faces.push_back({a, c, d});
    strip.faces.push_back({a, d, b});
  }
  const IntakeResult kept = intake(strip, WeldMode::automatic);
  ASSERT_EQ(kept.mesh.components.size(), 1u);
  EXPECT_EQ(kept.mesh.components[0].boundary_loops, 1u);
  EXPECT_EQ(kept.report.coincident_vertices_kept, 2u);
  try {
    intake(strip, WeldMode::exact);
    ADD_FAILURE() << "a Moebius band was accepted";
  } catch (const InvalidMeshError& error) {
    EXPECT_NE(std::string(error.what()).find("non-orientable"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("weld=auto"), std::string::npos) << error.what();
  }
}

// weld=tolerance: panels whose shared rim was written with rounding differences (1e-9 apart) weld
// within the tolerance; auto, which needs bit-identical positions, leaves two pieces.
TEST(IntakeWeld, ToleranceWeldsPanelsWrittenWithRoundingDifferences) {
  Soup panels = square_grid(4);
  Soup right = testing::grid_surface(4, [](int i, int j) { return Vec3{1 + i / 4.0, j / 4.0 + (i == 0 ? 1e-9 : 0), 0}; }, true);
  panels.append(right);
  EXPECT_EQ(intake(panels, WeldMode::automatic).mesh.components.size(), 2u);
  const IntakeResult welded = intake(panels, WeldMode::tolerance);
  ASSERT_EQ(welded.mesh.components.size(), 1u);
  EXPECT_EQ(welded.mesh.components[0].boundary_loops, 1u);
  EXPECT_EQ(find_repair(welded.report, RepairKind::merged_vertices)->count, 5u);
  // A tolerance too small for the gap welds nothing.
  IntakeOptions options;
  options.weld = WeldMode::tolerance;
  options.weld_tolerance = 1e-12;
  EXPECT_EQ(build_mesh(panels.polygon_soup(), options).mesh.components.size(), 2u);
}

// An STL is welded exactly whatever weld says: its facets share no vertex as stored.
TEST(IntakeWeld, AnStlIsAlwaysWelded) {
  const std::string facet_a = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n";
  const std::string facet_b = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\n";
  for (WeldMode weld : {WeldMode::automatic, WeldMode::tolerance, WeldMode::exact, WeldMode::off}) {
    IntakeOptions options;
    options.weld = weld;
    EXPECT_EQ(build_mesh(read_stl("solid s\n" + facet_a + facet_b + "endsolid s\n"), options).mesh.topology.n_vertices(), 4u)
        << to_string(weld);
  }
}

TEST(IntakeWeld, ModesReadAndPrintByName) {
  for (WeldMode weld : {WeldMode::automatic, WeldMode::tolerance, WeldMode::exact, WeldMode::off}) {
    EXPECT_EQ(parse_weld_mode(to_string(weld)), weld);
  }
  EXPECT_STREQ(to_string(WeldMode::automatic), "auto");
  EXPECT_FALSE(parse_weld_mode("automatic").has_value());
}

}  // namespace
}  // namespace flatcut
