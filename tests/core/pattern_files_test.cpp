// The pattern files, read back by real readers: rsvg-convert renders the SVG, ezdxf opens the DXF and
// finds the outlines, the project's own intake reloads the OBJ with the same faces.
#include "core/export/pattern_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <unistd.h>

#include "analytic_meshes.h"
#include "core/io/obj_reader.h"
#include "core/pattern/darts.h"
#include "core/pipeline/flatten_pipeline.h"

namespace flatcut {
namespace {

class PatternFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::Soup soup = testing::cone(5, 16, 1.0, 0.8);
    testing::Soup cylinder = testing::open_cylinder(4, 12, 0.5, 1.0);
    for (auto& p : cylinder.vertices) p[0] += 4;
    soup.append(cylinder);
    result = run_flatten_job(soup.polygon_soup());
    view = std::make_unique<PatternView>(PatternView{result.cut.graph, result.cut.cut, result.cut.opened, result.positions,
                                                     result.flattening.uv, result.metrics, "mm"});
    directory = std::filesystem::temp_directory_path() /
                ("flatcut_pattern_files_" + std::to_string(getpid()) + "_" +
                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(directory);
  }
  void TearDown() override { std::filesystem::remove_all(directory); }

  std::size_t boundary_loops() const {
    std::size_t loops = 0;
    for (const ComponentInfo& piece : result.cut.opened.pieces) loops += piece.boundary_loops;
    return loops;
  }
  std::size_t boundary_edges() const {
    std::size_t edges = 0;
    for (auto h : result.cut.opened.topology.halfedges()) edges += h.is_boundary() ? 1 : 0;
    return edges;
  }

  FlattenJobResult result;
  std::unique_ptr<PatternView> view;
  std::filesystem::path directory;
};

int run(const std::string& command) { return WEXITSTATUS(std::system(command.c_str())); }

TEST_F(PatternFiles, SvgRendersWithRsvgConvert) {
  const auto svg = directory / "pattern.svg", png = directory / "pattern.png";
  std::ofstream(svg) << [&] {
    std::ostringstream out;
    write_pattern_svg(out, PatternDrawing(*view), true);
    return out.str();
  }();
  ASSERT_EQ(run("rsvg-convert -w 400 " + svg.string() + " -o " + png.string()), 0);
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
  std::ifstream text(svg);
  const std::string content((std::istreambuf_iterator<char>(text)), {});
  EXPECT_NE(content.find("mm\" height=\""), std::string::npos);  // true scale, in the mesh's units
}

// Within `text`, the values of `attribute` on the elements between `from` and the next `to`, counted.
std::map<std::string, std::size_t> attribute_values(const std::string& text, const std::string& from, const std::string& to,
                                                    const std::string& element, const std::string& attribute) {
  std::map<std::string, std::size_t> values;
  const std::size_t begin = text.find(from), end = text.find(to, begin);
  const std::string key = "<" + element + " " + attribute + "=\"";
  for (std::size_t at = text.find(key, begin); at < end; at = text.find(key, at + 1)) {
    const std::size_t start = at + key.size();
    ++values[text.substr(start, text.find('"', start) - start)];
  }
  return values;
}

// The seams are drawn in groups by reason (darts apart, whichever cut made them), each named in the
// legend below the pieces; the strain picture's scale is labelled in per cent at the bound.
TEST_F(PatternFiles, SvgDrawsSeamsByReasonWithALegendAndAStrainScale) {
  PatternView bounded = *view;
  bounded.strain_bound = 0.04;
  std::ostringstream out;
  write_pattern_svg(out, PatternDrawing(bounded), true);
  const std::string svg = out.str();
  // Expected, from the cut and its darts: per kind, the seam edges drawn (two outline edges each).
  const MeshGraph& graph = result.cut.graph;
  std::map<std::uint32_t, std::string> kind;  // per seam edge
  for (const Seam& seam : result.cut.cut.seams) {
    for (std::size_t i = 0; i + 1 < seam.vertices.size(); ++i) kind[graph.edge_between(seam.vertices[i], seam.vertices[i + 1])] = to_string(seam.reason);
  }
  for (const Dart& dart : find_darts(graph, result.cut.cut, result.cut.opened, result.flattening.uv)) {
    std::vector<std::uint32_t> run = result.cut.cut.seams[dart.seam].vertices;
    if (run.front() != dart.apex) std::reverse(run.begin(), run.end());
    for (std::size_t i = 0; i + 1 < run.size() && run[i] != dart.mouth; ++i) kind[graph.edge_between(run[i], run[i + 1])] = "dart";
  }
  std::map<std::string, std::size_t> expected;
  for (const auto& [edge, name] : kind) {
    if (!graph.boundary_edge[edge]) expected[name] += 2;
  }
  ASSERT_FALSE(expected.empty());
  std::map<std::string, std::size_t> drawn;
  for (std::size_t at = svg.find("<g data-reason=\""); at != std::string::npos; at = svg.find("<g data-reason=\"", at + 1)) {
    const std::size_t start = at + 16;
    const std::string name = svg.substr(start, svg.find('"', start) - start);
    const std::size_t end = svg.find("</g>", at);
    for (std::size_t line = svg.find("<line", at); line < end; line = svg.find("<line", line + 1)) ++drawn[name];
  }
  EXPECT_EQ(drawn, expected);
  std::map<std::string, std::size_t> legend = attribute_values(svg, "<g id=\"legend\"", "</g>", "line", "data-reason");
  for (auto& [name, count] : expected) count = 1;
  EXPECT_EQ(legend, expected);
  EXPECT_NE(svg.find(">4 % (bound)</text>"), std::string::npos);
  EXPECT_NE(svg.find(">8 % and over</text>"), std::string::npos);
  // It still renders.
  const auto svg_file = directory / "legend.svg", png = directory / "legend.png";
  std::ofstream(svg_file) << svg;
  EXPECT_EQ(run("rsvg-convert -w 200 " + svg_file.string() + " -o " + png.string()), 0);
}

// Units are the user's text: XML's special characters in them are escaped, so the SVG still renders.
TEST_F(PatternFiles, SvgEscapesTheUnits) {
  PatternView odd = *view;
  odd.units = "&<x>\"'";
  const auto svg = directory / "odd.svg", png = directory / "odd.png";
  std::ostringstream out;
  write_pattern_svg(out, PatternDrawing(odd), false);
  std::ofstream(svg) << out.str();
  EXPECT_NE(out.str().find("units &amp;&lt;x&gt;&quot;&apos;</title>"), std::string::npos);
  EXPECT_EQ(run("rsvg-convert -w 100 " + svg.string() + " -o " + png.string()), 0);
}

TEST_F(PatternFiles, DxfOpensWithEzdxfAndHoldsTheOutlines) {
  const auto dxf = directory / "pattern.dxf", report = directory / "report.txt";
  {
    std::ofstream out(dxf);
    write_pattern_dxf(out, PatternDrawing(*view));
  }
  const std::string script =
      "import ezdxf, sys\n"
      "doc = ezdxf.readfile(sys.argv[1])\n"
      "msp = doc.modelspace()\n"
      "polylines = [p for p in msp.query('POLYLINE') if p.dxf.layer == 'OUTLINE' and p.is_closed]\n"
      "seams = msp.query('LINE[layer==\"SEAM\"]')\n"
      "print(len(polylines), sum(len(list(p.vertices)) for p in polylines), len(seams))\n";
  const auto script_file = directory / "read.py";
  std::ofstream(script_file) << script;
  ASSERT_EQ(run("/usr/bin/python3 " + script_file.string() + " " + dxf.string() + " > " + report.string()), 0);
  std::ifstream in(report);
  std::size_t polylines = 0, vertices = 0, seam_lines = 0;
  in >> polylines >> vertices >> seam_lines;
  EXPECT_EQ(polylines, boundary_loops());
  EXPECT_EQ(vertices, boundary_edges());
  // Each seam edge is cut open into two outline edges, both drawn on the SEAM layer.
  std::size_t seam_edges = 0;
  for (bool seam : result.cut.cut.seam_edge) seam_edges += seam ? 1 : 0;
  EXPECT_EQ(seam_lines, 2 * seam_edges);
}

// With a seam allowance, each piece (a disk here) gets one closed cut line around its sew line, on the
// DXF's CUT layer and the SVG's cut-lines group, the sew line dashed inside it.
TEST_F(PatternFiles, CutLinesSurroundEachPieceWithASeamAllowance) {
  PatternView allowed = *view;
  allowed.seam_allowance = 0.05;
  const auto dxf = directory / "cut.dxf", report = directory / "report.txt";
  {
    std::ofstream out(dxf);
    write_pattern_dxf(out, PatternDrawing(allowed));
  }
  const std::string script =
      "import ezdxf, sys\n"
      "from shapely.geometry import Polygon\n"
      "msp = ezdxf.readfile(sys.argv[1]).modelspace()\n"
      "loops = lambda layer: [Polygon([(v.dxf.location.x, v.dxf.location.y) for v in p.vertices])\n"
      "                       for p in msp.query('POLYLINE') if p.dxf.layer == layer and p.is_closed]\n"
      "cuts, sews = loops('CUT'), loops('OUTLINE')\n"
      "inside = sum(1 for s in sews if any(c.buffer(1e-9).contains(s) and c.exterior.distance(s) > 0.049 for c in cuts))\n"
      "print(len(cuts), inside)\n";
  const auto script_file = directory / "read.py";
  std::ofstream(script_file) << script;
  ASSERT_EQ(run("/usr/bin/python3 " + script_file.string() + " " + dxf.string() + " > " + report.string()), 0);
  std::ifstream in(report);
  std::size_t cut_lines = 0, sew_lines_inside = 0;
  in >> cut_lines >> sew_lines_inside;
  EXPECT_EQ(cut_lines, result.cut.opened.pieces.size());
  EXPECT_EQ(sew_lines_inside, boundary_loops());
  std::ostringstream svg;
  write_pattern_svg(svg, PatternDrawing(allowed));
  EXPECT_NE(svg.str().find("<g id=\"cut-lines\""), std::string::npos);
  EXPECT_NE(svg.str().find("stroke-dasharray"), std::string::npos);
  std::ostringstream plain;
  write_pattern_svg(plain, PatternDrawing(*view));
  EXPECT_EQ(plain.str().find("cut-lines"), std::string::npos);
}

double distance_to_loops(const Vec2& p, const std::vector<std::vector<Vec2>>& loops) {
  double nearest = INFINITY;
  for (const auto& loop : loops) {
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Vec2 &a = loop[i], &b = loop[(i + 1) % loop.size()];
      const double dx = b[0] - a[0], dy = b[1] - a[1], length2 = dx * dx + dy * dy;
      const double t = length2 > 0 ? std::clamp(((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2, 0.0, 1.0) : 0.0;
      nearest = std::min(nearest, std::hypot(a[0] + t * dx - p[0], a[1] + t * dy - p[1]));
    }
  }
  return nearest;
}

// The hems (the cone's rim, the cylinder's ends) and one seam with allowances of their own: the cut
// line lies at each edge's allowance from it (the median over each kind of edge, to 1 %), and that
// seam's notches reach half its allowance out.
TEST_F(PatternFiles, HemsAndASeamHaveAllowancesOfTheirOwn) {
  PatternView allowed = *view;
  allowed.seam_allowance = 0.04;
  allowed.hem_allowance = 0.12;
  allowed.seam_allowances = {{0, 0.08}};
  const PatternDrawing drawing(allowed);
  ASSERT_TRUE(drawing.has_allowance);
  std::vector<bool> on_seam_0(result.cut.graph.edge_count(), false);
  const auto& path = result.cut.cut.seams.at(0).vertices;
  for (std::size_t i = 1; i < path.size(); ++i) on_seam_0[result.cut.graph.edge_between(path[i - 1], path[i])] = true;
  std::map<double, std::vector<double>> distances;  // by the allowance the edge should have
  for (std::size_t l = 0, e = 0; l < drawing.loops.size(); ++l) {
    for (std::size_t i = 0; i < drawing.loops[l].size(); ++i, ++e) {
      const OutlineEdge& edge = drawing.edges[e];
      const std::uint32_t mesh_edge = result.cut.graph.edge_between(result.cut.opened.source_vertex[edge.from], result.cut.opened.source_vertex[edge.to]);
      const double expected = !edge.seam ? 0.12 : on_seam_0[mesh_edge] ? 0.08 : 0.04;
      EXPECT_EQ(drawing.edge_allowance[e], expected);
      const Vec2 &a = allowed.uv[edge.from], &b = allowed.uv[edge.to];
      distances[expected].push_back(distance_to_loops({(a[0] + b[0]) / 2, (a[1] + b[1]) / 2}, drawing.cut_lines[drawing.loop_piece[l]]));
    }
  }
  ASSERT_EQ(distances.size(), 3u);
  for (auto& [allowance, found] : distances) {
    std::nth_element(found.begin(), found.begin() + found.size() / 2, found.end());
    EXPECT_NEAR(found[found.size() / 2], allowance, 0.01 * allowance) << allowance << " over " << found.size() << " edges";
  }
  std::size_t seam_0_notches = 0;
  for (const Notch& notch : drawing.notches) seam_0_notches += notch.allowance == 0.08 ? 1 : 0;
  EXPECT_GT(seam_0_notches, 0u);
}

// A flat quadrilateral with no symmetry of its own, and beside it its mirror image (a left and a right
// panel, both front up) or a turned copy of it: the mirror image pairs with it, the turned copy does
// not (a mirrored copy turned face down would flatten to the same piece, and does not either).
TEST(PatternPieces, AMirroredPairIsLabelledAsOne) {
  // The mirror image keeps its front up (+z) as a right panel does: its faces wound the other way.
  const auto panel = [](double flip, double turn, double shift, bool front_up = true) {
    testing::Soup soup = testing::grid_surface(8, [=](int i, int j) {
      const double u = i / 8.0, v = j / 8.0;
      // Bilinear over the corners (0, 0), (3, 0), (2.5, 1.5), (0, 2).
      const double x = 3 * u * (1 - v) + 2.5 * u * v, y = 1.5 * u * v + 2 * (1 - u) * v;
      return Vec3{shift + flip * (std::cos(turn) * x - std::sin(turn) * y), std::sin(turn) * x + std::cos(turn) * y, 0.0};
    }, true);
    if (flip < 0 && front_up) {
      for (auto& face : soup.faces) std::reverse(face.begin(), face.end());
    }
    return soup;
  };
  const auto labels_of = [](testing::Soup soup) {
    const FlattenJobResult result = run_flatten_job(soup.polygon_soup());
    const PatternView view{result.cut.graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv,
                           result.metrics, "mm"};
    const PatternDrawing drawing(view);
    std::vector<std::string> lines;
    for (const PieceLabel& label : drawing.labels) lines.push_back(label.lines[1]);
    return lines;
  };
  testing::Soup mirrored = panel(1.0, 0.0, 0.0);
  mirrored.append(panel(-1.0, 0.3, 10.0));
  EXPECT_EQ(labels_of(mirrored), (std::vector<std::string>{"cut 1, pair with P2 mirrored", "cut 1, pair with P1 mirrored"}));
  testing::Soup turned = panel(1.0, 0.0, 0.0);
  turned.append(panel(1.0, 0.3, 10.0));
  EXPECT_EQ(labels_of(turned), (std::vector<std::string>{"cut 1", "cut 1"}));
  testing::Soup face_down = panel(1.0, 0.0, 0.0);
  face_down.append(panel(-1.0, 0.3, 10.0, false));
  EXPECT_EQ(labels_of(face_down), (std::vector<std::string>{"cut 1", "cut 1"}));
}

TEST_F(PatternFiles, ObjReloadsThroughTheIntakeWithTheSameFaces) {
  std::ostringstream out;
  write_pattern_obj(out, *view);
  const PolygonSoup reloaded = read_obj(out.str());
  ASSERT_EQ(reloaded.polygon_count(), result.cut.opened.faces.size());
  for (std::size_t f = 0; f < reloaded.polygon_count(); f += 5) {
    // Face f of the file is a face of the opened mesh in piece order; its corners are opened vertices.
    for (std::int64_t corner : reloaded.polygon(f)) EXPECT_LT(static_cast<std::size_t>(corner), result.positions.size());
  }
  // Welding the seams shut gives back the cleaned mesh's faces, corner positions and all.
  const IntakeResult intake = build_mesh(reloaded);
  EXPECT_EQ(intake.mesh.topology.n_faces(), result.cut.graph.face_count());
  EXPECT_EQ(intake.mesh.topology.n_vertices(), result.cut.graph.vertex_count());
  EXPECT_EQ(intake.mesh.components.size(), result.cut.graph.component_count());
}

}  // namespace
}  // namespace flatcut
