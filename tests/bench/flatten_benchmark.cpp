// Cut and flatten (the whole flatten job after reading) on the paper's cow, the hemisphere, the
// hemisphere subdivided one to four times (14.4k, 57.6k, 230k and 921.6k triangles), its triangles
// split 17 x 17 ways (1,040,400 triangles: the 1M), and the developer set's spot, tshirt,
// camelhead, beetle, turbineblade and turbineblade split 1:4 at its edge midpoints (796k triangles,
// its vertices not moved: curvature only at the original ones).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "core/io/mesh_reader.h"
#include "core/pipeline/flatten_pipeline.h"
#include "core/platform/heap_policy.h"
#include "subdivide.h"

namespace {

using namespace flatcut;

PolygonSoup mesh_for(std::int64_t which) {
  const std::filesystem::path meshes = FLATCUT_TEST_DATA;
  if (which == 0) return read_mesh_file(meshes / "cow.obj");
  if (which == 6) return split_triangles(read_mesh_file(meshes / "hemisphere.off"), 17);
  if (which >= 7) {
    constexpr const char* named[] = {"spot.obj", "tshirt.obj", "camelhead.off", "beetle.off", "turbineblade.ply", "turbineblade.ply"};
    PolygonSoup soup = read_mesh_file(meshes / named[which - 7]);
    return which == 12 ? subdivided(std::move(soup), 1) : soup;
  }
  return subdivided(read_mesh_file(meshes / "hemisphere.off"), static_cast<int>(which - 1));
}

void BM_CutAndFlatten(benchmark::State& state) {
  const PolygonSoup soup = mesh_for(state.range(0));
  FlattenJobOptions options;
  options.strategy = static_cast<CutStrategy>(state.range(1));
  std::size_t faces = 0;
  double area_distortion = 0.0;
  FlattenTimings parts;
  StageTimings stages;
  for (auto _ : state) {
    const FlattenJobResult result = run_flatten_job(soup, options);
    faces = result.cut.opened.faces.size();
    area_distortion = result.metrics.area_distortion;
    parts = result.flatten_timings;
    stages = result.cut.timings;
    benchmark::DoNotOptimize(result.flattening.uv.data());
  }
  state.counters["triangles"] = static_cast<double>(faces);
  state.counters["area_distortion"] = area_distortion;  // so that a faster run shows what it gave up
  // Where the time went, in milliseconds of the last run (intake and cut stage, then the flatten parts).
  state.counters["load_ms"] = stages.load;
  state.counters["cut_ms"] = stages.curvature + stages.cut;
  state.counters["rounds_ms"] = parts.rounds;
  state.counters["final_pass_ms"] = parts.final_pass;
  state.counters["splits_ms"] = parts.overlap_splits;
  state.counters["seam_sides_ms"] = parts.seam_sides;
  state.counters["layout_ms"] = parts.layout;
}

}  // namespace

// Arguments: mesh (0 cow, 1 hemisphere, 2 to 5 its subdivisions, 6 its 17-way split, 7 spot, 8 tshirt,
// 9 camelhead, 10 beetle, 11 turbineblade, 12 turbineblade split 1:4), strategy (CutStrategy: 0 strain,
// the default, 1 curvature, 3 auto).
BENCHMARK(BM_CutAndFlatten)
    ->Args({0, 0})->Args({7, 0})->Args({8, 0})->Args({9, 0})->Args({10, 0})->Args({11, 0})->Args({12, 0})
    ->Args({1, 0})->Args({6, 0})
    ->Args({0, 1})->Args({0, 3})->Args({1, 3})->Args({2, 3})->Args({3, 3})->Args({4, 3})->Args({5, 3})->Args({6, 3})
    ->Unit(benchmark::kMillisecond)->Iterations(1);
int main(int argc, char** argv) {
  flatcut::keep_freed_memory_for_reuse();  // as the tool and the service do
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
