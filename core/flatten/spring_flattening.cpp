#include "core/flatten/spring_flattening.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>
#include <utility>

#include "core/numerics/anderson_acceleration.h"
#include "core/flatten/foldover_untangling.h"
#include "core/platform/huge_pages.h"
#include "core/numerics/planar_solver.h"
#include "core/flatten/symmetric_dirichlet.h"
#include "core/mesh/vector_math.h"

namespace flatcut {
namespace {

struct Spring {
  std::uint32_t a, b;  // local vertex ids
  double rest;
};

// A large piece's springs and its systems' entries take hundreds of megabytes, written once as they
// are allocated: in huge pages (huge_pages.h).
using Springs = HugePageVector<Spring>;
using Entries = HugePageVector<PlanarSolver::Entry>;

// The point at distances (from_a, from_b) from a and b, on the left of a->b (counter-clockwise).
Vec2 apex_left_of(const Vec2& a, const Vec2& b, double from_a, double from_b) {
  const double d = std::max(distance(a, b), 1e-300);
  const double along = (from_a * from_a - from_b * from_b + d * d) / (2 * d);
  const double across = std::sqrt(std::max(0.0, from_a * from_a - along * along));
  const Vec2 unit{(b[0] - a[0]) / d, (b[1] - a[1]) / d};
  return {a[0] + along * unit[0] - across * unit[1], a[1] + along * unit[1] + across * unit[0]};
}

// Relaxations that keep orientation also keep each triangle's 2D area above this share of its 3D area.
// The spring energy does not see areas: bounded by orientation alone, its steps crushed triangles to
// slivers at the edge of folds (one of the cow's pattern was stretched 1.3 million times, beetle's 16
// million). 0.05, 0.1 and 0.25 all bound the stretch (L-infinity 4-24 on cow, spot, Vase, beetle);
// 0.1 costs the least area distortion (cow 0.0633 -> 0.0643, beetle and spot as before).
constexpr double min_area_ratio = 0.1;

// In the maps from vertices to unknowns: a vertex held where it is.
constexpr std::uint32_t held = std::numeric_limits<std::uint32_t>::max();

// Adds weight w on the edge between unknowns i and j to a graph Laplacian; a held end adds nothing
// (its side belongs to the right-hand side).
void add_edge(Entries& entries, std::uint32_t i, std::uint32_t j, double w) {
  if (i != held) entries.push_back({i, i, w});
  if (j != held) entries.push_back({j, j, w});
  if (i != held && j != held) {
    entries.push_back({i, j, -w});
    entries.push_back({j, i, -w});
  }
}

class PieceSolver {
 public:
  PieceSolver(const OpenedMesh& opened, std::span<const Vec3> positions, const std::vector<std::uint32_t>& faces,
              const FlatteningOptions& options)
      : opened_(opened), positions_(positions), faces_(faces), options_(options) {
    in_placed_.assign(opened_.faces.size(), false);
    local_.assign(opened_.source_vertex.size(), unnumbered);
    order_placement();
    number_vertices();
  }

  // Section 4.3: triangles placed one by one, then the spring system relaxed.
  PieceFlattening flatten(std::vector<Vec2>& uv) {
    place_triangles();
    unfold(unfold_iterations());
    return relax_all(uv);
  }

  // The same from the piece's layout in `start` instead of the placement.
  PieceFlattening flatten_from(std::span<const Vec2> start, std::vector<Vec2>& uv) {
    take_layout(start);
    unfold(unfold_iterations());
    return relax_all(uv);
  }

  // The piece's layout in `uv` relaxed further, by steps that turn no triangle over if none is
  // flipped; with flipped triangles by free steps, or not at all unless `with_flips`.
  std::optional<PieceFlattening> relax_further(std::vector<Vec2>& uv, bool with_flips) {
    take_layout(uv);
    const bool flipped = any_flipped(local_uv_);
    if (flipped && !with_flips) return std::nullopt;
    keep_orientation_ = !flipped;
    return relax_all(uv);
  }

  // After flatten() or flatten_from(): a piece with no flipped triangle relaxed on by up to
  // `iterations` steps that keep orientation and shapes, reusing the factorised spring system.
  void relax_on(PieceFlattening& report, int iterations, std::vector<Vec2>& uv) {
    if (any_flipped(local_uv_)) return;
    keep_orientation_ = true;
    report.converged = false;
    relax(report, report.iterations + iterations);
    put_layout(uv);
  }

  // From the piece's layout in `uv`, a layout with no flipped triangle: the flipped ones untangled in
  // place, or, failing that, Tutte's embedding in a circle; then relaxed by the symmetric Dirichlet
  // energy, whose barrier keeps every triangle the right way round, and last the springs by steps
  // that turn none over. A piece with no flips is left as it is.
  // The symmetric Dirichlet energy does the relaxing because the springs' steps are soon blocked from
  // either start (1 to 10 steps on the cow, camelhead and Vase): a triangle the untangling left below
  // a tenth of its area may not shrink, and the springs' step shrinks some. From the untangled
  // pattern it needs 14 to 20 steps, from Tutte's embedding 88 (the cow) or more.
  std::optional<PieceFlattening> remove_flips(std::vector<Vec2>& uv) {
    take_layout(uv);
    if (!any_flipped(local_uv_)) return std::nullopt;
    keep_orientation_ = true;
    const std::vector<std::array<Vec2, 3>> rest = rest_triangles();
    if (!untangle(rest)) embed_in_circle();
    minimise_symmetric_dirichlet(local_faces_, rest, local_uv_);
    return relax_all(uv);
  }

 private:
  // Starts from the piece's part of `uv` (per opened vertex) instead of placing the triangles: every
  // face counts as placed, so that the springs cover the whole piece.
  void take_layout(std::span<const Vec2> uv) {
    for (std::size_t i = 0; i < global_.size(); ++i) local_uv_[i] = uv[global_[i]];
    for (std::uint32_t f : faces_) mark_placed(f);
  }

  // The piece's layout into `uv` (per opened vertex); take_layout() the other way.
  void put_layout(std::vector<Vec2>& uv) const {
    for (std::size_t i = 0; i < global_.size(); ++i) uv[global_[i]] = local_uv_[i];
  }

  PieceFlattening relax_all(std::vector<Vec2>& uv) {
    set_springs(springs_of(placed_order_), global_.size());
    PieceFlattening report;
    relax(report, options_.max_iterations);
    put_layout(uv);
    return report;
  }

  // Local ids in the order the placement reaches the vertices: the seed face's corners 0, 1, 2, then
  // each face's new corner. So the placed vertices are always the first ones, a partial spring system
  // covers just them, and the vertex every relaxation pins (0) is placed first.
  void number_vertices() {
    for (const Placement& step : placement_) {
      for (std::uint32_t v : opened_.faces[step.face]) {
        if (local_[v] == unnumbered) local_[v] = static_cast<std::uint32_t>(global_.size()), global_.push_back(v);
      }
    }
    local_uv_.assign(global_.size(), {0.0, 0.0});
    for (std::uint32_t f : faces_) {
      const auto& c = opened_.faces[f];
      local_faces_.push_back({local(c[0]), local(c[1]), local(c[2])});
      rest_area_.push_back(0.5 * doubled_area(position(c[0]), position(c[1]), position(c[2])));
    }
  }

  // Tutte's embedding: the boundary loop on a circle of the same perimeter (spaced by 3D arc length),
  // every interior vertex at the average of its neighbours. For a disk this places every triangle
  // with the same orientation (Floater), the start the injective relaxation keeps.
  void embed_in_circle() {
    const TriMesh& mesh = opened_.topology;
    OpenMesh::SmartHalfedgeHandle start;
    for (std::uint32_t f : faces_) {
      for (auto h : mesh.fh_range(mesh.face_handle(static_cast<int>(f)))) {
        if (h.opp().is_boundary()) start = h.opp();
      }
    }
    std::vector<std::uint32_t> loop;
    for (auto h = start; loop.empty() || h != start; h = h.next()) loop.push_back(static_cast<std::uint32_t>(h.from().idx()));
    std::vector<double> arc(loop.size() + 1, 0.0);
    for (std::size_t i = 0; i < loop.size(); ++i) {
      arc[i + 1] = arc[i] + distance(position(loop[i]), position(loop[(i + 1) % loop.size()]));
    }
    const double perimeter = arc.back(), radius = perimeter / (2 * 3.14159265358979323846);
    std::vector<bool> on_boundary(global_.size(), false);
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const double angle = 2 * 3.14159265358979323846 * arc[i] / perimeter;
      local_uv_[local(loop[i])] = {radius * std::cos(angle), radius * std::sin(angle)};
      on_boundary[local(loop[i])] = true;
    }
    std::vector<bool> interior(global_.size());
    for (std::size_t v = 0; v < global_.size(); ++v) interior[v] = !on_boundary[v];
    local_uv_ = averaged(local_uv_, interior);
    // The loop may run either way round: mirror if the faces came out clockwise.
    double signed_area = 0.0;
    for (const auto& face : local_faces_) signed_area += signed_area_of(local_uv_, face);
    if (signed_area < 0) {
      for (Vec2& q : local_uv_) q[1] = -q[1];
    }
  }

  // `uv` with every free vertex at the weighted average of its neighbours and the others held: Tutte's
  // embedding of the free part inside the held part (one sparse solve).
  std::vector<Vec2> averaged(std::vector<Vec2> uv, const std::vector<bool>& is_free) const {
    std::vector<std::uint32_t> unknown(global_.size(), held);
    std::uint32_t count = 0;
    for (std::size_t v = 0; v < global_.size(); ++v) {
      if (is_free[v]) unknown[v] = count++;
    }
    if (count == 0) return uv;
    Entries entries;
    entries.reserve(12 * local_faces_.size());
    std::vector<Vec2> rhs(count, {0.0, 0.0});
    for (const auto& face : local_faces_) {
      for (int k = 0; k < 3; ++k) {
        // Each directed face edge i -> j adds j to i's neighbours; interior edges come from both faces,
        // boundary edges from one, so interior neighbours count twice and boundary ones once: the
        // weights stay positive, which is all the embedding theorem needs.
        const std::uint32_t i = face[static_cast<std::size_t>(k)], j = face[static_cast<std::size_t>((k + 1) % 3)];
        for (const auto& [a, b] : {std::pair{i, j}, std::pair{j, i}}) {
          if (unknown[a] == held) continue;
          entries.push_back({unknown[a], unknown[a], 1.0});
          if (unknown[b] != held) {
            entries.push_back({unknown[a], unknown[b], -1.0});
          } else {
            rhs[unknown[a]][0] += uv[b][0];
            rhs[unknown[a]][1] += uv[b][1];
          }
        }
      }
    }
    PlanarSolver solver(count, entries);
    solver.solve_in_place(rhs);
    for (std::size_t v = 0; v < global_.size(); ++v) {
      if (unknown[v] != held) uv[v] = rhs[unknown[v]];
    }
    return uv;
  }

  // Frees the vertices within a few rings of the flipped triangles and untangles them
  // (untangle_foldovers), the rest of the piece held. The rings double until no triangle is flipped;
  // false once they would free more than half of the piece and flips remain. rest: rest_triangles().
  bool untangle(std::span<const std::array<Vec2, 3>> rest) {
    const std::size_t n = global_.size();
    std::vector<std::vector<std::uint32_t>> neighbours(n);
    for (const auto& face : local_faces_) {
      for (std::size_t k = 0; k < 3; ++k) neighbours[face[k]].push_back(face[(k + 1) % 3]), neighbours[face[(k + 1) % 3]].push_back(face[k]);
    }
    std::vector<std::uint32_t> front;
    std::vector<bool> is_free(n, false);
    std::size_t free_count = 0;
    for (const auto& face : local_faces_) {
      if (signed_area_of(local_uv_, face) > 0.0) continue;
      for (std::uint32_t v : face) {
        if (!is_free[v]) is_free[v] = true, front.push_back(v), ++free_count;
      }
    }
    const std::vector<Vec2> start = local_uv_;
    bool untangled = false;
    for (int rings = 1, grown = 0; !untangled; rings *= 2) {
      for (; grown < rings && !front.empty(); ++grown) {
        std::vector<std::uint32_t> next;
        for (std::uint32_t v : front) {
          for (std::uint32_t w : neighbours[v]) {
            if (!is_free[w]) is_free[w] = true, next.push_back(w), ++free_count;
          }
        }
        front.swap(next);
      }
      // Past half the piece a local untangling saves little over re-embedding the whole piece.
      if (2 * free_count > n) break;
      local_uv_ = start;
      untangled = untangle_foldovers(local_faces_, rest, is_free, local_uv_).untangled;
      if (front.empty()) break;  // the whole piece was free
    }
    if (!untangled) local_uv_ = start;
    return untangled;
  }

  // A piece of options_.preconditioned_from vertices or more: its unfolding keeps its factor, rounded,
  // for relax_preconditioned(), and takes fewer steps.
  bool is_large() const { return global_.size() >= options_.preconditioned_from; }

  // The unfolding's steps for this piece.
  int unfold_iterations() const {
    if (!is_large()) return options_.unfold_iterations;
    return std::min(options_.unfold_iterations, options_.preconditioned_unfold_iterations);
  }

  // As-rigid-as-possible steps (Liu et al. 2008) on the placed layout: each triangle's best rotation
  // of its own flat copy (local; a rotation never mirrors, so folded triangles are pulled back over),
  // then the positions closest to all of them (global, cotangent Laplacian factorised once). The spring
  // energy, which does not see orientation, would keep a fold; this stage undoes folds first.
  void unfold(int iterations) {
    // Vertex 0 is held (the energy does not see translations); vertex v > 0 is unknown v - 1.
    const auto n = static_cast<std::uint32_t>(global_.size() - 1);
    if (iterations <= 0 || n == 0) return;
    const auto unknown = [](std::uint32_t v) { return v > 0 ? v - 1 : held; };
    // Each face's edges in its own plane, and their cotangent weights.
    struct FlatFace {
      std::array<Vec2, 3> edge;      // corner k - corner k+1 of the flat copy
      std::array<double, 3> weight;  // of edge k, from the angle at corner k+2
    };
    HugePageVector<FlatFace> flat(local_faces_.size());
    const std::vector<std::array<Vec2, 3>> rest = rest_triangles();
    for (std::size_t f = 0; f < local_faces_.size(); ++f) {
      for (std::size_t k = 0; k < 3; ++k) {
        const Vec2& a = rest[f][k];
        const Vec2& b = rest[f][(k + 1) % 3];
        const Vec2& o = rest[f][(k + 2) % 3];
        flat[f].edge[k] = {a[0] - b[0], a[1] - b[1]};
        const double ux = a[0] - o[0], uy = a[1] - o[1], vx = b[0] - o[0], vy = b[1] - o[1];
        const double cross = std::abs(ux * vy - uy * vx);
        // Clamped at a small positive weight: obtuse angles would make the system indefinite.
        flat[f].weight[k] = std::max(0.5 * (ux * vx + uy * vy) / std::max(cross, 1e-300), 1e-3);
      }
    }
    Entries entries;
    entries.reserve(12 * local_faces_.size());  // grown instead, its copies were a sixth of a large job's page faults
    for (std::size_t f = 0; f < local_faces_.size(); ++f) {
      for (std::size_t k = 0; k < 3; ++k) {
        add_edge(entries, unknown(local_faces_[f][k]), unknown(local_faces_[f][(k + 1) % 3]), flat[f].weight[k]);
      }
    }
    // A large piece keeps the factor as relax_preconditioned()'s preconditioner, rounded to float:
    // that halves the memory each solve reads, and the global steps, taken as corrections from the
    // current layout, reach the exact steps' fixed point all the same.
    PlanarSolver solver(n, entries, is_large() ? PlanarSolver::Storage::rounded : PlanarSolver::Storage::exact);
    if (!solver.ok()) return;
    // The global step's residual b - A x: what each edge's rotated flat copy pulls beyond where the
    // edge is (the held vertex's side of A x cancels against its side of b).
    std::vector<Vec2> residual(n);
    for (int iteration = 0; iteration < iterations; ++iteration) {
      std::fill(residual.begin(), residual.end(), Vec2{0.0, 0.0});
      for (std::size_t f = 0; f < local_faces_.size(); ++f) {
        const auto& c = local_faces_[f];
        // Best rotation, from the weighted covariance of the face's edges (flat copy against current):
        // its cosine and sine are (a + d, cc - b) normalised.
        double a = 0, b = 0, cc = 0, d = 0;
        std::array<Vec2, 3> now;  // edge k as it lies
        for (std::size_t k = 0; k < 3; ++k) {
          const double w = flat[f].weight[k], ex = flat[f].edge[k][0], ey = flat[f].edge[k][1];
          const Vec2 &from = local_uv_[c[k]], &to = local_uv_[c[(k + 1) % 3]];
          now[k] = {from[0] - to[0], from[1] - to[1]};
          a += w * now[k][0] * ex, b += w * now[k][0] * ey, cc += w * now[k][1] * ex, d += w * now[k][1] * ey;
        }
        const double length = std::sqrt((a + d) * (a + d) + (cc - b) * (cc - b));
        const double cs = length > 0 ? (a + d) / length : 1.0, sn = length > 0 ? (cc - b) / length : 0.0;
        for (std::size_t k = 0; k < 3; ++k) {
          const double w = flat[f].weight[k], ex = flat[f].edge[k][0], ey = flat[f].edge[k][1];
          const double rx = w * (cs * ex - sn * ey - now[k][0]), ry = w * (sn * ex + cs * ey - now[k][1]);
          const std::uint32_t from = c[k], to = c[(k + 1) % 3];
          if (from > 0) residual[from - 1][0] += rx, residual[from - 1][1] += ry;
          if (to > 0) residual[to - 1][0] -= rx, residual[to - 1][1] -= ry;
        }
      }
      solver.solve_in_place(residual);
      for (std::uint32_t i = 0; i < n; ++i) local_uv_[i + 1][0] += residual[i][0], local_uv_[i + 1][1] += residual[i][1];
    }
    if (is_large()) unfold_system_.emplace(std::move(solver));
  }

  // Each face's 3D triangle laid flat, counter-clockwise, corners in the face's order.
  std::vector<std::array<Vec2, 3>> rest_triangles() const {
    std::vector<std::array<Vec2, 3>> rest(local_faces_.size());
    for (std::size_t f = 0; f < local_faces_.size(); ++f) {
      const auto& c = local_faces_[f];
      const Vec3 &p0 = position(global_[c[0]]), &p1 = position(global_[c[1]]), &p2 = position(global_[c[2]]);
      const double l01 = distance(p0, p1);
      rest[f] = {Vec2{0, 0}, Vec2{l01, 0}, apex_left_of({0, 0}, {l01, 0}, distance(p0, p2), distance(p1, p2))};
    }
    return rest;
  }

  // Whether going from the current layout (no flipped triangle) to `trial` keeps every triangle's 2D
  // area above min_area_ratio of its 3D area, or, for one already below, from shrinking further.
  bool keeps_shapes(const std::vector<Vec2>& trial) const {
    for (std::size_t f = 0; f < local_faces_.size(); ++f) {
      const double area = signed_area_of(trial, local_faces_[f]);
      if (area <= 0.0 || area < std::min(signed_area_of(local_uv_, local_faces_[f]), min_area_ratio * rest_area_[f])) return false;
    }
    return true;
  }

  // Shortens the step from the current layout to `trial` until it keeps every triangle's shape
  // (keeps_shapes); false if even a millionth of it would not.
  bool step_keeping_shapes(std::vector<Vec2>& trial) const {
    const std::vector<Vec2> target = trial;
    double fraction = 1.0;
    while (!keeps_shapes(trial)) {
      fraction /= 2;
      if (fraction < 1e-6) return false;
      for (std::size_t v = 0; v < trial.size(); ++v) {
        trial[v] = {local_uv_[v][0] + fraction * (target[v][0] - local_uv_[v][0]),
                    local_uv_[v][1] + fraction * (target[v][1] - local_uv_[v][1])};
      }
    }
    return true;
  }

  // The unknowns of a layout's first `vertices` vertices but the pinned first one, as one array (Vec2 is
  // two packed doubles).
  static std::span<double> unknowns_of(std::vector<Vec2>& uv, std::size_t vertices) {
    static_assert(sizeof(Vec2) == 2 * sizeof(double));
    return {uv[1].data(), 2 * (vertices - 1)};
  }

  static double signed_area_of(const std::vector<Vec2>& uv, const std::array<std::uint32_t, 3>& face) {
    return 0.5 * doubled_signed_area(uv[face[0]], uv[face[1]], uv[face[2]]);
  }

  bool any_flipped(const std::vector<Vec2>& uv) const {
    return std::any_of(local_faces_.begin(), local_faces_.end(),
                       [&](const auto& face) { return signed_area_of(uv, face) <= 0.0; });
  }

  std::uint32_t local(std::uint32_t v) const { return local_[v]; }
  const Vec3& position(std::uint32_t v) const { return positions_[v]; }

  // The face farthest (in face steps) from the piece's boundary, so that the placement front grows
  // evenly outwards and closes last where the piece is open.
  std::uint32_t deepest_face() const {
    const TriMesh& mesh = opened_.topology;
    constexpr std::uint32_t unreached = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> depth(opened_.faces.size(), unreached);
    std::queue<std::uint32_t> queue;
    for (std::uint32_t f : faces_) {
      for (auto h : mesh.fh_range(mesh.face_handle(static_cast<int>(f)))) {
        if (mesh.is_boundary(mesh.opposite_halfedge_handle(h)) && depth[f] == unreached) depth[f] = 0, queue.push(f);
      }
    }
    std::uint32_t deepest = faces_[0];
    while (!queue.empty()) {
      const std::uint32_t f = queue.front();
      queue.pop();
      deepest = f;
      for (auto h : mesh.fh_range(mesh.face_handle(static_cast<int>(f)))) {
        const auto g = mesh.opposite_face_handle(h);
        if (g.is_valid() && depth[static_cast<std::size_t>(g.idx())] == unreached) {
          depth[static_cast<std::size_t>(g.idx())] = depth[f] + 1;
          queue.push(static_cast<std::uint32_t>(g.idx()));
        }
      }
    }
    return deepest;
  }

  // The order of the placement: breadth first across uncut edges from the deepest face, each face
  // with the halfedge (its own) of the edge it is placed across.
  void order_placement() {
    const TriMesh& mesh = opened_.topology;
    std::vector<bool> reached(opened_.faces.size(), false);
    const std::uint32_t seed = deepest_face();
    placement_.push_back({seed, OpenMesh::HalfedgeHandle()});
    reached[seed] = true;
    for (std::size_t next = 0; next < placement_.size(); ++next) {
      for (auto h : mesh.fh_range(mesh.face_handle(static_cast<int>(placement_[next].face)))) {
        const auto neighbour = h.opp().face();
        if (!neighbour.is_valid() || reached[static_cast<std::size_t>(neighbour.idx())]) continue;
        reached[static_cast<std::size_t>(neighbour.idx())] = true;
        placement_.push_back({static_cast<std::uint32_t>(neighbour.idx()), h.opp()});
      }
    }
  }

  // Triangles placed one by one in the placement's order, each new corner where its two 3D edge
  // lengths put it, on the side that keeps the face counter-clockwise. As in the energy model, the
  // partial spring system is relaxed as it grows (whenever the placed faces have doubled, up to
  // max_partial_vertices), so that the front carries no accumulated strain when it closes.
  void place_triangles() {
    const TriMesh& mesh = opened_.topology;
    const auto first = opened_.faces[placement_[0].face];
    local_uv_[0] = {0.0, 0.0};
    local_uv_[1] = {distance(position(first[0]), position(first[1])), 0.0};
    local_uv_[2] = apex_left_of(local_uv_[0], local_uv_[1], distance(position(first[0]), position(first[2])),
                                distance(position(first[1]), position(first[2])));
    std::uint32_t placed_vertices = 3;
    mark_placed(placement_[0].face);
    std::size_t next_relaxation = 64;
    for (std::size_t k = 1; k < placement_.size(); ++k) {
      // The face's edge b -> a is shared with a placed face; its far corner c follows.
      const OpenMesh::HalfedgeHandle across = placement_[k].across;
      const auto b = static_cast<std::uint32_t>(mesh.from_vertex_handle(across).idx());
      const auto a = static_cast<std::uint32_t>(mesh.to_vertex_handle(across).idx());
      const auto c = static_cast<std::uint32_t>(mesh.to_vertex_handle(mesh.next_halfedge_handle(across)).idx());
      if (local(c) == placed_vertices) {  // not placed yet: the next local id (number_vertices)
        local_uv_[placed_vertices++] = apex_left_of(local_uv_[local(b)], local_uv_[local(a)], distance(position(b), position(c)),
                                                    distance(position(a), position(c)));
      }
      mark_placed(placement_[k].face);
      if (placed_order_.size() >= next_relaxation && placed_order_.size() < faces_.size() &&
          placed_vertices < options_.max_partial_vertices) {
        set_springs(springs_of(placed_order_), placed_vertices);
        PieceFlattening partial;
        relax(partial, options_.partial_iterations);
        next_relaxation = 2 * placed_order_.size();
      }
    }
  }

  void mark_placed(std::uint32_t face) {
    in_placed_[face] = true;
    placed_order_.push_back(face);
  }

  // Springs of the faces in `faces` (all of them placed): every edge once, and a hinge spring across
  // every edge whose two faces are both in the set.
  Springs springs_of(const std::vector<std::uint32_t>& faces) const {
    const TriMesh& mesh = opened_.topology;
    Springs springs;
    springs.reserve(3 * faces.size());  // about 3/2 edges and as many hinges per face
    for (std::uint32_t f : faces) {
      for (auto h : mesh.fh_range(mesh.face_handle(static_cast<int>(f)))) {
        const auto from = static_cast<std::uint32_t>(mesh.from_vertex_handle(h).idx());
        const auto to = static_cast<std::uint32_t>(mesh.to_vertex_handle(h).idx());
        const auto opposite = mesh.opposite_halfedge_handle(h);
        const auto other = mesh.face_handle(opposite);
        const bool shared = other.is_valid() && in_placed_[static_cast<std::size_t>(other.idx())];
        // A shared edge once (from its smaller-index halfedge), an edge on the set's rim from its face.
        if (shared && h.idx() > opposite.idx()) continue;
        springs.push_back({local(from), local(to), distance(position(from), position(to))});
        if (!shared || !options_.hinge_springs) continue;
        const auto c = static_cast<std::uint32_t>(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)).idx());
        const auto d = static_cast<std::uint32_t>(mesh.to_vertex_handle(mesh.next_halfedge_handle(opposite)).idx());
        // Unfold the two triangles about from->to: c lies left of it, d right.
        const Vec2 p_from{0.0, 0.0}, p_to{distance(position(from), position(to)), 0.0};
        const Vec2 p_c = apex_left_of(p_from, p_to, distance(position(from), position(c)), distance(position(to), position(c)));
        const Vec2 p_d = apex_left_of(p_to, p_from, distance(position(to), position(d)), distance(position(from), position(d)));
        springs.push_back({local(c), local(d), distance(p_c, p_d)});
      }
    }
    return springs;
  }

  double energy(const std::vector<Vec2>& uv) const {
    double total = 0.0;
    for (const Spring& s : springs_) {
      const double stretch = distance(uv[s.a], uv[s.b]) - s.rest;
      total += 0.5 * options_.spring_constant * stretch * stretch;
    }
    return total;
  }

  // The global step's matrix for springs_: their graph Laplacian over the system's vertices, unknown
  // v - 1 for vertex v (vertex 0 is pinned).
  void factorise_springs() {
    Entries entries;
    entries.reserve(4 * springs_.size());
    const auto unknown = [](std::uint32_t v) { return v > 0 ? v - 1 : held; };
    for (const Spring& s : springs_) add_edge(entries, unknown(s.a), unknown(s.b), 1.0);
    spring_system_.emplace(system_size_ - 1, entries);
  }

  // Sets the springs to relax, which join the first `system_size` vertices (all of them reached); their
  // system is factorised when first needed.
  void set_springs(Springs springs, std::size_t system_size) {
    springs_ = std::move(springs);
    system_size_ = system_size;
    spring_system_.reset();
  }

  // Local-global minimisation of eq. 4. Each spring's term 1/2 (|P_a P_b| - d)^2 equals the least
  // value of 1/2 |P_a - P_b - d t|^2 over unit directions t, so the energy is minimised alternately over
  // the directions (local: t = (P_a - P_b) / |P_a - P_b|) and over the positions (global: one sparse
  // linear solve with the springs' graph Laplacian, factorised once; the first vertex stays put, as the
  // energy does not see translations). Neither step can raise the energy, so it decreases monotonically.
  void relax(PieceFlattening& report, int max_iterations) {
    const std::size_t n = system_size_;
    double current = energy(local_uv_);
    if (report.iterations == 0) report.initial_energy = current;  // a report that has taken no step yet
    report.final_energy = current;
    double rest_squares = 0.0;
    for (const Spring& s : springs_) rest_squares += s.rest * s.rest;
    // The energy of a 1e-9 relative stretch on every spring counts as none.
    const double negligible = 0.5 * options_.spring_constant * 1e-18 * rest_squares;
    if (current <= negligible || n < 2) {
      report.converged = true;
      return;
    }
    if (unfold_system_ && n == global_.size()) {
      relax_preconditioned(report, max_iterations, negligible);
      return;
    }
    if (!spring_system_) factorise_springs();
    if (!spring_system_->ok()) return;  // not positive definite: keep the layout
    PlanarSolver& solver = *spring_system_;
    const Vec2 pinned = local_uv_[0];
    // Whole layouts, so that the vertices past the system (not placed yet) keep their places.
    std::vector<Vec2> next_uv = local_uv_, candidate = local_uv_;
    // G: the local step (each spring's direction) and then the global one (the positions), from
    // local_uv_ into next_uv.
    const auto local_global_step = [&] {
      next_uv[0] = pinned;
      Vec2* rhs = next_uv.data() + 1;
      std::fill(rhs, rhs + (n - 1), Vec2{0.0, 0.0});
      for (const Spring& s : springs_) {
        const Vec2& p = local_uv_[s.a];
        const Vec2& q = local_uv_[s.b];
        const double length = distance(p, q);
        // A collapsed spring has no direction: any unit vector will do.
        const double tx = length > 0 ? (p[0] - q[0]) / length : 1.0, ty = length > 0 ? (p[1] - q[1]) / length : 0.0;
        const double fx = s.rest * tx, fy = s.rest * ty;
        if (s.a > 0) rhs[s.a - 1][0] += fx, rhs[s.a - 1][1] += fy;
        if (s.b > 0) rhs[s.b - 1][0] -= fx, rhs[s.b - 1][1] -= fy;
        // The pinned vertex's side of the Laplacian moves to the right-hand side.
        if (s.a == 0 && s.b > 0) rhs[s.b - 1][0] += pinned[0], rhs[s.b - 1][1] += pinned[1];
        if (s.b == 0 && s.a > 0) rhs[s.a - 1][0] += pinned[0], rhs[s.a - 1][1] += pinned[1];
      }
      solver.solve_in_place(std::span<Vec2>(rhs, n - 1));
    };
    // Anderson acceleration over the last 5 steps, its iterate kept only when its energy is below that
    // of the plain step G(x), so the energy still falls monotonically.
    AndersonAcceleration anderson(2 * (n - 1), 5);
    while (report.iterations < max_iterations) {
      ++report.iterations;
      local_global_step();
      if (keep_orientation_ && !step_keeping_shapes(next_uv)) break;  // blocked, not converged
      double next = energy(next_uv);
      if (anderson.accelerate(unknowns_of(local_uv_, n), unknowns_of(next_uv, n), unknowns_of(candidate, n)) &&
          !(keep_orientation_ && !keeps_shapes(candidate))) {
        const double candidate_energy = energy(candidate);
        if (candidate_energy < next) next_uv.swap(candidate), next = candidate_energy;
      }
      if (!(next < current)) {  // the directions were already optimal: a fixed point
        report.converged = true;
        break;
      }
      const bool stop = stops(current, next, negligible);
      local_uv_.swap(next_uv);
      current = next;
      if (stop) {
        report.converged = true;
        break;
      }
    }
    report.final_energy = current;
  }

  // The relaxations' stop after a step lowered the energy from `before` to `after`: by less than
  // relative_tolerance of it, or to where nothing is left to relax (`negligible`, relax()'s).
  bool stops(double before, double after, double negligible) const {
    return (before - after) / before < options_.relative_tolerance || after <= negligible;
  }

  // E at uv, and its gradient per vertex into `gradient` (vertex 0's left at zero: it is pinned).
  double energy_and_gradient(const std::vector<Vec2>& uv, std::vector<Vec2>& gradient) const {
    std::fill(gradient.begin(), gradient.end(), Vec2{0.0, 0.0});
    double total = 0.0;
    for (const Spring& s : springs_) {
      const Vec2& p = uv[s.a];
      const Vec2& q = uv[s.b];
      const double length = distance(p, q);
      const double stretch = length - s.rest;
      total += 0.5 * options_.spring_constant * stretch * stretch;
      if (!(length > 0)) continue;  // a collapsed spring's gradient has no direction: none
      const double f = options_.spring_constant * stretch / length;
      const double gx = f * (p[0] - q[0]), gy = f * (p[1] - q[1]);
      gradient[s.a][0] += gx, gradient[s.a][1] += gy;
      gradient[s.b][0] -= gx, gradient[s.b][1] -= gy;
    }
    gradient[0] = {0.0, 0.0};
    return total;
  }

  // relax() for a piece with unfold_system_: L-BFGS (Nocedal and Wright, algorithm 7.4) over every
  // vertex but the pinned one, its initial inverse Hessian half the inverse of the unfolding's
  // cotangent Laplacian M. Both M and the springs' Laplacian are Laplacians of the piece's mesh, the
  // springs' weighing about twice as much (hinges included), so M / 2 stands in for the latter: the
  // full step is accepted nearly always. Each step: one solve with M and one or two evaluations of E
  // by Armijo backtracking, so the energy falls monotonically; the stop is relax()'s. On the 921.6k
  // hemisphere (from 30 unfolding steps) 20-21 steps reach the energy 18 local-global ones reach
  // (0.065458 against 0.065457) without the springs' own factorisation: the job 14.4 -> 9.7 s.
  void relax_preconditioned(PieceFlattening& report, int max_iterations, double negligible) {
    const std::size_t n = global_.size();
    constexpr std::size_t memory = 5;  // the last steps the inverse Hessian is built from
    constexpr double preconditioner_scale = 0.5, armijo = 1e-4;
    const auto dot = [n](const auto& a, const auto& b) {
      double total = 0.0;
      for (std::size_t v = 1; v < n; ++v) total += a[v][0] * b[v][0] + a[v][1] * b[v][1];
      return total;
    };
    // A ring of the last steps s = x' - x and gradient changes y = g' - g, with 1 / (s . y).
    std::vector<HugePageVector<Vec2>> s(memory, HugePageVector<Vec2>(n)), y(memory, HugePageVector<Vec2>(n));
    std::array<double, memory> rho{}, alpha{};
    std::size_t stored = 0, newest = 0;
    std::vector<Vec2> gradient(n), trial_gradient(n), direction(n), trial(n);
    double current = energy_and_gradient(local_uv_, gradient);
    while (report.iterations < max_iterations) {
      ++report.iterations;
      // The two-loop recursion: direction = H gradient.
      direction = gradient;
      for (std::size_t k = 0; k < stored; ++k) {
        const std::size_t i = (newest + memory - k) % memory;
        alpha[i] = rho[i] * dot(s[i], direction);
        for (std::size_t v = 1; v < n; ++v) direction[v][0] -= alpha[i] * y[i][v][0], direction[v][1] -= alpha[i] * y[i][v][1];
      }
      unfold_system_->solve_in_place(std::span<Vec2>(direction.data() + 1, n - 1));
      for (std::size_t v = 1; v < n; ++v) direction[v][0] *= preconditioner_scale, direction[v][1] *= preconditioner_scale;
      for (std::size_t k = stored; k-- > 0;) {
        const std::size_t i = (newest + memory - k) % memory;
        const double beta = rho[i] * dot(y[i], direction);
        for (std::size_t v = 1; v < n; ++v) direction[v][0] += (alpha[i] - beta) * s[i][v][0], direction[v][1] += (alpha[i] - beta) * s[i][v][1];
      }
      const double slope = -dot(gradient, direction);  // of E along -direction
      if (!(slope < 0)) {  // not a descent direction: start the history over
        if (stored == 0) break;
        stored = 0;
        continue;
      }
      double step = 1.0, next = current;
      bool accepted = false;
      for (int halvings = 0; halvings < 30 && !accepted; ++halvings, step /= 2) {
        for (std::size_t v = 0; v < n; ++v) trial[v] = {local_uv_[v][0] - step * direction[v][0], local_uv_[v][1] - step * direction[v][1]};
        next = energy_and_gradient(trial, trial_gradient);
        accepted = next <= current + armijo * step * slope && !(keep_orientation_ && !keeps_shapes(trial));
      }
      if (!accepted) break;  // blocked (no step keeps shapes), or at the energy's floor: not converged
      newest = stored == 0 ? 0 : (newest + 1) % memory;
      stored = std::min(stored + 1, memory);
      for (std::size_t v = 0; v < n; ++v) {
        s[newest][v] = {trial[v][0] - local_uv_[v][0], trial[v][1] - local_uv_[v][1]};
        y[newest][v] = {trial_gradient[v][0] - gradient[v][0], trial_gradient[v][1] - gradient[v][1]};
      }
      const double curvature = dot(s[newest], y[newest]);
      if (curvature > 0) {
        rho[newest] = 1.0 / curvature;
      } else {  // E is not convex along the step: keep the history as it was
        newest = (newest + memory - 1) % memory;
        --stored;
      }
      const bool stop = stops(current, next, negligible);
      local_uv_.swap(trial);
      gradient.swap(trial_gradient);
      current = next;
      if (stop) {
        report.converged = true;
        break;
      }
    }
    report.final_energy = current;
  }

  const OpenedMesh& opened_;
  std::span<const Vec3> positions_;
  const std::vector<std::uint32_t>& faces_;
  const FlatteningOptions& options_;
  bool keep_orientation_ = false;  // refuse any step that turns a triangle over or crushes it (keeps_shapes)
  // Opened vertex -> local id, unnumbered off the piece. An array over all opened vertices: with a hash
  // map here (and for the depths of deepest_face) the 921.6k hemisphere's set-up took 441 ms, now 126.
  static constexpr std::uint32_t unnumbered = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> local_;
  std::vector<std::uint32_t> global_;                       // local id -> opened vertex
  std::vector<Vec2> local_uv_;
  std::vector<std::array<std::uint32_t, 3>> local_faces_;  // the piece's faces in local ids
  std::vector<double> rest_area_;                          // per local face, its 3D area
  Springs springs_;                          // of the system being relaxed
  std::size_t system_size_ = 0;              // the first this many vertices, which springs_ join
  std::optional<PlanarSolver> spring_system_;  // their global step's factorised matrix, once needed
  // The unfolding's factorised cotangent Laplacian (unknown v - 1 for vertex v), kept for a large
  // piece (is_large()): relax_preconditioned()'s preconditioner.
  std::optional<PlanarSolver> unfold_system_;
  // The placement's order of the piece's faces, each with its halfedge of the edge it is placed across
  // (none for the seed face).
  struct Placement {
    std::uint32_t face;
    OpenMesh::HalfedgeHandle across;
  };
  std::vector<Placement> placement_;
  std::vector<bool> in_placed_;              // per opened face
  std::vector<std::uint32_t> placed_order_;  // faces of the piece in the order they were placed
};

}  // namespace

namespace {

std::vector<std::vector<std::uint32_t>> faces_by_piece(const OpenedMesh& opened) {
  std::vector<std::vector<std::uint32_t>> faces(opened.pieces.size());
  for (std::uint32_t f = 0; f < opened.faces.size(); ++f) faces[opened.piece[f]].push_back(f);
  return faces;
}

}  // namespace

Flattening flatten_pieces(const OpenedMesh& opened, std::span<const Vec3> positions, const FlatteningOptions& options,
                          std::span<const Vec2> start, std::span<const std::optional<PieceFlattening>> settled,
                          int further_iterations) {
  Flattening result;
  result.uv.assign(opened.source_vertex.size(), {0.0, 0.0});
  const auto pieces = faces_by_piece(opened);
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    if (p < settled.size() && settled[p]) {
      for (std::uint32_t f : pieces[p]) {
        for (std::uint32_t v : opened.faces[f]) result.uv[v] = start[v];
      }
      result.pieces.push_back(*settled[p]);
      continue;
    }
    PieceSolver solver(opened, positions, pieces[p], options);
    PieceFlattening report = start.empty() ? solver.flatten(result.uv) : solver.flatten_from(start, result.uv);
    if (further_iterations > 0 && !report.converged) solver.relax_on(report, further_iterations, result.uv);
    result.pieces.push_back(report);
  }
  return result;
}

void relax_further(const OpenedMesh& opened, std::span<const Vec3> positions, Flattening& flattening,
                   const FlatteningOptions& options, bool pieces_with_flips) {
  const auto pieces = faces_by_piece(opened);
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    PieceFlattening& piece = flattening.pieces[p];
    if (piece.converged) continue;
    const auto further = PieceSolver(opened, positions, pieces[p], options).relax_further(flattening.uv, pieces_with_flips);
    if (!further) continue;
    if (piece.iterations == 0) piece.initial_energy = further->initial_energy;  // a fresh report: its layout's energy
    piece.final_energy = further->final_energy;
    piece.iterations += further->iterations;
    piece.converged = further->converged;
  }
}

void remove_flips(const OpenedMesh& opened, std::span<const Vec3> positions, Flattening& flattening,
                  const FlatteningOptions& options) {
  const auto pieces = faces_by_piece(opened);
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    if (auto report = PieceSolver(opened, positions, pieces[p], options).remove_flips(flattening.uv)) flattening.pieces[p] = *report;
  }
}

}  // namespace flatcut
