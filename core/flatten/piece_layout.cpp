#include "core/flatten/piece_layout.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include "core/flatten/scaffold.h"

namespace flatcut::flattening {

Vec2 apex_left_of(const Vec2& a, const Vec2& b, double from_a, double from_b) {
  const double d = std::max(distance(a, b), 1e-300);
  const double along = (from_a * from_a - from_b * from_b + d * d) / (2 * d);
  const double across = std::sqrt(std::max(0.0, from_a * from_a - along * along));
  const Vec2 unit{(b[0] - a[0]) / d, (b[1] - a[1]) / d};
  return {a[0] + along * unit[0] - across * unit[1], a[1] + along * unit[1] + across * unit[0]};
}

void add_edge(Entries& entries, std::uint32_t i, std::uint32_t j, double w) {
  if (i != held) entries.push_back({i, i, w});
  if (j != held) entries.push_back({j, j, w});
  if (i != held && j != held) {
    entries.push_back({i, j, -w});
    entries.push_back({j, i, -w});
  }
}

PieceLayout::PieceLayout(const OpenedMesh& opened, std::span<const Vec3> positions,
                         const std::vector<std::uint32_t>& faces)
    : opened_(opened), positions_(positions), piece_faces_(faces) {
  in_placed_.assign(opened_.faces.size(), false);
  local_.assign(opened_.source_vertex.size(), unnumbered);
  order_placement();
  number_vertices();
}

void PieceLayout::mark_placed(std::uint32_t face) {
  in_placed_[face] = true;
  placed_order_.push_back(face);
}

void PieceLayout::take_layout(std::span<const Vec2> layout) {
  for (std::size_t i = 0; i < global_.size(); ++i) uv[i] = layout[global_[i]];
  for (std::uint32_t f : piece_faces_) mark_placed(f);
}

void PieceLayout::put_layout(std::vector<Vec2>& layout) const {
  for (std::size_t i = 0; i < global_.size(); ++i) layout[global_[i]] = uv[i];
}

void PieceLayout::number_vertices() {
  for (const Placement& step : placement_) {
    for (std::uint32_t v : opened_.faces[step.face]) {
      if (local_[v] == unnumbered) local_[v] = static_cast<std::uint32_t>(global_.size()), global_.push_back(v);
    }
  }
  uv.assign(global_.size(), {0.0, 0.0});
  for (std::uint32_t f : piece_faces_) {
    const auto& c = opened_.faces[f];
    faces_.push_back({local(c[0]), local(c[1]), local(c[2])});
    rest_area_.push_back(0.5 * doubled_area(position(c[0]), position(c[1]), position(c[2])));
  }
}

std::vector<std::array<Vec2, 3>> PieceLayout::rest_triangles() const {
  std::vector<std::array<Vec2, 3>> rest(faces_.size());
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    const auto& c = faces_[f];
    const Vec3 &p0 = local_position(c[0]), &p1 = local_position(c[1]), &p2 = local_position(c[2]);
    const double l01 = distance(p0, p1);
    rest[f] = {Vec2{0, 0}, Vec2{l01, 0}, apex_left_of({0, 0}, {l01, 0}, distance(p0, p2), distance(p1, p2))};
  }
  return rest;
}

bool PieceLayout::any_flipped(const std::vector<Vec2>& layout) const {
  return std::any_of(faces_.begin(), faces_.end(), [&](const auto& face) { return signed_area(layout, face) <= 0.0; });
}

bool PieceLayout::keeps_shapes(const std::vector<Vec2>& trial) const {
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    const double area = signed_area(trial, faces_[f]);
    if (area <= 0.0 || area < std::min(signed_area(uv, faces_[f]), min_area_ratio * rest_area_[f])) return false;
  }
  return simple_outline_.empty() || outline_is_simple(trial, simple_outline_);
}

void PieceLayout::keep_outline_simple() { simple_outline_ = local_boundary_loop(); }

std::vector<std::uint32_t> PieceLayout::local_boundary_loop() const {
  std::vector<std::uint32_t> loop = boundary_loop();
  for (std::uint32_t& v : loop) v = local_[v];
  return loop;
}

bool PieceLayout::step_keeping_shapes(std::vector<Vec2>& trial) const {
  const std::vector<Vec2> target = trial;
  double fraction = 1.0;
  while (!keeps_shapes(trial)) {
    fraction /= 2;
    if (fraction < 1e-6) return false;
    for (std::size_t v = 0; v < trial.size(); ++v) {
      trial[v] = {uv[v][0] + fraction * (target[v][0] - uv[v][0]), uv[v][1] + fraction * (target[v][1] - uv[v][1])};
    }
  }
  return true;
}

// The face farthest (in face steps) from the piece's boundary, so that the placement front grows
// evenly outwards and closes last where the piece is open.
std::uint32_t PieceLayout::deepest_face() const {
  const TriMesh& mesh = opened_.topology;
  constexpr std::uint32_t unreached = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> depth(opened_.faces.size(), unreached);
  std::queue<std::uint32_t> queue;
  for (std::uint32_t f : piece_faces_) {
    for (auto h : mesh.fh_range(mesh.face_handle(static_cast<int>(f)))) {
      if (mesh.is_boundary(mesh.opposite_halfedge_handle(h)) && depth[f] == unreached) depth[f] = 0, queue.push(f);
    }
  }
  std::uint32_t deepest = piece_faces_[0];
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

void PieceLayout::order_placement() {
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

std::vector<std::uint32_t> PieceLayout::boundary_loop() const {
  const TriMesh& mesh = opened_.topology;
  OpenMesh::SmartHalfedgeHandle start;
  for (std::uint32_t f : piece_faces_) {
    for (auto h : mesh.fh_range(mesh.face_handle(static_cast<int>(f)))) {
      if (h.opp().is_boundary()) start = h.opp();
    }
  }
  std::vector<std::uint32_t> loop;
  if (!start.is_valid()) return loop;
  for (auto h = start; loop.empty() || h != start; h = h.next()) loop.push_back(static_cast<std::uint32_t>(h.from().idx()));
  return loop;
}

}  // namespace flatcut::flattening
