#include "core/mesh/intake.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <random>

#include "analytic_meshes.h"
#include "core/io/mesh_reader.h"
#include "core/io/obj_reader.h"
#include "core/io/stl_reader.h"
#include "expect_error.h"
#include "intake_report.h"

namespace flatcut {
namespace {

using testing::find_defect;
using testing::find_repair;

IntakeResult intake_obj(const std::string& obj, IntakeMode mode = IntakeMode::repair) {
  IntakeOptions options;
  options.mode = mode;
  return build_mesh(read_obj(obj), options);
}

// Refused with `kind` among the defects; returns the defect for closer checks.
Defect expect_refused(const std::string& obj, DefectKind kind, IntakeMode mode = IntakeMode::repair) {
  try {
    intake_obj(obj, mode);
  } catch (const InvalidMeshError& error) {
    for (const Defect& d : error.defects()) {
      if (d.kind == kind) {
        EXPECT_NE(std::string(error.what()).find(d.detail), std::string::npos) << error.what();
        return d;
      }
    }
    ADD_FAILURE() << "refused, but without " << to_string(kind) << ": " << error.what();
    return {};
  }
  ADD_FAILURE() << "expected the mesh to be refused with " << to_string(kind);
  return {};
}

// Two triangles forming a unit square: a clean disk.
const std::string square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";
// A closed tetrahedron.
const std::string tetrahedron = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";

TEST(Intake, CleanMeshPassesStrictModeUnchanged) {
  const IntakeResult result = intake_obj(square, IntakeMode::strict);
  EXPECT_TRUE(result.report.defects.empty());
  EXPECT_TRUE(result.report.repairs.empty());
  ASSERT_EQ(result.mesh.components.size(), 1u);
  const ComponentInfo& disk = result.mesh.components[0];
  EXPECT_EQ(disk.vertices, 4u);
  EXPECT_EQ(disk.edges, 5u);
  EXPECT_EQ(disk.boundary_loops, 1u);
  EXPECT_EQ(disk.euler_characteristic, 1);
  EXPECT_EQ(disk.genus, 0);
  EXPECT_EQ(result.mesh.source_face, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(result.mesh.source_vertex, (std::vector<std::uint32_t>{0, 1, 2, 3}));
}

TEST(Intake, ClosedSurfaceHasEulerCharacteristicTwo) {
  const IntakeResult result = intake_obj(tetrahedron, IntakeMode::strict);
  ASSERT_EQ(result.mesh.components.size(), 1u);
  EXPECT_EQ(result.mesh.components[0].boundary_loops, 0u);
  EXPECT_EQ(result.mesh.components[0].euler_characteristic, 2);
  EXPECT_EQ(result.mesh.components[0].genus, 0);
}

TEST(Intake, RefusesAMeshWithoutFaces) {
  testing::expect_error([] { intake_obj("v 0 0 0\nv 1 0 0\n"); }, "empty-mesh", "no faces (2 vertices)");
}

TEST(Intake, RefusesOutOfRangeIndicesNamingFaceLineAndIndexAsWritten) {
  const Defect d = expect_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n", DefectKind::index_out_of_range);
  EXPECT_EQ(d.elements.faces, (std::vector<std::uint32_t>{1}));
  EXPECT_EQ(d.detail, "face 1 (line 5): vertex index 9 is out of range; the mesh has 3 vertices (1 to 3)");
  // Past 2^32: kept as 64 bits, so it cannot wrap onto a real vertex.
  expect_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967297\n", DefectKind::index_out_of_range);
  const PolygonSoup arrays = soup_from_arrays(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                                              std::vector<std::vector<std::int64_t>>{{0, 1, -1}});
  testing::expect_error([&] { build_mesh(arrays); }, "invalid-mesh", "face 0: vertex index -1 is out of range");
}

TEST(Intake, RefusesNonFiniteAndOverflowingCoordinatesNamingTheVertex) {
  Defect d = expect_refused("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", DefectKind::non_finite_coordinate);
  EXPECT_EQ(d.elements.vertices, (std::vector<std::uint32_t>{1}));
  EXPECT_NE(d.detail.find("vertex 1 (line 2)"), std::string::npos);
  expect_refused("v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n", DefectKind::non_finite_coordinate);
  d = expect_refused("v 0 0 0\nv 1 0 0\nv 0 1e39 0\nf 1 2 3\n", DefectKind::coordinate_out_of_range);
  EXPECT_EQ(d.elements.vertices, (std::vector<std::uint32_t>{2}));
}

TEST(Intake, DropsFacesWithARepeatedVertex) {
  const std::string obj = square + "f 1 1 2\n";
  const Defect d = expect_refused(obj, DefectKind::repeated_vertex, IntakeMode::strict);
  EXPECT_EQ(d.detail, "face 2 (line 7) uses vertex 0 twice");
  const IntakeResult repaired = intake_obj(obj);
  EXPECT_EQ(repaired.mesh.topology.n_faces(), 2u);
  const Repair* drop = find_repair(repaired.report, RepairKind::dropped_degenerate);
  ASSERT_NE(drop, nullptr);
  EXPECT_EQ(drop->elements.faces, (std::vector<std::uint32_t>{2}));
}

TEST(Intake, DropsZeroAreaFaces) {
  const std::string obj = square + "v 2 0 0\nf 1 2 5\n";  // corners 0, 1, 4 are collinear
  const Defect d = expect_refused(obj, DefectKind::zero_area_face, IntakeMode::strict);
  EXPECT_EQ(d.elements.faces, (std::vector<std::uint32_t>{2}));
  EXPECT_EQ(d.detail, "face 2 (line 8) has zero area");
  const IntakeResult repaired = intake_obj(obj);
  EXPECT_EQ(repaired.mesh.topology.n_faces(), 2u);
  // Vertex 4 is no longer used by any face: removed, not reported as unreferenced in the input.
  EXPECT_EQ(find_defect(repaired.report, DefectKind::unreferenced_vertex), nullptr);
  EXPECT_EQ(find_repair(repaired.report, RepairKind::removed_unreferenced)->elements.vertices,
            (std::vector<std::uint32_t>{4}));
}

TEST(Intake, DropsDuplicateFacesInEitherOrientation) {
  const std::string obj = square + "f 3 2 1\nf 1 3 4\n";
  const Defect d = expect_refused(obj, DefectKind::duplicate_face, IntakeMode::strict);
  EXPECT_EQ(d.count, 2u);
  EXPECT_EQ(d.elements.faces, (std::vector<std::uint32_t>{2, 3}));
  EXPECT_EQ(d.detail, "face 2 (line 7) repeats the vertices of an earlier face");
  const IntakeResult repaired = intake_obj(obj);
  EXPECT_EQ(repaired.mesh.source_face, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(find_repair(repaired.report, RepairKind::dropped_duplicate_faces)->count, 2u);
}

// A 3×3 grid of unit squares, two triangles each (faces 0-17), the middle square (faces 8, 9) stored a
// second time with the other diagonal (faces 18, 19, the last two lines).
std::string grid_with_middle_square_twice() {
  std::string obj;
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) obj += "v " + std::to_string(i) + " " + std::to_string(j) + " 0\n";
  }
  auto id = [](int i, int j) { return std::to_string(1 + i + 4 * j); };
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      obj += "f " + id(i, j) + " " + id(i + 1, j) + " " + id(i + 1, j + 1) + "\n";
      obj += "f " + id(i, j) + " " + id(i + 1, j + 1) + " " + id(i, j + 1) + "\n";
    }
  }
  return obj + "f 6 7 10\nf 7 11 10\n";
}

TEST(Intake, DropsAPatchThatRepeatsAPolygonTriangulatedTheOtherWay) {
  const std::string obj = grid_with_middle_square_twice();
  const Defect d = expect_refused(obj, DefectKind::duplicate_patch, IntakeMode::strict);
  EXPECT_EQ(d.count, 1u);
  EXPECT_EQ(d.elements.faces, (std::vector<std::uint32_t>{18, 19}));
  EXPECT_EQ(d.detail, "face 18 (line 35) and 1 face joined to it span the same polygon as face 8 (line 25), "
                      "triangulated another way");
  const IntakeResult repaired = intake_obj(obj);
  const Repair* dropped = find_repair(repaired.report, RepairKind::dropped_duplicate_patches);
  ASSERT_NE(dropped, nullptr);
  EXPECT_EQ(dropped->count, 2u);
  // Without the copy the square's edges are ordinary again: one plate, no split edge, no crumb.
  EXPECT_EQ(find_repair(repaired.report, RepairKind::split_nonmanifold_edges), nullptr);
  ASSERT_EQ(repaired.mesh.components.size(), 1u);
  EXPECT_EQ(repaired.mesh.components[0].faces, 18u);
  EXPECT_EQ(repaired.mesh.components[0].boundary_loops, 1u);
}

// A tent over the middle square (four faces around a raised vertex) has the square's rim but a vertex
// of its own: another surface, kept.
TEST(Intake, KeepsAPatchWithTheSameRimAndOtherVertices) {
  const std::string grid = grid_with_middle_square_twice();
  const std::string obj =
      grid.substr(0, grid.rfind("f 6 7 10")) + "v 1.5 1.5 0.5\nf 6 7 17\nf 7 11 17\nf 11 10 17\nf 10 6 17\n";
  const IntakeResult result = intake_obj(obj);
  EXPECT_EQ(find_defect(result.report, DefectKind::duplicate_patch), nullptr);
  EXPECT_EQ(result.mesh.topology.n_faces(), 22u);
}

TEST(Intake, WeldsDuplicatePositions) {
  // The square's second triangle uses its own copies of two corners.
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 0\nv 1 1 0\nf 1 2 3\nf 5 6 4\n";
  const Defect d = expect_refused(obj, DefectKind::duplicate_vertex_position, IntakeMode::strict);
  EXPECT_EQ(d.elements.vertices, (std::vector<std::uint32_t>{4, 5}));
  EXPECT_EQ(d.detail, "vertex 4 (line 5) has the same position as vertex 0 (line 1)");
  const IntakeResult repaired = intake_obj(obj);
  EXPECT_EQ(repaired.mesh.topology.n_vertices(), 4u);
  EXPECT_EQ(repaired.mesh.components.size(), 1u);
  EXPECT_EQ(repaired.mesh.components[0].boundary_loops, 1u);
}

TEST(Intake, WeldingAnStlIsNotADefectEvenInStrictMode) {
  const std::string facet_a = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n";
  const std::string facet_b = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\n";
  IntakeOptions strict;
  strict.mode = IntakeMode::strict;
  const IntakeResult result = build_mesh(read_stl("solid s\n" + facet_a + facet_b + "endsolid s\n"), strict);
  EXPECT_TRUE(result.report.defects.empty());
  EXPECT_EQ(result.mesh.topology.n_vertices(), 4u);
  EXPECT_EQ(build_mesh(read_stl("solid s\n" + facet_a + facet_b + "endsolid s\n")).report.repairs[0].count, 2u);
}

TEST(Intake, RemovesUnreferencedVerticesKeepingTheUsersNumbering) {
  const std::string obj = "v 9 9 9\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 2 3 4\nf 2 4 5\n";
  const Defect d = expect_refused(obj, DefectKind::unreferenced_vertex, IntakeMode::strict);
  EXPECT_EQ(d.elements.vertices, (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(d.detail, "vertex 0 (line 1) is used by no face");
  const IntakeResult repaired = intake_obj(obj);
  EXPECT_EQ(repaired.mesh.source_vertex, (std::vector<std::uint32_t>{1, 2, 3, 4}));
  EXPECT_EQ(repaired.mesh.topology.n_faces(), 2u);
}

TEST(Intake, SplitsNonManifoldEdgesIntoSheets) {
  // Three triangles on the edge 1-2 (a "book" with three pages).
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n";
  const Defect d = expect_refused(obj, DefectKind::non_manifold_edge, IntakeMode::strict);
  EXPECT_EQ(d.elements.edges, (std::vector<std::array<std::uint32_t, 2>>{{0, 1}}));
  EXPECT_EQ(d.detail, "edge 0-1 is shared by 3 faces");
  // Issue 22: faces 1 and 2 lie flat across the edge (y > 0 and y < 0, run over it both ways), so they
  // stay one sheet; the upright face 3 is detached.
  const IntakeResult repaired = intake_obj(obj);
  EXPECT_EQ(repaired.mesh.topology.n_faces(), 3u);
  ASSERT_EQ(repaired.mesh.components.size(), 2u);
  EXPECT_EQ(repaired.mesh.face_component[0], repaired.mesh.face_component[1]);
  EXPECT_NE(repaired.mesh.face_component[0], repaired.mesh.face_component[2]);
  EXPECT_EQ(find_defect(repaired.report, DefectKind::non_manifold_vertex), nullptr);
  for (auto v : repaired.mesh.topology.vertices()) EXPECT_TRUE(repaired.mesh.topology.is_manifold(v));
}

// Issue 22: a sheet with a square hole and two caps over the hole sharing its rim (a pocket's two
// layers on a garment): at each rim edge three faces meet, and the caps open within a few degrees of
// each other, flatter one or the other depending on the edge. The sheet must continue into one whole
// cap, the other detached whole, rather than be stitched to some faces of each.
TEST(Intake, SheetsAgreeAlongAJunctionLine) {
  std::string obj;
  auto id = [](int i, int j) { return 1 + 7 * j + i; };
  for (int j = 0; j <= 6; ++j) {
    for (int i = 0; i <= 6; ++i) obj += "v " + std::to_string(i) + " " + std::to_string(j) + " 0\n";
  }
  obj += "v 3 3 0.3\nv 3.6 3 0.3\n";  // the caps' apexes: 50 and 51
  for (int j = 0; j < 6; ++j) {
    for (int i = 0; i < 6; ++i) {
      if (i >= 2 && i < 4 && j >= 2 && j < 4) continue;  // the hole
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      obj += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
      obj += "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
    }
  }
  const int rim[] = {id(2, 2), id(3, 2), id(4, 2), id(4, 3), id(4, 4), id(3, 4), id(2, 4), id(2, 3)};
  for (int apex : {50, 51}) {
    for (int k = 0; k < 8; ++k) {
      obj += "f " + std::to_string(rim[k]) + " " + std::to_string(rim[(k + 1) % 8]) + " " + std::to_string(apex) + "\n";
    }
  }
  const IntakeResult result = intake_obj(obj);
  ASSERT_EQ(result.mesh.components.size(), 2u);
  const std::size_t sheet_faces = 2 * 32;  // the 6 x 6 cells but the 4 of the hole
  const std::uint32_t sheet = result.mesh.face_component[0];
  // One cap joined to the sheet, all of it; the other on its own.
  std::size_t with_sheet[2] = {0, 0};
  for (std::size_t f = 0; f < result.mesh.face_component.size(); ++f) {
    const std::uint32_t source = result.mesh.source_face[f];
    if (source >= sheet_faces) with_sheet[(source - sheet_faces) / 8] += result.mesh.face_component[f] == sheet;
  }
  EXPECT_TRUE((with_sheet[0] == 8 && with_sheet[1] == 0) || (with_sheet[0] == 0 && with_sheet[1] == 8))
      << with_sheet[0] << " and " << with_sheet[1] << " faces of the caps joined to the sheet";
  for (auto v : result.mesh.topology.vertices()) EXPECT_TRUE(result.mesh.topology.is_manifold(v));
  EXPECT_EQ(find_defect(result.report, DefectKind::non_manifold_vertex), nullptr);
}

TEST(Intake, SplitsBowtieVertices) {
  // Two triangles meeting only at vertex 0.
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\nf 1 2 3\nf 1 4 5\n";
  const Defect d = expect_refused(obj, DefectKind::non_manifold_vertex, IntakeMode::strict);
  EXPECT_EQ(d.elements.vertices, (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(d.detail, "vertex 0 (line 1) joins 2 separate fans of faces (a bowtie or pinch)");
  const IntakeResult repaired = intake_obj(obj);
  EXPECT_EQ(repaired.mesh.topology.n_vertices(), 6u);
  EXPECT_EQ(repaired.mesh.source_vertex, (std::vector<std::uint32_t>{0, 0, 1, 2, 3, 4}));
  EXPECT_EQ(repaired.mesh.components.size(), 2u);
}

TEST(Intake, ReorientsTheMinorityOfFaces) {
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 4 3 1\nf 2 5 3\n";
  const Defect d = expect_refused(obj, DefectKind::inconsistent_orientation, IntakeMode::strict);
  EXPECT_EQ(d.detail, "face 0 (line 6) and face 1 (line 7) run over their shared edge in the same direction");
  const IntakeResult repaired = intake_obj(obj);
  EXPECT_EQ(find_repair(repaired.report, RepairKind::reoriented_faces)->elements.faces,
            (std::vector<std::uint32_t>{1}));
  EXPECT_EQ(repaired.mesh.components.size(), 1u);
  EXPECT_EQ(repaired.mesh.components[0].boundary_loops, 1u);
}

// A Moebius band of 5 quads (10 triangles): the strip 0..9 closes with a half twist.
std::string moebius_obj() {
  std::string obj;
  const int n = 5;
  for (int i = 0; i < n; ++i) {
    const double angle = 2.0 * 3.14159265358979 * i / n;
    for (int side : {-1, 1}) {
      const double w = 0.3 * side * std::cos(angle / 2), h = 0.3 * side * std::sin(angle / 2);
      obj += "v " + std::to_string((1 + w) * std::cos(angle)) + " " + std::to_string((1 + w) * std::sin(angle)) +
             " " + std::to_string(h) + "\n";
    }
  }
  for (int i = 0; i < n; ++i) {
    int a = 2 * i + 1, b = 2 * i + 2, c = 2 * ((i + 1) % n) + 1, d = 2 * ((i + 1) % n) + 2;
    if (i == n - 1) std::swap(c, d);  // the half twist
    obj += "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(b) + "\n";
    obj += "f " + std::to_string(b) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
  }
  return obj;
}

TEST(Intake, RefusesNonOrientablePieces) {
  const Defect d = expect_refused(moebius_obj(), DefectKind::non_orientable);
  EXPECT_NE(d.detail.find("non-orientable"), std::string::npos);
  EXPECT_EQ(d.elements.faces.size(), 1u);
}

TEST(Intake, TriangulatesPolygonsAndMapsTrianglesBackToThem) {
  // A convex quad and a pentagon; the quad is split along its shorter diagonal 1-3.
  const std::string obj = "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 0 1 0\nv -1 0.5 0\nf 1 2 3 4\nf 1 4 5\n";
  const IntakeResult result = intake_obj(obj, IntakeMode::strict);
  EXPECT_EQ(result.mesh.source_face, (std::vector<std::uint32_t>{0, 0, 1}));
  const std::string pentagon = "v 0 0 0\nv 1 0 0\nv 1.5 1 0\nv 0.5 1.5 0\nv -0.5 1 0\nf 1 2 3 4 5\n";
  const IntakeResult fan = intake_obj(pentagon);
  EXPECT_EQ(fan.mesh.topology.n_faces(), 3u);
  EXPECT_EQ(find_repair(fan.report, RepairKind::triangulated_polygons)->elements.faces, (std::vector<std::uint32_t>{0}));
}

TEST(Intake, SplitsAConcaveQuadAlongItsInnerDiagonal) {
  // Dart: vertex 3 (0-based) is reflex; only the diagonal 1-3 lies inside.
  const std::string obj = "v 0 0 0\nv 4 0 0\nv 2 4 0\nv 2 1 0\nf 1 2 3 4\n";
  const IntakeResult result = intake_obj(obj);
  ASSERT_EQ(result.mesh.topology.n_faces(), 2u);
  for (auto f : result.mesh.topology.faces()) {
    EXPECT_GT(result.mesh.topology.calc_face_normal(f)[2], 0.0);
  }
}

TEST(Intake, LabelsSeveralComponents) {
  const std::string obj = square + "v 5 0 0\nv 6 0 0\nv 5 1 0\nf 5 6 7\n";
  const IntakeResult result = intake_obj(obj, IntakeMode::strict);
  ASSERT_EQ(result.mesh.components.size(), 2u);
  EXPECT_EQ(result.mesh.face_component, (std::vector<std::uint32_t>{0, 0, 1}));
  EXPECT_EQ(result.mesh.components[1].faces, 1u);
}

TEST(Intake, ReportsGenusOfATorus) {
  std::string obj;
  const int rings = 8, sides = 6;
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < sides; ++j) {
      const double u = 2 * 3.14159265358979 * i / rings, v = 2 * 3.14159265358979 * j / sides;
      obj += "v " + std::to_string((2 + std::cos(v)) * std::cos(u)) + " " +
             std::to_string((2 + std::cos(v)) * std::sin(u)) + " " + std::to_string(std::sin(v)) + "\n";
    }
  }
  auto id = [&](int i, int j) { return std::to_string((i % rings) * sides + (j % sides) + 1); };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < sides; ++j) obj += "f " + id(i, j) + " " + id(i + 1, j) + " " + id(i + 1, j + 1) + " " + id(i, j + 1) + "\n";
  }
  const IntakeResult result = intake_obj(obj, IntakeMode::strict);
  ASSERT_EQ(result.mesh.components.size(), 1u);
  EXPECT_EQ(result.mesh.components[0].euler_characteristic, 0);
  EXPECT_EQ(result.mesh.components[0].genus, 1);
}

TEST(Intake, RefusesACleanedMeshOverTheFaceCap) {
  IntakeOptions options;
  options.limits.max_faces = 2;
  // One quad and one triangle: 2 polygons in the file, 3 triangles once split.
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3 4\nf 2 5 3\n";
  testing::expect_error([&] { build_mesh(read_obj(obj), options); }, "mesh-too-large",
                        "the triangulated mesh has 3 faces, over the limit of 2");
}

// The intake writes OpenMesh's connectivity itself (intake_topology.cpp); it must be exactly what
// OpenMesh's add_face makes of the same faces in the same order: edge numbering, next and previous
// links, the vertices' and faces' halfedges, so that circulators start where they always did.
void expect_connectivity_of_add_face(const TriMesh& mesh, const std::string& name) {
  TriMesh reference;
  for (auto v : mesh.vertices()) reference.add_vertex(mesh.point(v));
  for (auto f : mesh.faces()) {
    const auto h = mesh.halfedge_handle(f);  // add_face gives a face the halfedge from its last corner
    ASSERT_TRUE(reference.add_face(mesh.to_vertex_handle(h), mesh.to_vertex_handle(mesh.next_halfedge_handle(h)),
                                   mesh.from_vertex_handle(h)).is_valid()) << name << ": face " << f.idx();
  }
  ASSERT_EQ(mesh.n_edges(), reference.n_edges()) << name;
  std::size_t differences = 0;
  for (auto v : mesh.vertices()) differences += mesh.halfedge_handle(v) != reference.halfedge_handle(v);
  for (auto h : mesh.halfedges()) {
    differences += mesh.to_vertex_handle(h) != reference.to_vertex_handle(h);
    differences += mesh.next_halfedge_handle(h) != reference.next_halfedge_handle(h);
    differences += mesh.prev_halfedge_handle(h) != reference.prev_halfedge_handle(h);
    differences += mesh.face_handle(h) != reference.face_handle(h);
  }
  for (auto f : mesh.faces()) differences += mesh.halfedge_handle(f) != reference.halfedge_handle(f);
  EXPECT_EQ(differences, 0u) << name;
}

TEST(Intake, BuildsTheConnectivityOpenMeshsAddFaceBuilds) {
  const std::filesystem::path data = FLATCUT_TEST_DATA;
  for (const char* file : {"cow.obj", "teapot.obj", "longsleeve.obj", "tshirt.obj", "beetle.off", "Vase.stl"}) {
    expect_connectivity_of_add_face(build_mesh(read_mesh_file(data / file)).mesh.topology, file);
  }
  expect_connectivity_of_add_face(build_mesh(testing::quantised_sphere(60, 120, 1e-2).polygon_soup()).mesh.topology,
                                  "quantised sphere");
  // Faces in a random order make add_face join patches that met late (its relinking), which a mesh
  // stored strip by strip never needs.
  for (const char* file : {"cow.obj", "longsleeve.obj"}) {
    PolygonSoup soup = read_mesh_file(data / file);
    std::vector<std::uint32_t> order(soup.polygon_count());
    std::iota(order.begin(), order.end(), 0u);
    std::shuffle(order.begin(), order.end(), std::mt19937(7));
    testing::Soup shuffled;
    shuffled.vertices = soup.positions;
    for (std::uint32_t p : order) {
      const auto corners = soup.polygon(p);
      shuffled.faces.emplace_back(corners.begin(), corners.end());
    }
    expect_connectivity_of_add_face(build_mesh(shuffled.polygon_soup()).mesh.topology, std::string(file) + " shuffled");
  }
}

}  // namespace
}  // namespace flatcut
