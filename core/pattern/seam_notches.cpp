#include "core/pattern/seam_notches.h"

#include "core/pattern/pattern_metrics.h"

#include <algorithm>
#include <cmath>

namespace flatcut {
namespace {

struct SideSegment {
  Vec2 from, to;
  Vec2 outward;  // away from the face the segment bounds
  std::uint32_t piece;  // of that face
};

Vec2 outward_normal(const Vec2& from, const Vec2& to, const Vec2& inside) {
  const Vec2 along{to[0] - from[0], to[1] - from[1]};
  const double length = std::hypot(along[0], along[1]);
  if (!(length > 0.0)) return {0.0, 0.0};
  Vec2 normal{along[1] / length, -along[0] / length};
  if (normal[0] * (inside[0] - from[0]) + normal[1] * (inside[1] - from[1]) > 0.0) normal = {-normal[0], -normal[1]};
  return normal;
}

// Segments either way of a notch over which the side's course is taken.
constexpr std::size_t smoothing = 2;

SideNotches notches_along(const std::vector<SideSegment>& side, std::span<const double> shared) {
  SideNotches notches;
  if (side.empty()) return notches;
  std::vector<double> end_of(side.size());
  double length = 0.0;
  for (std::size_t i = 0; i < side.size(); ++i) {
    length += std::hypot(side[i].to[0] - side[i].from[0], side[i].to[1] - side[i].from[1]);
    end_of[i] = length;
  }
  auto place = [&](double at) {
    const auto i = static_cast<std::size_t>(std::lower_bound(end_of.begin(), end_of.end() - 1, at) - end_of.begin());
    const double start = i == 0 ? 0.0 : end_of[i - 1];
    const double span = end_of[i] - start;
    const double t = span > 0.0 ? std::clamp((at - start) / span, 0.0, 1.0) : 0.0;
    const SideSegment& s = side[i];
    notches.arc_lengths.push_back(at);
    notches.points.push_back({s.from[0] + t * (s.to[0] - s.from[0]), s.from[1] + t * (s.to[1] - s.from[1])});
    // Square to the side's course over a few segments either way, not to one step of a stair-stepped
    // side, and out of the piece as the segment's own face says.
    const SideSegment& before = side[i >= smoothing ? i - smoothing : 0];
    const SideSegment& after = side[std::min(i + smoothing, side.size() - 1)];
    Vec2 normal{after.to[1] - before.from[1], before.from[0] - after.to[0]};
    const double normal_length = std::hypot(normal[0], normal[1]);
    normal = normal_length > 0.0 ? Vec2{normal[0] / normal_length, normal[1] / normal_length} : s.outward;
    if (normal[0] * s.outward[0] + normal[1] * s.outward[1] < 0.0) normal = {-normal[0], -normal[1]};
    notches.outward.push_back(normal);
    notches.piece.push_back(s.piece);
  };
  for (double at : shared) place(at);
  place(length);
  return notches;
}

}  // namespace

std::vector<SeamNotches> seam_notches(const MeshGraph& graph, const CutGraph& cut, const OpenedMesh& opened,
                                      std::span<const Vec2> uv, double spacing) {
  std::vector<SeamNotches> notches;
  notches.reserve(cut.seams.size());
  for (const Seam& seam : cut.seams) {
    // Each side's segments in the seam's order, as metrics' seam sides measure them.
    std::vector<SideSegment> left, right;
    for_each_seam_face(graph, seam, [&](std::uint32_t f, std::size_t at_a, std::size_t at_b, bool on_left) {
      const Vec2& from = uv[opened.faces[f][at_a]];
      const Vec2& to = uv[opened.faces[f][at_b]];
      (on_left ? left : right).push_back({from, to, outward_normal(from, to, uv[opened.faces[f][3 - at_a - at_b]]), opened.piece[f]});
    });
    auto length_of = [](const std::vector<SideSegment>& side) {
      double length = 0.0;
      for (const SideSegment& s : side) length += std::hypot(s.to[0] - s.from[0], s.to[1] - s.from[1]);
      return length;
    };
    // The arc lengths both sides share: the start, then every spacing short of the shorter side's end.
    const double shorter = right.empty() ? length_of(left) : left.empty() ? length_of(right) : std::min(length_of(left), length_of(right));
    std::vector<double> shared{0.0};
    if (spacing > 0.0) {
      const double step = std::max(spacing, shorter / max_notches_per_side);
      for (double at = step; at < shorter; at += step) shared.push_back(at);
    }
    notches.push_back({notches_along(left, shared), notches_along(right, shared)});
  }
  return notches;
}

}  // namespace flatcut
