#include "core/cut/seam_smoothness.h"

namespace flatcut {

namespace {

double polyline_length(std::span<const Vec3> points) {
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) length += distance(points[i], points[i + 1]);
  return length;
}

std::vector<Vec3> seam_points(const MeshGraph& graph, const Seam& seam) {
  std::vector<Vec3> points;
  points.reserve(seam.vertices.size());
  for (std::uint32_t v : seam.vertices) points.push_back(graph.positions[v]);
  return points;
}

}  // namespace

double polyline_smoothness(std::span<const Vec3> points, int rounds) {
  const double length = polyline_length(points);
  if (points.size() < 3 || !(length > 0.0)) return 1.0;
  // Each round moves every interior point from the previous round's positions (a Jacobi sweep), so
  // the figure does not depend on the direction the seam is listed in.
  std::vector<Vec3> smoothed(points.begin(), points.end()), previous;
  for (int round = 0; round < rounds; ++round) {
    previous = smoothed;
    for (std::size_t i = 1; i + 1 < smoothed.size(); ++i) {
      for (std::size_t k = 0; k < 3; ++k) {
        smoothed[i][k] = 0.5 * previous[i][k] + 0.25 * (previous[i - 1][k] + previous[i + 1][k]);
      }
    }
  }
  const double after = polyline_length(smoothed);
  return after > 0.0 ? length / after : 1.0;
}

std::vector<double> seam_smoothness(const MeshGraph& graph, const CutGraph& cut) {
  std::vector<double> smoothness;
  smoothness.reserve(cut.seams.size());
  for (const Seam& seam : cut.seams) smoothness.push_back(polyline_smoothness(seam_points(graph, seam)));
  return smoothness;
}

double mean_smoothness(const MeshGraph& graph, const CutGraph& cut, std::span<const double> smoothness) {
  double weighted = 0.0, total = 0.0;
  for (std::size_t k = 0; k < cut.seams.size() && k < smoothness.size(); ++k) {
    const double length = polyline_length(seam_points(graph, cut.seams[k]));
    weighted += smoothness[k] * length;
    total += length;
  }
  return total > 0.0 ? weighted / total : 1.0;
}

}  // namespace flatcut
