#include "core/pipeline/flatten_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "core/cut/overlap_split.h"
#include "core/cut/strain_cuts.h"
#include "core/flatten/rigid_map.h"

namespace flatcut {

const char* to_string(CutStrategy strategy) {
  switch (strategy) {
    case CutStrategy::curvature: return "curvature";
    case CutStrategy::flips: return "flips";
    case CutStrategy::automatic: return "auto";
    case CutStrategy::strain: return "strain";
  }
  return "unknown";
}

const char* to_string(PieceStatus status) {
  switch (status) {
    case PieceStatus::converged: return "converged";
    case PieceStatus::iteration_cap: return "iteration-cap";
    case PieceStatus::bound_not_met: return "bound-not-met";
    case PieceStatus::solver_failed: return "solver-failed";
  }
  return "unknown";
}

std::optional<CutStrategy> parse_cut_strategy(std::string_view name) {
  if (name == "curvature") return CutStrategy::curvature;
  if (name == "flips") return CutStrategy::flips;
  if (name == "auto") return CutStrategy::automatic;
  if (name == "strain") return CutStrategy::strain;
  return std::nullopt;
}

namespace {

// Groups the flipped faces into regions joined across uncut edges and cuts from the largest ones (those
// at least an eighth of the largest, at most `budget`); returns the number of cuts made. The small
// regions wait for the next flattening: most of them are strain that the big cuts release.
// With a mirror, only the leading pieces' regions are cut (`leading`, per piece; empty: every one).
std::size_t add_flip_cuts(const MeshGraph& graph, const OpenedMesh& opened, const std::vector<bool>& flipped, CutGraph& cut,
                          const FlattenJobOptions& options, std::size_t budget, const std::vector<bool>& leading) {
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
    if (!leading.empty() && !leading[opened.piece[faces[0]]]) continue;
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

// With a mirror, per piece of the pattern whether its cuts are chosen (PieceMirrors::leads()), the
// others' being their images; empty without.
std::vector<bool> leading_pieces(const FlattenJobResult& result) {
  if (!result.cut.mirror) return {};
  const PieceMirrors mirrors = mirror_pieces(*result.cut.mirror, result.cut.opened);
  std::vector<bool> leading(mirrors.piece.size());
  for (std::uint32_t p = 0; p < leading.size(); ++p) leading[p] = mirrors.leads(p);
  return leading;
}

// With a mirror, the images of the seams from `first` on added (add_mirror_images()); nothing without.
void add_images(const MeshGraph& graph, FlattenJobResult& result, std::size_t first) {
  if (result.cut.mirror) add_mirror_images(graph, *result.cut.mirror, result.cut.cut, first);
}

// With a mirror, the pattern made symmetric (make_layout_symmetric()); returns per piece how far it
// stays from that, empty without a mirror.
std::vector<double> make_symmetric(FlattenJobResult& result) {
  if (!result.cut.mirror) return {};
  return make_layout_symmetric(result.cut.opened, mirror_pieces(*result.cut.mirror, result.cut.opened), result.positions,
                               result.flattening);
}

// Carries a layout over to the mesh opened further: face k is face k in both openings, so a new
// vertex copy starts where its face's corner was.
std::vector<Vec2> carry_over(const OpenedMesh& from, const OpenedMesh& to, std::span<const Vec2> uv) {
  std::vector<Vec2> carried(to.source_vertex.size(), Vec2{0.0, 0.0});
  for (std::size_t f = 0; f < to.faces.size(); ++f) {
    for (std::size_t k = 0; k < 3; ++k) carried[to.faces[f][k]] = uv[from.faces[f][k]];
  }
  return carried;
}

// Per piece of `opened`, the 3D grain direction the layout will give it, or none: its principal axis.
std::vector<std::optional<Vec3>> piece_grains(const FlattenJobOptions& options, const OpenedMesh& opened) {
  std::vector<std::optional<Vec3>> grains;
  for (const auto& direction : piece_grain_directions(opened, options.layout.grain)) {
    grains.push_back(direction ? std::optional(direction->direction) : std::nullopt);
  }
  return grains;
}

// Per face, the strain the bound max_strain is held to: face_strain(), or with a fabric the larger of
// its warp and weft strains, each over its own bound, in units of max_strain (so that max_strain is
// met where both fabric bounds are).
std::vector<double> bound_strain(const FlattenJobOptions& options, const OpenedMesh& opened, std::span<const Vec3> positions,
                                 std::span<const Vec2> uv) {
  if (!options.fabric) return face_strain(opened, positions, uv);
  const FabricStrain fabric = fabric_strain(opened, positions, uv, piece_grains(options, opened));
  std::vector<double> strain(opened.faces.size());
  for (std::size_t f = 0; f < strain.size(); ++f) {
    strain[f] = options.max_strain * std::max(fabric.warp[f] / options.fabric->max_warp, fabric.weft[f] / options.fabric->max_weft);
  }
  return strain;
}

// The least 3D area a split may leave a part with: min_piece_share of the surface.
double smallest_split_part(const MeshGraph& graph, const FlattenJobOptions& options) {
  double area = 0.0;
  for (const auto& c : graph.faces) area += 0.5 * doubled_area(graph.positions[c[0]], graph.positions[c[1]], graph.positions[c[2]]);
  return options.min_piece_share * area;
}

// The pieces marked in `keep` given back their layouts and reports in `before`.
void keep_layouts(const OpenedMesh& opened, const Flattening& before, const std::vector<bool>& keep, Flattening& flattening) {
  for (std::size_t p = 0; p < keep.size(); ++p) {
    if (keep[p]) flattening.pieces[p] = before.pieces[p];
  }
  for (std::size_t f = 0; f < opened.faces.size(); ++f) {
    if (!keep[opened.piece[f]]) continue;
    for (std::uint32_t v : opened.faces[f]) flattening.uv[v] = before.uv[v];
  }
}

// The pieces of a pattern with no flipped triangle that overlap themselves (their outline crosses
// itself) laid out anew without overlap (lay_out_without_overlap()), issue 23's first item.
void lay_out_overlapping_pieces(const MeshGraph& graph, const FlattenJobOptions& options, FlattenJobResult& result) {
  const std::vector<std::size_t> crossings = outline_crossings_by_piece(result.cut.opened, result.flattening.uv);
  std::vector<bool> overlapping(crossings.size());
  for (std::size_t p = 0; p < crossings.size(); ++p) overlapping[p] = crossings[p] > 0;
  if (std::none_of(overlapping.begin(), overlapping.end(), [](bool b) { return b; })) return;
  lay_out_without_overlap(result.cut.opened, result.positions, result.flattening, options.flattening, overlapping,
                          options.overlap_free_iterations);
  make_symmetric(result);
  result.metrics = measure_pattern(graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv, false);
}

// Splits the pieces of a pattern with no flipped triangle that overlap themselves, then relaxes the
// halves apart by steps that turn no triangle over, until no piece overlaps itself (no outline edges
// cross: a flip-free disk whose outline is simple lies flat) or max_overlap_cuts are made.
void split_overlapping_pieces(const MeshGraph& graph, const FlattenJobOptions& options, FlattenJobResult& result) {
  while (result.metrics.outline_crossings > 0 && result.overlap_cuts < static_cast<std::size_t>(options.max_overlap_cuts)) {
    const OpenedMesh& opened = result.cut.opened;
    const CutGraph before = result.cut.cut;
    const std::size_t added = add_overlap_cuts(graph, opened, result.flattening.uv, result.cut.cut,
                                               static_cast<std::size_t>(options.max_overlap_cuts) - result.overlap_cuts,
                                               smallest_split_part(graph, options), leading_pieces(result));
    if (added == 0) break;
    add_images(graph, result, before.seams.size());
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
    next.uv = carry_over(opened, further, result.flattening.uv);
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
    make_symmetric(result);
    result.metrics = measure_pattern(graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv, false);
    result.overlap_cuts += added;
  }
}

// Per piece, the least singular value of its faces' maps from 3D to the pattern: how far its most
// crushed triangle is shrunk along its narrowest direction (1 / the L-infinity stretch).
std::vector<double> piece_least_scale(const OpenedMesh& opened, std::span<const Vec3> positions, std::span<const Vec2> uv) {
  std::vector<double> least(opened.pieces.size(), std::numeric_limits<double>::infinity());
  for (std::size_t f = 0; f < opened.faces.size(); ++f) {
    const auto& c = opened.faces[f];
    const Vec3 e1 = minus(positions[c[1]], positions[c[0]]), e2 = minus(positions[c[2]], positions[c[0]]);
    const double l1 = norm(e1), area2 = norm(cross(e1, e2));
    if (!(l1 > 0.0) || !(area2 > 0.0)) continue;
    // The face in a plane frame (x along e1): X = [l1, x2; 0, y2]; the pattern's edges U; J = U X^-1.
    const double x2 = dot(e1, e2) / l1, y2 = area2 / l1;
    const double u1x = uv[c[1]][0] - uv[c[0]][0], u1y = uv[c[1]][1] - uv[c[0]][1];
    const double u2x = uv[c[2]][0] - uv[c[0]][0], u2y = uv[c[2]][1] - uv[c[0]][1];
    const double j00 = u1x / l1, j10 = u1y / l1, j01 = (u2x - j00 * x2) / y2, j11 = (u2y - j10 * x2) / y2;
    const double a = j00 * j00 + j10 * j10, b = j00 * j01 + j10 * j11, d = j01 * j01 + j11 * j11;
    const double smaller = 0.5 * (a + d - std::sqrt((a - d) * (a - d) + 4.0 * b * b));
    least[opened.piece[f]] = std::min(least[opened.piece[f]], std::sqrt(std::max(0.0, smaller)));
  }
  return least;
}

// The two sides of every seam made equal in length (issue 23): each cut edge's two copies get springs
// of their common length, the mean of the two as laid out (so that the pattern, not the 3D length,
// decides it), seam_sides_weight times as stiff as the others, and their pieces are relaxed by steps
// that turn no triangle over; a second pass from the first's lengths, unless every edge's two copies
// are within a thousandth of each other already. A piece that the passes would move past the strain
// bound it met, whose largest face strain they raise by more than `strain_allowance`, or whose most
// crushed triangle they shrink by more than that share to under half its size along a direction,
// keeps its layout: there the sides are left apart rather than the piece spoilt to join them; so does
// a piece whose outline they make cross itself more often. Returns per piece why it kept its layout
// (empty where it did not).
std::vector<std::string> equalise_seam_sides(const MeshGraph& graph, const FlattenJobOptions& options, FlattenJobResult& result) {
  constexpr double strain_allowance = 0.05;
  constexpr double crushed = 0.5;  // a triangle shrunk to half along a direction
  const Flattening before = result.flattening;
  const OpenedMesh& opened = result.cut.opened;
  const auto corner = [&](std::uint32_t face, std::uint32_t vertex) { return opened_copy(opened, face, vertex); };
  std::vector<std::array<std::uint32_t, 4>> copies;  // per cut edge: its two sides' opened ends
  for (std::uint32_t e = 0; e < graph.edge_count(); ++e) {
    if (!result.cut.cut.seam_edge[e] || graph.boundary_edge[e]) continue;
    const auto [f, g] = graph.edge_faces[e];
    const auto [a, b] = graph.edges[e];
    copies.push_back({corner(f, a), corner(f, b), corner(g, a), corner(g, b)});
  }
  if (copies.empty()) return std::vector<std::string>(opened.pieces.size());
  constexpr int passes = 2;
  constexpr double equal_enough = 1e-3;
  std::vector<Vec2>& uv = result.flattening.uv;
  OutlineFactors factors;  // the passes' springs keep their weights: each piece factorised once
  for (int pass = 0; pass < passes; ++pass) {
    OutlineSprings outline;
    double worst = 0.0;
    for (const auto& [a1, b1, a2, b2] : copies) {
      const double first = distance(uv[a1], uv[b1]), second = distance(uv[a2], uv[b2]);
      const double common = 0.5 * (first + second);
      if (common > 0.0) worst = std::max(worst, std::abs(first - second) / common);
      outline[outline_key(a1, b1)] = {common, options.seam_sides_weight};
      outline[outline_key(a2, b2)] = {common, options.seam_sides_weight};
    }
    if (worst <= equal_enough) break;
    relax_to_outline(opened, result.positions, result.flattening, options.flattening, outline, options.flattening.max_iterations,
                     options.overlap_free, &factors);
  }
  const auto largest_strain = [&](const Flattening& flattening) {
    return piece_strain(opened, result.positions, bound_strain(options, opened, result.positions, flattening.uv),
                        options.strain_quantile, options.max_strain);
  };
  const std::vector<PieceStrain> was = largest_strain(before), now = largest_strain(result.flattening);
  const std::vector<double> was_crushed = piece_least_scale(opened, result.positions, before.uv),
                            now_crushed = piece_least_scale(opened, result.positions, result.flattening.uv);
  const std::vector<std::size_t> was_crossing = outline_crossings_by_piece(opened, before.uv),
                                 now_crossing = outline_crossings_by_piece(opened, result.flattening.uv);
  std::vector<bool> keep(was.size(), false);
  std::vector<std::string> why(was.size());
  for (std::size_t p = 0; p < was.size(); ++p) {
    if (was[p].at_quantile <= options.max_strain && now[p].at_quantile > options.max_strain) {
      why[p] = "push it past the strain bound it met";
    } else if (now[p].largest > was[p].largest + strain_allowance) {
      why[p] = "raise its largest strain by over " + std::to_string(static_cast<int>(100 * strain_allowance)) + " %";
    } else if (now_crushed[p] < (1.0 - strain_allowance) * was_crushed[p] && now_crushed[p] < crushed) {
      why[p] = "crush a triangle to under half its size";
    } else if (now_crossing[p] > was_crossing[p]) {
      why[p] = "make its outline cross itself";
    }
    keep[p] = !why[p].empty();
  }
  keep_layouts(opened, before, keep, result.flattening);
  return why;
}

// Why a seam's two sides differ by more than a sewer takes (half a per cent of their length), per
// seam of the final pattern; empty for those within it and for seams along the surface's boundary.
// kept_why: per piece, why the seam-sides pass kept its layout (equalise_seam_sides()).
void explain_seam_sides(const MeshGraph& graph, const FlattenJobOptions& options, const std::vector<std::string>& kept_why,
                        FlattenJobResult& result) {
  constexpr double sewable = 0.005;
  const OpenedMesh& opened = result.cut.opened;
  for (std::size_t k = 0; k < result.metrics.seam_sides.size() && k < result.cut.cut.seams.size(); ++k) {
    SeamSides& sides = result.metrics.seam_sides[k];
    if (!(sides.right > 0.0) || sides.difference <= sewable * std::max(sides.left, sides.right)) continue;
    if (!options.equal_seam_sides) {
      sides.why = "equal_seam_sides is off";
      continue;
    }
    for_each_seam_face(graph, result.cut.cut.seams[k], [&](std::uint32_t face, std::size_t, std::size_t, bool) {
      const std::uint32_t piece = opened.piece[face];
      if (sides.why.empty() && piece < kept_why.size() && !kept_why[piece].empty()) {
        sides.why = "piece " + std::to_string(piece) + " (P" + std::to_string(piece + 1) +
                    " in the drawings) keeps its layout: equal sides would " + kept_why[piece];
      }
    });
    if (sides.why.empty()) {
      sides.why = std::string("the stiff springs that join the sides left them apart") +
                  (result.cut.mirror ? ", and its pieces were then laid out as each other's mirror images" : "");
    }
  }
}

// Why the strain strategy's rounds stopped before the bound held on every piece.
struct StrainStop {
  bool rounds_ran_out = false;
  std::string why;
};

// The strain strategy's rounds: each piece flattened fast (map_pieces_rigidly), its strain measured;
// the pieces whose layout overlaps itself split (overlap_split.h), and cuts into the regions over the
// bound of every other piece that does not meet it (strain_cuts.h), all in one batch; then only the
// pieces cut flattened again, from their last layout.
// Leaves the pattern of the last round in `result`; the faces' round counts in `face_rounds`.
StrainStop cut_for_strain(const MeshGraph& graph, const FlattenJobOptions& options, const JobControl& control,
                          FlattenJobResult& result, std::vector<int>& face_rounds) {
  result.positions = opened_positions(graph, result.cut.opened);
  result.flattening = map_pieces_rigidly(result.cut.opened, result.positions, options.rigid_iterations, options.rigid_tolerance);
  make_symmetric(result);
  face_rounds.assign(graph.face_count(), 1);
  result.strain_rounds = 1;
  double over_before = std::numeric_limits<double>::infinity();  // 3D area over the bound after the previous round
  for (;;) {
    control.checkpoint("flatten", 0.05 + 0.8 * result.strain_rounds / std::max(1, options.max_strain_rounds));
    const OpenedMesh& opened = result.cut.opened;
    const std::vector<double> strain = bound_strain(options, opened, result.positions, result.flattening.uv);
    const std::vector<PieceStrain> pieces =
        piece_strain(opened, result.positions, strain, options.strain_quantile, options.max_strain);
    std::vector<bool> to_cut(pieces.size(), false);
    double over = 0.0;
    for (std::size_t p = 0; p < pieces.size(); ++p) {
      to_cut[p] = pieces[p].at_quantile > options.max_strain;
      if (to_cut[p]) over += pieces[p].share_over_bound * pieces[p].area;
    }
    if (std::none_of(to_cut.begin(), to_cut.end(), [](bool b) { return b; })) return {};
    if (!options.automatic_cuts) return {false, "auto_cuts is false: only the given seams and the cuts that make disks"};
    if (result.strain_cuts >= static_cast<std::size_t>(options.max_cuts)) {
      return {false, "max_cuts (" + std::to_string(options.max_cuts) + ") strain cuts were made"};
    }
    // A round of strain cuts alone that did not take at least a fiftieth off the area over the bound:
    // more of the same would cut without relieving. (After a split the halves, no longer held by each
    // other, may take a round to settle, their strain first rising.)
    if (over > 0.98 * over_before) return {false, "a round of cuts no longer lowered the strain"};
    if (result.strain_rounds >= options.max_strain_rounds) {
      return {true, "the " + std::to_string(options.max_strain_rounds) + " rounds of strain cuts ran out"};
    }
    over_before = over;
    // With a mirror the leading pieces are cut, and the cuts' images cut the others.
    const std::vector<bool> leading = leading_pieces(result);
    for (std::size_t p = 0; p < leading.size(); ++p) to_cut[p] = to_cut[p] && leading[p];
    // A piece whose layout overlaps itself is split first (overlap_split.h): each half, no longer held
    // by the other, relaxes on from its part of the layout.
    const std::size_t seams_before = result.cut.cut.seams.size();
    std::size_t split = 0;
    if (result.overlap_cuts < static_cast<std::size_t>(options.max_overlap_cuts) &&
        count_outline_crossings(opened, result.flattening.uv) > 0) {
      split = add_overlap_cuts(graph, opened, result.flattening.uv, result.cut.cut,
                               static_cast<std::size_t>(options.max_overlap_cuts) - result.overlap_cuts,
                               smallest_split_part(graph, options), leading);
      result.overlap_cuts += split;
      add_images(graph, result, seams_before);
    }
    const std::size_t seams_after_split = result.cut.cut.seams.size();
    // Each new cut runs inside one piece (it stops at the first vertex on the cut, or, splitting, on
    // its rim).
    const auto piece_of_seam = [&](std::size_t k) {
      const auto& path = result.cut.cut.seams[k].vertices;
      const std::uint32_t edge = graph.edge_between(path[0], path[1]);
      return opened.piece[graph.edge_faces[edge][0] != no_face ? graph.edge_faces[edge][0] : graph.edge_faces[edge][1]];
    };
    std::vector<bool> piece_cut(opened.pieces.size(), false);
    for (std::size_t k = seams_before; k < result.cut.cut.seams.size(); ++k) {
      piece_cut[piece_of_seam(k)] = true;
      to_cut[piece_of_seam(k)] = false;
    }
    StrainCutOptions cut_options;
    cut_options.bound = options.max_strain;
    cut_options.budget = static_cast<std::size_t>(options.max_cuts) - result.strain_cuts;
    cut_options.map = options.cut.cut.map;
    cut_options.min_length = options.min_dart_length;
    if (result.cut.mirror) {
      cut_options.sources = leading_vertices(graph, *result.cut.mirror, opened, mirror_pieces(*result.cut.mirror, opened));
    }
    const std::size_t added = add_strain_cuts(graph, opened, strain, to_cut, result.cut.cut, cut_options);
    add_images(graph, result, seams_after_split);
    if (added + split == 0) return {false, "no vertex off the cut is over the bound: the strain lies along the cut"};
    if (split > 0) over_before = std::numeric_limits<double>::infinity();
    result.strain_cuts += added;
    for (std::size_t k = seams_after_split; k < result.cut.cut.seams.size(); ++k) piece_cut[piece_of_seam(k)] = true;
    OpenedMesh further = open_along_seams(graph, result.cut.cut.seam_edge);
    const std::vector<Vec2> carried = carry_over(opened, further, result.flattening.uv);
    // A piece no cut touched is one piece of the mesh opened further, as it was: it keeps its layout.
    std::vector<std::optional<PieceFlattening>> settled(further.pieces.size());
    for (std::size_t f = 0; f < further.faces.size(); ++f) {
      const std::uint32_t was = opened.piece[f];
      if (!piece_cut[was]) {
        settled[further.piece[f]] = result.flattening.pieces[was];
      } else {
        ++face_rounds[f];
      }
    }
    result.cut.opened = std::move(further);
    result.positions = opened_positions(graph, result.cut.opened);
    result.flattening = map_pieces_rigidly(result.cut.opened, result.positions, options.rigid_iterations,
                                           options.rigid_tolerance, carried, settled);
    make_symmetric(result);
    ++result.strain_rounds;
  }
}

// The strain strategy's final relaxation: the springs (eq. 4) by steps that turn no triangle over
// where none is (pieces with flips freely, only when no fallback removes their flips after). The
// springs weigh every edge's length, not the strain: a piece whose last round's layout met the bound
// and that they would move past it keeps that layout.
void relax_for_the_bound(const FlattenJobOptions& options, FlattenJobResult& result) {
  const OpenedMesh& opened = result.cut.opened;
  const Flattening rounds = result.flattening;
  relax_further(opened, result.positions, result.flattening, options.flattening, !options.injective_fallback);
  const auto strain_of = [&](const Flattening& flattening) {
    return piece_strain(opened, result.positions, bound_strain(options, opened, result.positions, flattening.uv),
                        options.strain_quantile, options.max_strain);
  };
  const std::vector<PieceStrain> before = strain_of(rounds), after = strain_of(result.flattening);
  std::vector<bool> keep_rounds(before.size(), false);
  for (std::size_t p = 0; p < before.size(); ++p) {
    keep_rounds[p] = before[p].at_quantile <= options.max_strain && after[p].at_quantile > options.max_strain;
  }
  keep_layouts(opened, rounds, keep_rounds, result.flattening);
}

// Every piece of the final pattern against the strain bound, and the verdict on the whole pattern.
void report_pieces(const FlattenJobOptions& options, const std::vector<int>& face_rounds, const StrainStop& stop,
                   FlattenJobResult& result) {
  const OpenedMesh& opened = result.cut.opened;
  const std::vector<double> strain = bound_strain(options, opened, result.positions, result.flattening.uv);
  const std::vector<PieceStrain> pieces =
      piece_strain(opened, result.positions, strain, options.strain_quantile, options.max_strain);
  result.piece_reports.assign(pieces.size(), PieceReport{});
  if (options.fabric) {
    const FabricStrain fabric = fabric_strain(opened, result.positions, result.flattening.uv, piece_grains(options, opened));
    const std::vector<PieceStrain> warp = piece_strain(opened, result.positions, fabric.warp, options.strain_quantile, options.fabric->max_warp);
    const std::vector<PieceStrain> weft = piece_strain(opened, result.positions, fabric.weft, options.strain_quantile, options.fabric->max_weft);
    for (std::size_t p = 0; p < pieces.size(); ++p) result.piece_reports[p].fabric = {warp[p], weft[p]};
  }
  for (std::size_t f = 0; f < opened.faces.size() && f < face_rounds.size(); ++f) {
    int& rounds = result.piece_reports[opened.piece[f]].rounds;
    rounds = std::max(rounds, face_rounds[f]);
  }
  // Per piece, its vertices in the forbidden region, which no strain cut could pass.
  std::vector<std::size_t> forbidden_in_piece(pieces.size(), 0);
  if (!result.cut.cut.forbidden.empty()) {
    std::vector<bool> counted(opened.source_vertex.size(), false);
    for (std::size_t f = 0; f < opened.faces.size(); ++f) {
      for (std::uint32_t v : opened.faces[f]) {
        if (counted[v] || !result.cut.cut.forbidden[opened.source_vertex[v]]) continue;
        counted[v] = true;
        ++forbidden_in_piece[opened.piece[f]];
      }
    }
  }
  std::size_t not_converged = 0;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    PieceReport& report = result.piece_reports[p];
    report.strain = pieces[p];
    if (result.flattening.pieces[p].status == RelaxationStatus::solver_failed) {
      report.status = PieceStatus::solver_failed;
    } else if (pieces[p].at_quantile > options.max_strain) {
      if (!options.automatic_cuts) {
        report.status = PieceStatus::bound_not_met;
        report.why = "auto_cuts is false: only the given seams and the cuts that make disks";
      } else if (options.strategy != CutStrategy::strain) {
        report.status = PieceStatus::bound_not_met;
        report.why = std::string("strategy ") + to_string(options.strategy) + " does not cut for strain";
      } else if (forbidden_in_piece[p] > 0) {
        report.status = PieceStatus::bound_not_met;
        report.why = "forbidden region: no cut may pass " + std::to_string(forbidden_in_piece[p]) + " of its vertices" +
                     (stop.why.empty() ? std::string() : "; " + stop.why);
      } else if (stop.why.empty()) {
        // The rounds met the bound; the final relaxation or an overlap split moved the piece past it.
        report.status = PieceStatus::bound_not_met;
        report.why = "the final relaxation moved the piece past the bound";
      } else {
        report.status = stop.rounds_ran_out ? PieceStatus::iteration_cap : PieceStatus::bound_not_met;
        report.why = stop.why;
      }
    }
    if (report.status != PieceStatus::converged) ++not_converged;
  }
  PatternVerdict& verdict = result.verdict;
  verdict = {};
  const auto figure = [](double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", value);
    return std::string(text);
  };
  if (result.metrics.area_distortion > 1.0) {
    verdict.problems.push_back("area distortion " + figure(result.metrics.area_distortion) +
                               " is over 1: the pattern is far from its surface");
  }
  if (result.metrics.flipped_triangles > 0) {
    verdict.problems.push_back(std::to_string(result.metrics.flipped_triangles) + " triangles are flipped");
  }
  if (not_converged > 0) {
    verdict.problems.push_back(std::to_string(not_converged) + " of " + std::to_string(pieces.size()) +
                               (options.fabric ? " pieces did not meet the fabric's bounds (warp " + figure(options.fabric->max_warp) +
                                                     ", weft " + figure(options.fabric->max_weft) + ")"
                                               : " pieces did not meet the strain bound " + figure(options.max_strain)));
  }
  verdict.good = verdict.problems.empty();
}

}  // namespace

FlattenJobResult run_flatten_job(const PolygonSoup& soup, const FlattenJobOptions& given) {
  FlattenJobOptions options = given;  // its layout's grain placed on the mesh once the cut has made it
  CutJobOptions cut_options = options.cut;
  cut_options.cut.curvature_cuts =
      options.automatic_cuts && (options.strategy == CutStrategy::curvature || options.strategy == CutStrategy::automatic);
  if (options.strategy == CutStrategy::automatic && !cut_options.cut.max_candidate_share) {
    cut_options.cut.max_candidate_share = 0.1;  // see CutOptions: the real meshes stay at 0.1 % or less
  }
  const JobControl no_control;
  const JobControl& control = options.control != nullptr ? *options.control : no_control;
  FlattenJobResult result;
  control.checkpoint("cut", 0.0);
  result.cut = run_cut_job(soup, cut_options);
  options.layout.grain = place_grain(result.cut.intake.mesh, soup.polygon_count(), options.grain);
  const auto start = std::chrono::steady_clock::now();
  const MeshGraph& graph = result.cut.graph;
  const bool flip_cuts_wanted =
      options.automatic_cuts && (options.strategy == CutStrategy::flips || options.strategy == CutStrategy::automatic);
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
  std::vector<int> face_rounds;
  StrainStop strain_stop;
  if (options.strategy == CutStrategy::strain) {
    strain_stop = cut_for_strain(graph, options, control, result, face_rounds);
    result.flatten_timings.rounds = lap(since);
    control.checkpoint("flatten", 0.9);
    relax_for_the_bound(options, result);
    result.metrics = measure_pattern(graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv, false);
  }
  while (options.strategy != CutStrategy::strain) {
    // Flip-cut rounds take most of the time; each is counted as a share of the cuts still allowed.
    control.checkpoint("flatten", 0.05 + 0.85 * static_cast<double>(result.flip_cuts) / std::max(1, options.max_flip_cuts));
    const OpenedMesh& opened = result.cut.opened;
    result.positions = opened_positions(graph, opened);
    result.flattening = flatten_pieces(opened, result.positions, round_options, carried_over, settled, further_iterations);
    make_symmetric(result);
    result.metrics = measure_pattern(graph, result.cut.cut, opened, result.positions, result.flattening.uv, false);
    if (!flip_cuts_wanted || result.metrics.flipped_triangles == 0 ||
        result.flip_cuts >= static_cast<std::size_t>(options.max_flip_cuts)) {
      break;
    }
    // A cut per large region of flipped triangles (the paper cuts one per flattening; several save
    // flattenings when a surface folds in several places).
    const std::size_t seams_before = result.cut.cut.seams.size();
    const std::size_t added = add_flip_cuts(graph, opened, result.metrics.face_flipped, result.cut.cut, options,
                                            static_cast<std::size_t>(options.max_flip_cuts) - result.flip_cuts, leading_pieces(result));
    if (added == 0) break;
    add_images(graph, result, seams_before);
    result.flip_cuts += added;
    OpenedMesh further = open_along_seams(graph, result.cut.cut.seam_edge);
    carried_over = carry_over(opened, further, result.flattening.uv);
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
  if (options.strategy != CutStrategy::strain) result.flatten_timings.rounds = lap(since);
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
  if (result.metrics.flipped_triangles == 0 && options.overlap_free) {
    control.checkpoint("overlap-free", 0.93);
    lay_out_overlapping_pieces(graph, options, result);
  }
  if (result.metrics.flipped_triangles == 0 && options.automatic_cuts) {
    control.checkpoint("split-overlaps", 0.94);
    split_overlapping_pieces(graph, options, result);
  }
  result.flatten_timings.overlap_splits = lap(since);
  std::vector<std::string> kept_why;
  if (options.equal_seam_sides) {
    control.checkpoint("seam-sides", 0.96);
    kept_why = equalise_seam_sides(graph, options, result);
    result.metrics = measure_pattern(graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv, false);
  }
  result.flatten_timings.seam_sides = lap(since);
  control.checkpoint("layout", 0.98);
  // The relaxations after the rounds moved each piece on its own: the pairs are laid out as each
  // other's images again, and measured so.
  const std::vector<double> asymmetry = make_symmetric(result);
  if (result.cut.mirror) {
    result.metrics = measure_pattern(graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv, false);
  }
  // Every measurement above was of the final pattern but for its overlap share, which they leave out;
  // the pieces' layout moves each rigidly, which changes no metric.
  result.metrics.overlap_share = overlap_share_of(result.metrics, result.cut.opened, result.flattening.uv);
  std::vector<PieceGrain> grains = lay_out_pieces(result.cut.opened, result.positions, result.flattening.uv, options.layout);
  report_pieces(options, face_rounds, strain_stop, result);
  explain_seam_sides(graph, options, kept_why, result);
  for (std::size_t p = 0; p < grains.size(); ++p) {
    if (grains[p].face) grains[p].face = result.cut.intake.mesh.source_face[*grains[p].face];
    result.piece_reports[p].grain = grains[p];
  }
  if (result.cut.mirror) {
    const PieceMirrors mirrors = mirror_pieces(*result.cut.mirror, result.cut.opened);
    for (std::size_t p = 0; p < grains.size(); ++p) {
      result.piece_reports[p].mirror = mirrors.piece[p];
      result.piece_reports[p].mirror_deviation = std::max(asymmetry[p], asymmetry[mirrors.piece[p]]);
    }
  }
  result.flatten_timings.layout = lap(since);
  result.flatten_ms = std::chrono::duration<double, std::milli>(since - start).count();
  result.cut.timings.total += result.flatten_ms;
  return result;
}

std::vector<GrainDirection> place_grain(const SurfaceMesh& mesh, std::size_t input_faces, std::span<const GivenGrain> grain) {
  std::vector<GrainDirection> placed;
  for (std::size_t k = 0; k < grain.size(); ++k) {
    const std::string where = "grain: item " + std::to_string(k) + ": ";
    const Vec3& d = grain[k].direction;
    if (!(norm(d) > 0.0) || !std::isfinite(norm(d))) throw Error(ErrorCode::invalid_parameter, where + "the direction has no length", {.parameter = "grain"});
    if (!grain[k].face) {
      placed.push_back({std::nullopt, d});
      continue;
    }
    const std::uint64_t face = *grain[k].face;
    if (face >= input_faces) {
      throw Error(ErrorCode::invalid_parameter, where + "face " + std::to_string(face) + " does not exist (the mesh has " +
                                                    std::to_string(input_faces) + " faces)", {.parameter = "grain"});
    }
    const auto kept = std::find(mesh.source_face.begin(), mesh.source_face.end(), face);
    if (kept == mesh.source_face.end()) {
      throw Error(ErrorCode::invalid_parameter, where + "face " + std::to_string(face) + " is one the intake dropped (degenerate or a duplicate)", {.parameter = "grain"});
    }
    placed.push_back({static_cast<std::uint32_t>(kept - mesh.source_face.begin()), d});
  }
  return placed;
}

}  // namespace flatcut
