// The few vector operations the geometry code needs, on the plain array types it stores.
#pragma once

#include <array>
#include <cmath>

#include "core/mesh/polygon_soup.h"

namespace flatcut {

using Vec2 = std::array<double, 2>;

inline Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
// Plain square roots, not std::hypot (several times slower, and it dominated flattening): intake
// refuses coordinates beyond float range, so the squares cannot overflow a double.
inline double norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
inline double distance(const Vec3& a, const Vec3& b) { return norm(minus(a, b)); }
inline double squared_distance(const Vec3& a, const Vec3& b) {
  const Vec3 d = minus(a, b);
  return dot(d, d);
}
inline double distance(const Vec2& a, const Vec2& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1];
  return std::sqrt(dx * dx + dy * dy);
}
// Twice the area of triangle (a, b, c).
inline double doubled_area(const Vec3& a, const Vec3& b, const Vec3& c) { return norm(cross(minus(b, a), minus(c, a))); }
// Twice the signed area of plane triangle (a, b, c): positive when it runs counter-clockwise, that is,
// when c lies left of a -> b.
inline double doubled_signed_area(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

}  // namespace flatcut
