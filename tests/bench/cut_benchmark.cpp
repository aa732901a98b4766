// The distance maps and the whole cut stage (curvature, seams, opening) on real meshes, subdivided
// (each triangle into 4 at its edge midpoints) to about 10k, 100k and 1M triangles, and on the paper's cow.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "core/cut/cut_graph.h"
#include "core/cut/distance_map.h"
#include "core/cut/gaussian_curvature.h"
#include "core/cut/open_along_seams.h"
#include "core/io/mesh_reader.h"
#include "core/mesh/intake.h"
#include "subdivide.h"

namespace {

using namespace flatcut;

struct Prepared {
  IntakeResult intake;
  MeshGraph graph;
  std::vector<double> kappa;
  std::vector<std::uint32_t> boundary;
};

// Meshes by benchmark argument: 0 cow, 1 ~10k, 2 ~100k, 3 ~1M triangles.
const Prepared& prepared(std::int64_t which) {
  static std::map<std::int64_t, std::unique_ptr<Prepared>> cache;
  auto& slot = cache[which];
  if (!slot) {
    const std::filesystem::path meshes = FLATCUT_TEST_DATA;
    const std::pair<const char*, int> sources[] = {{"cow.obj", 0}, {"nefertiti.off", 0}, {"camelhead.off", 1}, {"hemisphere.off", 4}};
    const auto& [file, levels] = sources[which];
    slot = std::make_unique<Prepared>();
    slot->intake = build_mesh(subdivided(read_mesh_file(meshes / file), levels));
    slot->graph = build_mesh_graph(slot->intake.mesh);
    slot->kappa = gaussian_curvature(slot->graph);
    for (std::uint32_t v = 0; v < slot->graph.vertex_count(); ++v) {
      if (slot->graph.boundary_vertex[v]) slot->boundary.push_back(v);
    }
    // A closed mesh (the cow) has no boundary: seed its map at one vertex, as its initial cut does.
    if (slot->boundary.empty()) slot->boundary.push_back(0);
  }
  return *slot;
}

void label(benchmark::State& state, const Prepared& mesh) {
  state.counters["triangles"] = static_cast<double>(mesh.graph.face_count());
}

template <DistanceMapMethod method>
void BM_Map(benchmark::State& state) {
  const Prepared& mesh = prepared(state.range(0));
  DistanceMap map(mesh.graph, method);
  for (auto _ : state) {
    map.reset(mesh.boundary);
    benchmark::DoNotOptimize(map.values().data());
  }
  label(state, mesh);
}

void BM_CutStage(benchmark::State& state) {
  const Prepared& mesh = prepared(state.range(0));
  for (auto _ : state) {
    const std::vector<double> kappa = gaussian_curvature(mesh.graph);
    const CutGraph cut = find_cut_graph(mesh.graph, kappa);
    benchmark::DoNotOptimize(open_along_seams(mesh.graph, cut.seam_edge));
  }
  label(state, mesh);
}

void BM_FindCutGraph(benchmark::State& state) {
  const Prepared& mesh = prepared(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(find_cut_graph(mesh.graph, mesh.kappa));
  label(state, mesh);
}

}  // namespace

BENCHMARK(BM_Map<DistanceMapMethod::basic>)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Map<DistanceMapMethod::adaptive>)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Map<DistanceMapMethod::exact>)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FindCutGraph)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CutStage)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
