// A pattern made again from a job's input and its result document is the job's own: every pattern
// file renders byte for byte as it does from the job's result in memory, on meshes whose cleaning
// splits vertices (non-manifold input) and on ones with a marker; a document of another mesh is
// refused, naming what does not fit.
#include "document/stored_pattern.h"

#include <gtest/gtest.h>

#include <sstream>

#include "core/export/pattern_files.h"
#include "core/io/mesh_reader.h"
#include "document/result_json.h"

namespace flatcut::document {
namespace {

struct Files {
  std::string svg, obj, dxf, aama, marker;
};

Files render(const PatternView& pattern, const std::optional<Marker>& marker) {
  const PatternDrawing drawing(pattern);
  std::ostringstream svg, obj, dxf, aama, marker_svg;
  write_pattern_svg(svg, drawing, true);
  write_pattern_obj(obj, pattern);
  write_pattern_dxf(dxf, drawing);
  write_pattern_dxf_aama(aama, drawing);
  if (marker) write_marker_svg(marker_svg, drawing, *marker);
  return {svg.str(), obj.str(), dxf.str(), aama.str(), marker_svg.str()};
}

void expect_same_files_from_the_document(const std::string& mesh, const JobSettings& settings) {
  const PolygonSoup soup = read_mesh_file(std::string(FLATCUT_TEST_DATA) + "/" + mesh);
  const FlattenJobResult result = run_flatten_job(soup, flatten_options(settings));
  const PatternView pattern = pattern_view(settings, result, "job-1");
  std::optional<Marker> marker;
  if (settings.nest_width > 0) marker = nest_pattern(PatternDrawing(pattern), nest_options(settings));
  const nlohmann::json document = marker ? flatten_result_json(result, settings, *marker) : flatten_result_json(result, settings);

  const StoredPattern stored = stored_pattern(soup, settings, nlohmann::json::parse(document.dump()));
  EXPECT_EQ(stored.cut.seams.size(), result.cut.cut.seams.size()) << mesh;
  for (std::size_t k = 0; k < stored.cut.seams.size() && k < result.cut.cut.seams.size(); ++k) {
    EXPECT_EQ(stored.cut.seams[k].vertices, result.cut.cut.seams[k].vertices) << mesh << " seam " << k;
  }
  EXPECT_EQ(stored.cut.seam_edge, result.cut.cut.seam_edge) << mesh;
  EXPECT_EQ(stored.marker.has_value(), marker.has_value()) << mesh;
  const Files from_memory = render(pattern, marker), from_document = render(stored.view(settings, "job-1"), stored.marker);
  EXPECT_EQ(from_document.svg, from_memory.svg) << mesh;
  EXPECT_EQ(from_document.obj, from_memory.obj) << mesh;
  EXPECT_EQ(from_document.dxf, from_memory.dxf) << mesh;
  EXPECT_EQ(from_document.aama, from_memory.aama) << mesh;
  EXPECT_EQ(from_document.marker, from_memory.marker) << mesh;
}

TEST(StoredPattern, RendersAsTheJobsOwnResult) {
  JobSettings settings;
  expect_same_files_from_the_document("cow.obj", settings);
  settings.units = "cm";
  settings.seam_allowance = 0.5;
  expect_same_files_from_the_document("hemisphere.off", settings);
}

TEST(StoredPattern, RendersAsTheJobsOwnResultWhereCleaningSplitVertices) {
  expect_same_files_from_the_document("longsleeve.obj", JobSettings{});  // 102 non-manifold edges split
}

TEST(StoredPattern, CarriesTheMarker) {
  JobSettings settings;
  settings.nest_width = 300;
  expect_same_files_from_the_document("tshirt.obj", settings);
}

TEST(StoredPattern, RefusesTheDocumentOfAnotherMesh) {
  const PolygonSoup cow = read_mesh_file(std::string(FLATCUT_TEST_DATA) + "/cow.obj");
  const PolygonSoup hemisphere = read_mesh_file(std::string(FLATCUT_TEST_DATA) + "/hemisphere.off");
  const JobSettings settings;
  const nlohmann::json document = flatten_result_json(run_flatten_job(hemisphere, flatten_options(settings)), settings);
  try {
    (void)stored_pattern(cow, settings, document);
    FAIL() << "a document of another mesh was taken";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("does not fit the job's input"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace flatcut::document
