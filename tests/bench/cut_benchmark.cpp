// The distance maps and the whole cut stage (curvature, seams, opening) on real meshes, subdivided
// (each triangle into 4 at its edge midpoints) to about 10k, 100k and 1M triangles, and on the paper's cow.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "core/algorithms/cut_graph.h"
#include "core/algorithms/distance_map.h"
#include "core/algorithms/gaussian_curvature.h"
#include "core/algorithms/open_along_seams.h"
#include "core/io/mesh_reader.h"
#include "core/mesh/intake.h"

namespace {

using namespace flatcut;

PolygonSoup subdivided(PolygonSoup soup, int levels) {
  for (int level = 0; level < levels; ++level) {
    PolygonSoup finer;
    finer.positions = soup.positions;
    std::map<std::pair<std::int64_t, std::int64_t>, std::int64_t> midpoint;
    auto middle = [&](std::int64_t a, std::int64_t b) {
      auto [it, inserted] = midpoint.try_emplace({std::min(a, b), std::max(a, b)}, 0);
      if (inserted) {
        const Vec3& p = soup.positions[static_cast<std::size_t>(a)];
        const Vec3& q = soup.positions[static_cast<std::size_t>(b)];
        it->second = static_cast<std::int64_t>(finer.positions.size());
        finer.positions.push_back({(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2});
      }
      return it->second;
    };
    for (std::size_t f = 0; f < soup.polygon_count(); ++f) {
      const auto c = soup.polygon(f);
      const std::int64_t ab = middle(c[0], c[1]), bc = middle(c[1], c[2]), ca = middle(c[2], c[0]);
      for (const auto& t : {std::array{c[0], ab, ca}, std::array{ab, c[1], bc}, std::array{ca, bc, c[2]}, std::array{ab, bc, ca}}) {
        for (auto v : t) finer.add_polygon_corner(v);
        finer.close_polygon();
      }
    }
    soup = std::move(finer);
  }
  return soup;
}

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
    const std::filesystem::path meshes = FLATCUT_SHARED_MESHES;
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
