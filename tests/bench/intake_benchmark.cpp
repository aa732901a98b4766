// Reading, validating and building meshes of about 100k and 1M triangles: a wavy height field on an
// n x n grid, written once as binary PLY and as OBJ text, then read back through the whole intake; and
// the cow (tests/data/cow.obj) through what a job's `load` stage times: read, intake, mesh graph.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <string>

#include <fstream>
#include <sstream>

#include "core/io/obj_reader.h"
#include "core/io/ply_reader.h"
#include "core/mesh/intake.h"
#include "core/mesh/mesh_graph.h"
#include "core/platform/heap_policy.h"

namespace {

double height(int i, int j) { return 0.1 * std::sin(0.05 * i) * std::cos(0.07 * j); }

std::string grid_ply(int n) {
  const int vertices = (n + 1) * (n + 1), faces = 2 * n * n;
  std::string out = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertices) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                    std::to_string(faces) + "\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&out](auto value) { out.append(reinterpret_cast<const char*>(&value), sizeof(value)); };
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      put(static_cast<float>(i));
      put(static_cast<float>(j));
      put(static_cast<float>(height(i, j)));
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j, b = a + 1, c = a + n + 2, d = a + n + 1;
      put(std::uint8_t{3}), put(a), put(b), put(c);
      put(std::uint8_t{3}), put(a), put(c), put(d);
    }
  }
  return out;
}

std::string grid_obj(int n) {
  std::string out;
  char line[96];
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      std::snprintf(line, sizeof line, "v %d %d %.6f\n", i, j, height(i, j));
      out += line;
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
      std::snprintf(line, sizeof line, "f %d %d %d\nf %d %d %d\n", a, b, c, a, c, d);
      out += line;
    }
  }
  return out;
}

// n = 224 gives 100,352 triangles; n = 708 gives 1,002,528.
constexpr int grid_100k = 224;
constexpr int grid_1m = 708;

void BM_ReadPly(benchmark::State& state) {
  const std::string bytes = grid_ply(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(flatcut::read_ply(bytes));
  state.counters["MB/s"] = benchmark::Counter(static_cast<double>(bytes.size()) / 1e6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["triangles"] = 2.0 * static_cast<double>(state.range(0) * state.range(0));
}

void BM_ReadValidateBuildPly(benchmark::State& state) {
  const std::string bytes = grid_ply(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(flatcut::build_mesh(flatcut::read_ply(bytes)));
  state.counters["MB/s"] = benchmark::Counter(static_cast<double>(bytes.size()) / 1e6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["triangles"] = 2.0 * static_cast<double>(state.range(0) * state.range(0));
}

void BM_ReadObj(benchmark::State& state) {
  const std::string text = grid_obj(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(flatcut::read_obj(text));
  state.counters["MB/s"] = benchmark::Counter(static_cast<double>(text.size()) / 1e6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["triangles"] = 2.0 * static_cast<double>(state.range(0) * state.range(0));
}

void BM_ReadValidateBuildObj(benchmark::State& state) {
  const std::string text = grid_obj(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(flatcut::build_mesh(flatcut::read_obj(text)));
  state.counters["MB/s"] = benchmark::Counter(static_cast<double>(text.size()) / 1e6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["triangles"] = 2.0 * static_cast<double>(state.range(0) * state.range(0));
}

void BM_LoadCow(benchmark::State& state) {
  std::ifstream file(FLATCUT_TEST_DATA "/cow.obj", std::ios::binary);
  std::stringstream contents;
  contents << file.rdbuf();
  const std::string text = contents.str();
  for (auto _ : state) {
    const flatcut::IntakeResult intake = flatcut::build_mesh(flatcut::read_obj(text));
    benchmark::DoNotOptimize(flatcut::build_mesh_graph(intake.mesh));
  }
  state.counters["MB/s"] = benchmark::Counter(static_cast<double>(text.size()) / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_LoadCow)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadPly)->Arg(grid_100k)->Arg(grid_1m)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadValidateBuildPly)->Arg(grid_100k)->Arg(grid_1m)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadObj)->Arg(grid_100k)->Arg(grid_1m)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadValidateBuildObj)->Arg(grid_100k)->Arg(grid_1m)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  flatcut::keep_freed_memory_for_reuse();  // as the tool and the service do
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
