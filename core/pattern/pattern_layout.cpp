#include "core/pattern/pattern_layout.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numbers>

namespace flatcut {
namespace {

// The image in the face's layout of `direction`'s part in the face's plane: with e1, e2 the face's 3D
// edges from corner 0 and f1, f2 their 2D images, the in-plane part is a e1 + b e2 (least squares) and
// its image a f1 + b f2. Also the length of that in-plane part.
std::pair<Vec2, double> image_in_face(const std::array<Vec3, 3>& p, const std::array<Vec2, 3>& q, const Vec3& direction) {
  const Vec3 e1 = minus(p[1], p[0]), e2 = minus(p[2], p[0]);
  const double g11 = dot(e1, e1), g12 = dot(e1, e2), g22 = dot(e2, e2);
  const double det = g11 * g22 - g12 * g12;
  if (!(det > 0.0)) return {{0.0, 0.0}, 0.0};
  const double r1 = dot(e1, direction), r2 = dot(e2, direction);
  const double a = (g22 * r1 - g12 * r2) / det, b = (g11 * r2 - g12 * r1) / det;
  const Vec3 in_plane{a * e1[0] + b * e2[0], a * e1[1] + b * e2[1], a * e1[2] + b * e2[2]};
  const Vec2 f1{q[1][0] - q[0][0], q[1][1] - q[0][1]}, f2{q[2][0] - q[0][0], q[2][1] - q[0][1]};
  return {{a * f1[0] + b * f2[0], a * f1[1] + b * f2[1]}, norm(in_plane)};
}

}  // namespace

std::vector<std::optional<GrainDirection>> piece_grain_directions(const OpenedMesh& opened, std::span<const GrainDirection> grain) {
  std::vector<std::optional<GrainDirection>> directions(opened.pieces.size());
  for (const GrainDirection& given : grain) {
    if (given.face && !directions[opened.piece[*given.face]]) directions[opened.piece[*given.face]] = given;
  }
  const auto everywhere = std::find_if(grain.begin(), grain.end(), [](const GrainDirection& g) { return !g.face; });
  if (everywhere != grain.end()) {
    for (auto& direction : directions) {
      if (!direction) direction = *everywhere;
    }
  }
  return directions;
}

std::vector<PieceGrain> lay_out_pieces(const OpenedMesh& opened, std::span<const Vec3> positions, std::vector<Vec2>& uv,
                                       const LayoutOptions& options) {
  const std::size_t piece_count = opened.pieces.size();
  std::vector<std::vector<std::uint32_t>> vertices_of(piece_count), faces_of(piece_count);
  {
    std::vector<bool> seen(uv.size(), false);
    for (std::size_t f = 0; f < opened.faces.size(); ++f) {
      faces_of[opened.piece[f]].push_back(static_cast<std::uint32_t>(f));
      for (std::uint32_t v : opened.faces[f]) {
        if (!seen[v]) vertices_of[opened.piece[f]].push_back(v);
        seen[v] = true;
      }
    }
  }
  std::vector<PieceGrain> grains(piece_count);
  const std::vector<std::optional<GrainDirection>> directions = piece_grain_directions(opened, options.grain);
  for (std::size_t p = 0; p < piece_count; ++p) {
    if (directions[p]) grains[p] = {true, directions[p]->face, directions[p]->direction, 0.0, false};
  }
  std::vector<std::array<double, 4>> boxes(piece_count);  // min x, min y, max x, max y after turning
  double largest = 0.0;
  for (std::size_t p = 0; p < piece_count; ++p) {
    const auto& vertices = vertices_of[p];
    double cx = 0, cy = 0;
    for (std::uint32_t v : vertices) cx += uv[v][0], cy += uv[v][1];
    cx /= static_cast<double>(vertices.size());
    cy /= static_cast<double>(vertices.size());
    double sxx = 0, sxy = 0, syy = 0;
    for (std::uint32_t v : vertices) {
      const double x = uv[v][0] - cx, y = uv[v][1] - cy;
      sxx += x * x, sxy += x * y, syy += y * y;
    }
    double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);  // of the principal axis
    PieceGrain& grain = grains[p];
    if (grain.given) {
      const double length = norm(grain.direction);
      const Vec3 unit{grain.direction[0] / length, grain.direction[1] / length, grain.direction[2] / length};
      std::vector<std::pair<Vec2, double>> images;  // per face: the image, and its weight
      Vec2 sum{0.0, 0.0};
      double area = 0.0;
      for (std::uint32_t f : faces_of[p]) {
        const auto& c = opened.faces[f];
        const std::array<Vec3, 3> p3{positions[c[0]], positions[c[1]], positions[c[2]]};
        const auto [image, in_plane] = image_in_face(p3, {uv[c[0]], uv[c[1]], uv[c[2]]}, unit);
        const double face_area = 0.5 * doubled_area(p3[0], p3[1], p3[2]);
        sum = {sum[0] + face_area * image[0], sum[1] + face_area * image[1]};
        area += face_area;
        images.emplace_back(image, face_area * in_plane);
      }
      // Each image is about as long as the direction's part in its face's plane (at most 1).
      if (std::hypot(sum[0], sum[1]) > 1e-9 * area) {
        angle = std::atan2(sum[1], sum[0]);
        double spread = 0.0, weight = 0.0;
        for (const auto& [image, w] : images) {
          if (image[0] == 0.0 && image[1] == 0.0) continue;
          const double off = std::atan2(sum[0] * image[1] - sum[1] * image[0], sum[0] * image[0] + sum[1] * image[1]);
          spread += w * off * off;
          weight += w;
        }
        grain.spread_degrees = weight > 0.0 ? std::sqrt(spread / weight) * 180.0 / std::numbers::pi : 0.0;
      } else {
        grain.given = false;
        grain.normal_to_piece = true;
      }
    }
    // The grain (angle) turned onto +y.
    const double c = std::cos(std::numbers::pi / 2 - angle), s = std::sin(std::numbers::pi / 2 - angle);
    std::array<double, 4> box{DBL_MAX, DBL_MAX, -DBL_MAX, -DBL_MAX};
    for (std::uint32_t v : vertices) {
      const double x = uv[v][0] - cx, y = uv[v][1] - cy;
      uv[v] = {c * x - s * y, s * x + c * y};
      box = {std::min(box[0], uv[v][0]), std::min(box[1], uv[v][1]), std::max(box[2], uv[v][0]), std::max(box[3], uv[v][1])};
    }
    boxes[p] = box;
    largest = std::max({largest, box[2] - box[0], box[3] - box[1]});
  }
  double x = 0.0;
  for (std::size_t p = 0; p < piece_count; ++p) {
    for (std::uint32_t v : vertices_of[p]) uv[v] = {uv[v][0] - boxes[p][0] + x, uv[v][1] - boxes[p][1]};
    x += boxes[p][2] - boxes[p][0] + std::max(options.gap_ratio * largest, options.min_gap);
  }
  return grains;
}

}  // namespace flatcut
