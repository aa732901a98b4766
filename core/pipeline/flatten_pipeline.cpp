#include "core/pipeline/flatten_pipeline.h"

#include <algorithm>
#include <chrono>
#include <utility>

#include "core/cut/overlap_split.h"

namespace flatcut {

const char* to_string(CutStrategy strategy) {
  switch (strategy) {
    case CutStrategy::curvature: return "curvature";
    case CutStrategy::flips: return "flips";
    case CutStrategy::automatic: return "auto";
  }
  return "unknown";
}

std::optional<CutStrategy> parse_cut_strategy(std::string_view name) {
  if (name == "curvature") return CutStrategy::curvature;
  if (name == "flips") return CutStrategy::flips;
  if (name == "auto") return CutStrategy::automatic;
  return std::nullopt;
}

namespace {

// Groups the flipped faces into regions joined across uncut edges and cuts from the largest ones (those
// at least an eighth of the largest, at most `budget`); returns the number of cuts made. The small
// regions wait for the next flattening: most of them are strain that the big cuts release.
std::size_t add_flip_cuts(const MeshGraph& graph, const OpenedMesh& opened, const std::vector<bool>& flipped, CutGraph& cut,
                          const FlattenJobOptions& options, std::size_t budget) {
  const TriMesh& mesh = opened.topology;
  std::vector<std::int64_t> region(flipped.size(), -1);
  std::vector<std::vector<std::uint32_t>> regions;
  for (std::uint32_t seed = 0; seed < flipped.size(); ++seed) {
    if (!flipped[seed] || region[seed] >= 0) continue;
    regions.emplace_back();
    std::vector<std::uint32_t> stack = {seed};
    region[seed] = static_cast<std::int64_t>(regions.size() - 1);
    while (!stack.empty()) {
      const std::uint32_t f = stack.back();
      stack.pop_back();
      regions.back().push_back(f);
      for (auto h : mesh.fh_range(mesh.face_handle(static_cast<int>(f)))) {
        const auto g = mesh.opposite_face_handle(h);
        if (!g.is_valid()) continue;
        const auto gi = static_cast<std::uint32_t>(g.idx());
        if (flipped[gi] && region[gi] < 0) {
          region[gi] = region[f];
          stack.push_back(gi);
        }
      }
    }
  }
  std::stable_sort(regions.begin(), regions.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  std::size_t added = 0;
  for (const auto& faces : regions) {
    if (added == budget || faces.size() * 8 < regions[0].size()) break;
    std::vector<std::uint32_t> vertices;
    for (std::uint32_t f : faces) vertices.insert(vertices.end(), graph.faces[f].begin(), graph.faces[f].end());
    if (add_cut_from_farthest(graph, cut, vertices, options.cut.cut.map)) ++added;
  }
  return added;
}

// The 3D position of every opened vertex.
std::vector<Vec3> opened_positions(const MeshGraph& graph, const OpenedMesh& opened) {
  std::vector<Vec3> positions;
  positions.reserve(opened.source_vertex.size());
  for (std::uint32_t v : opened.source_vertex) positions.push_back(graph.positions[v]);
  return positions;
}

// Splits the pieces of a pattern with no flipped triangle that overlap themselves, then relaxes the
// halves apart by steps that turn no triangle over, until no piece overlaps itself (no outline edges
// cross: a flip-free disk whose outline is simple lies flat) or max_overlap_cuts are made.
void split_overlapping_pieces(const MeshGraph& graph, const FlattenJobOptions& options, FlattenJobResult& result) {
  while (result.metrics.outline_crossings > 0 && result.overlap_cuts < static_cast<std::size_t>(options.max_overlap_cuts)) {
    const OpenedMesh& opened = result.cut.opened;
    const CutGraph before = result.cut.cut;
    const std::size_t added = add_overlap_cuts(graph, opened, result.flattening.uv, result.cut.cut,
                                               static_cast<std::size_t>(options.max_overlap_cuts) - result.overlap_cuts);
    if (added == 0) break;
    OpenedMesh further = open_along_seams(graph, result.cut.cut.seam_edge);
    const bool all_disks = std::all_of(further.pieces.begin(), further.pieces.end(),
                                       [](const ComponentInfo& p) { return p.euler_characteristic == 1 && p.boundary_loops == 1; });
    if (!all_disks) {  // cannot happen for rim-to-rim cuts; the pattern is kept rather than broken
      result.cut.cut = before;
      break;
    }
    // Face k is face k in both openings; a piece that was not split keeps its report, the halves of a
    // split one start afresh from their part of its layout.
    Flattening next;
    next.uv.assign(further.source_vertex.size(), {0.0, 0.0});
    for (std::size_t f = 0; f < further.faces.size(); ++f) {
      for (std::size_t k = 0; k < 3; ++k) next.uv[further.faces[f][k]] = result.flattening.uv[opened.faces[f][k]];
    }
    std::vector<std::uint32_t> became(opened.pieces.size(), UINT32_MAX);
    std::vector<bool> split(opened.pieces.size(), false);
    for (std::size_t f = 0; f < further.faces.size(); ++f) {
      std::uint32_t& piece = became[opened.piece[f]];
      if (piece == UINT32_MAX) piece = further.piece[f];
      if (piece != further.piece[f]) split[opened.piece[f]] = true;
    }
    next.pieces.assign(further.pieces.size(), PieceFlattening{});
    for (std::size_t f = 0; f < further.faces.size(); ++f) {
      if (!split[opened.piece[f]]) next.pieces[further.piece[f]] = result.flattening.pieces[opened.piece[f]];
    }
    result.positions = opened_positions(graph, further);
    relax_further(further, result.positions, next, options.flattening);
    result.cut.opened = std::move(further);
    result.flattening = std::move(next);
    result.metrics = measure_pattern(graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv, false);
    result.overlap_cuts += added;
  }
}

}  // namespace

FlattenJobResult run_flatten_job(const PolygonSoup& soup, const FlattenJobOptions& options) {
  CutJobOptions cut_options = options.cut;
  cut_options.cut.curvature_cuts = options.strategy != CutStrategy::flips;
  if (options.strategy == CutStrategy::automatic && !cut_options.cut.max_candidate_share) {
    cut_options.cut.max_candidate_share = 0.1;  // see CutOptions: the real meshes stay at 0.1 % or less
  }
  const JobControl no_control;
  const JobControl& control = options.control != nullptr ? *options.control : no_control;
  FlattenJobResult result;
  control.checkpoint("cut", 0.0);
  result.cut = run_cut_job(soup, cut_options);
  const auto start = std::chrono::steady_clock::now();
  const MeshGraph& graph = result.cut.graph;
  const bool flip_cuts_wanted = options.strategy != CutStrategy::curvature;
  // Each round's relaxation only has to show where triangles flip.
  FlatteningOptions round_options = options.flattening;
  if (flip_cuts_wanted) round_options.max_iterations = std::min(options.round_iterations, round_options.max_iterations);
  // A piece that ends its round with no flip gets no flip cut, so it is relaxed to the end at once,
  // with its factorisation, and kept as it is by the later rounds.
  const int further_iterations = flip_cuts_wanted ? options.flattening.max_iterations : 0;
  std::vector<Vec2> carried_over;  // the last pattern, per vertex of the mesh opened further
  std::vector<std::optional<PieceFlattening>> settled;  // per piece of the mesh opened further
  // The time since `since`, which then moves to now.
  const auto lap = [](std::chrono::steady_clock::time_point& since) {
    const auto now = std::chrono::steady_clock::now();
    return std::chrono::duration<double, std::milli>(now - std::exchange(since, now)).count();
  };
  auto since = start;
  for (;;) {
    // Flip-cut rounds take most of the time; each is counted as a share of the cuts still allowed.
    control.checkpoint("flatten", 0.05 + 0.85 * static_cast<double>(result.flip_cuts) / std::max(1, options.max_flip_cuts));
    const OpenedMesh& opened = result.cut.opened;
    result.positions = opened_positions(graph, opened);
    result.flattening = flatten_pieces(opened, result.positions, round_options, carried_over, settled, further_iterations);
    result.metrics = measure_pattern(graph, result.cut.cut, opened, result.positions, result.flattening.uv, false);
    if (!flip_cuts_wanted || result.metrics.flipped_triangles == 0 ||
        result.flip_cuts >= static_cast<std::size_t>(options.max_flip_cuts)) {
      break;
    }
    // A cut per large region of flipped triangles (the paper cuts one per flattening; several save
    // flattenings when a surface folds in several places).
    const std::size_t added = add_flip_cuts(graph, opened, result.metrics.face_flipped, result.cut.cut, options,
                                            static_cast<std::size_t>(options.max_flip_cuts) - result.flip_cuts);
    if (added == 0) break;
    result.flip_cuts += added;
    OpenedMesh further = open_along_seams(graph, result.cut.cut.seam_edge);
    // Face k is face k in both openings: a new vertex copy starts where its face's corner was.
    carried_over.assign(further.source_vertex.size(), {0.0, 0.0});
    for (std::size_t f = 0; f < further.faces.size(); ++f) {
      for (std::size_t k = 0; k < 3; ++k) carried_over[further.faces[f][k]] = result.flattening.uv[opened.faces[f][k]];
    }
    // Flip cuts start in flipped faces and end on their own piece's rim, so a piece with no flip is
    // one piece of the mesh opened further, as it was.
    std::vector<bool> piece_flipped(opened.pieces.size(), false);
    for (std::size_t f = 0; f < opened.faces.size(); ++f) {
      if (result.metrics.face_flipped[f]) piece_flipped[opened.piece[f]] = true;
    }
    settled.assign(further.pieces.size(), std::nullopt);
    for (std::size_t f = 0; f < further.faces.size(); ++f) {
      const std::uint32_t was = opened.piece[f];
      if (!piece_flipped[was] && !settled[further.piece[f]]) settled[further.piece[f]] = result.flattening.pieces[was];
    }
    result.cut.opened = std::move(further);
  }
  result.flatten_timings.rounds = lap(since);
  if (flip_cuts_wanted && !options.injective_fallback && result.metrics.flipped_triangles > 0) {
    // The rounds stopped relaxing the pieces with flips early; with no final pass to relax them, the
    // whole allowance goes to them here.
    control.checkpoint("flatten", 0.9);
    relax_further(result.cut.opened, result.positions, result.flattening, options.flattening);
    result.metrics = measure_pattern(graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv, false);
  }
  if (result.metrics.flipped_triangles > 0 && options.injective_fallback) {
    // Flip cuts could not clear every flip.
    control.checkpoint("remove-flips", 0.9);
    remove_flips(result.cut.opened, result.positions, result.flattening, options.flattening);
    result.metrics = measure_pattern(graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv, false);
    result.injective_pass = true;
  }
  result.flatten_timings.final_pass = lap(since);
  if (result.metrics.flipped_triangles == 0) {
    control.checkpoint("split-overlaps", 0.94);
    split_overlapping_pieces(graph, options, result);
  }
  result.flatten_timings.overlap_splits = lap(since);
  control.checkpoint("layout", 0.98);
  // Every measurement above was of the final pattern but for its overlap share, which they leave out;
  // the pieces' layout moves each rigidly, which changes no metric.
  result.metrics.overlap_share = overlap_share_of(result.metrics, result.cut.opened, result.flattening.uv);
  lay_out_pieces(result.cut.opened, result.flattening.uv, options.layout);
  result.flatten_timings.layout = lap(since);
  result.flatten_ms = std::chrono::duration<double, std::milli>(since - start).count();
  result.cut.timings.total += result.flatten_ms;
  return result;
}

}  // namespace flatcut
