// Rendering a finished job's result files, one format at a time (server/api/result_files.cpp): the
// document, as a worker does after every job, each pattern file, and the pattern made again from the
// job's input and document, which a pattern file's first request adds to its drawing. On the load
// benchmark's 6 x 6 patch, where rendering is a large share of the job, and on the cow.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/io/mesh_reader.h"
#include "core/export/pattern_files.h"
#include "core/export/pattern_print.h"
#include "core/pipeline/flatten_pipeline.h"
#include "document/result_json.h"
#include "document/stored_pattern.h"
#include "server/api/result_files.h"
#include "server/proto/result_proto.h"

namespace {

using namespace flatcut;

// The load benchmark's patch (tests/clients/curved_patch.py): an n x n grid bent into a bump.
PolygonSoup curved_patch(int n) {
  PolygonSoup soup;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) soup.positions.push_back({double(i), double(j), 0.3 * std::sin(i * 0.5) * std::cos(j * 0.5)});
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const std::int64_t a = i * (n + 1) + j;
      for (const auto& face : {std::array{a, a + n + 1, a + n + 2}, std::array{a, a + n + 2, a + 1}}) {
        soup.polygon_vertices.insert(soup.polygon_vertices.end(), face.begin(), face.end());
        soup.polygon_offsets.push_back(soup.polygon_vertices.size());
      }
    }
  }
  return soup;
}

enum Format { json, protobuf, svg, obj, dxf, dxf_aama, pdf, drawing, stored, first_svg };

void BM_Render(benchmark::State& state) {
  const PolygonSoup soup = state.range(1) == 0 ? curved_patch(6) : read_mesh_file(std::filesystem::path(FLATCUT_TEST_DATA) / "cow.obj");
  const document::JobSettings settings;
  const FlattenJobResult result = run_flatten_job(soup, settings.options);
  const nlohmann::json document = flatten_result_json(result, settings);
  const std::string document_text = document.dump();
  // The job's input as the service stores it: the mesh as an OBJ upload.
  std::ostringstream obj_text;
  obj_text.precision(17);
  for (const Vec3& p : soup.positions) obj_text << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for (std::size_t f = 0; f + 1 < soup.polygon_offsets.size(); ++f) {
    obj_text << 'f';
    for (std::size_t i = soup.polygon_offsets[f]; i < soup.polygon_offsets[f + 1]; ++i) obj_text << ' ' << soup.polygon_vertices[i] + 1;
    obj_text << '\n';
  }
  const jobs::JobInput input{"model/obj", {}, obj_text.str()};
  const PatternView pattern{result.cut.graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv, result.metrics, settings.units};
  std::size_t bytes = 0;
  for (auto _ : state) {
    std::string file;
    switch (static_cast<Format>(state.range(0))) {
      case json: file = flatten_result_json(result, settings).dump(); break;
      case protobuf: file = proto::encode_result(document); break;  // from the document, as the worker does
      case svg: { std::ostringstream out; write_pattern_svg(out, PatternDrawing(pattern), true); file = out.str(); break; }
      case obj: { std::ostringstream out; write_pattern_obj(out, pattern); file = out.str(); break; }
      case dxf: { std::ostringstream out; write_pattern_dxf(out, PatternDrawing(pattern)); file = out.str(); break; }
      case dxf_aama: { std::ostringstream out; write_pattern_dxf_aama(out, PatternDrawing(pattern)); file = out.str(); break; }
      case pdf: { std::ostringstream out; write_pattern_pdf(out, PatternDrawing(pattern), {}); file = out.str(); break; }
      case drawing: { const PatternDrawing drawn(pattern); file.assign(drawn.labels.size(), 'x'); break; }
      case stored: {
        const document::StoredPattern again = document::stored_pattern(soup, settings, nlohmann::json::parse(document_text));
        file.assign(again.uv.size(), 'x');
        break;
      }
      case first_svg: file = *api::render_pattern_file("svg", input, document_text, {}, "job"); break;
    }
    bytes = file.size();
    benchmark::DoNotOptimize(file.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["triangles"] = static_cast<double>(result.cut.opened.faces.size());
}

}  // namespace

// Arguments: format (0 JSON, 1 protobuf, 2 SVG with strain colours, 3 OBJ, 4 DXF, 5 AAMA DXF, 6 PDF, 7 the
// drawing alone, which the SVG, DXFs and PDF each include here, 8 the pattern made again from the
// document's text, 9 the SVG as its first request makes it: the input read, the pattern made again,
// drawn and written), mesh (0 the patch, 1 the cow).
BENCHMARK(BM_Render)->ArgsProduct({{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, {0, 1}})->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
