#include "core/export/marker_nesting.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <libnest2d/libnest2d.hpp>

namespace flatcut {
namespace {

// libnest2d works on Clipper's integer coordinates: the strip's width is this many of them.
constexpr double grid_per_width = 1e7;
// The search for the strip's length: each try this much longer than the last, at most this many tries.
constexpr double length_step = 1.08;
constexpr int length_tries = 40;

// Whether the pieces libnest2d placed lie inside the strip and apart from each other: its no-fit
// polygon placement does not always keep them so (pieces over each other, or over the strip's edge),
// and a marker that fails this is not used.
bool placed_apart(const std::vector<libnest2d::Item>& placed, const libnest2d::Box& strip) {
  using namespace libnest2d;
  std::vector<Box> boxes;
  for (const Item& item : placed) {
    const Box box = shapelike::boundingBox(item.transformedShape());
    if (getX(box.minCorner()) < getX(strip.minCorner()) || getY(box.minCorner()) < getY(strip.minCorner()) ||
        getX(box.maxCorner()) > getX(strip.maxCorner()) || getY(box.maxCorner()) > getY(strip.maxCorner())) {
      return false;
    }
    boxes.push_back(box);
  }
  for (std::size_t a = 0; a < placed.size(); ++a) {
    for (std::size_t b = a + 1; b < placed.size(); ++b) {
      if (getX(boxes[a].maxCorner()) <= getX(boxes[b].minCorner()) || getX(boxes[b].maxCorner()) <= getX(boxes[a].minCorner()) ||
          getY(boxes[a].maxCorner()) <= getY(boxes[b].minCorner()) || getY(boxes[b].maxCorner()) <= getY(boxes[a].minCorner())) {
        continue;
      }
      ClipperLib::Clipper clipper;
      clipper.AddPath(placed[a].transformedShape().Contour, ClipperLib::ptSubject, true);
      clipper.AddPath(placed[b].transformedShape().Contour, ClipperLib::ptClip, true);
      ClipperLib::Paths common;
      clipper.Execute(ClipperLib::ctIntersection, common, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
      if (!common.empty()) return false;
    }
  }
  return true;
}

}  // namespace

double polygon_area(const std::vector<std::array<double, 2>>& loop) {
  double twice = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const auto& a = loop[i];
    const auto& b = loop[(i + 1) % loop.size()];
    twice += a[0] * b[1] - a[1] * b[0];
  }
  return std::abs(twice) / 2;
}

Marker nest_on_strip(const std::vector<std::vector<std::array<double, 2>>>& outlines, const NestOptions& options) {
  using namespace libnest2d;
  Marker marker;
  marker.width = options.width;
  if (outlines.empty() || !(options.width > 0.0)) {
    marker.why = "no piece, or no strip width";
    return marker;
  }
  const double to_grid = grid_per_width / options.width;
  std::vector<Item> items;
  std::vector<double> start_turns;  // per item, the turn its shape was given before nesting
  double area = 0.0, hull_area = 0.0, tallest = 0.0;
  for (const auto& loop : outlines) {
    PolygonImpl shape;
    for (const auto& q : loop) {
      shape.Contour.push_back({static_cast<ClipperLib::cInt>(std::llround(q[0] * to_grid)),
                               static_cast<ClipperLib::cInt>(std::llround(q[1] * to_grid))});
    }
    area += polygon_area(loop);
    const PolygonImpl hull = shapelike::convexHull(shape);  // clockwise, as libnest2d takes outer rims
    // The piece must fit across the strip at some allowed turn. It starts from its narrowest one:
    // libnest2d tries the turns for every piece but the first it places, which it takes as it comes.
    double narrowest = std::numeric_limits<double>::infinity(), its_height = 0.0, start_turn = 0.0;
    for (double degrees : options.rotations) {
      PolygonImpl turned = hull;
      shapelike::rotate(turned, Radians(degrees * Pi / 180.0));
      const auto box = shapelike::boundingBox(turned);
      const double width = static_cast<double>(getX(box.maxCorner()) - getX(box.minCorner())) / to_grid;
      if (width < narrowest) {
        narrowest = width, start_turn = degrees;
        its_height = static_cast<double>(getY(box.maxCorner()) - getY(box.minCorner())) / to_grid;
      }
    }
    if (narrowest + options.gap > options.width) {
      marker.why = "a piece is " + std::to_string(narrowest) + " wide at its narrowest allowed turn, over the strip's " +
                   std::to_string(options.width);
      return marker;
    }
    tallest = std::max(tallest, its_height);
    PolygonImpl started = hull;
    shapelike::rotate(started, Radians(start_turn * Pi / 180.0));
    start_turns.push_back(start_turn);
    items.emplace_back(started);
    hull_area += std::abs(items.back().area()) / (to_grid * to_grid);
  }
  NestConfig<NfpPlacer, FirstFitSelection> config;
  config.placer_config.rotations.clear();
  for (double degrees : options.rotations) config.placer_config.rotations.push_back(Radians(degrees * Pi / 180.0));
  // With no distance libnest2d places pieces over each other (its issue 49): at least a millionth.
  const auto gap = std::max<Coord>(static_cast<Coord>(std::llround(options.gap * to_grid)), 10);
  double length = std::max(hull_area / options.width, tallest + options.gap);
  for (int attempt = 0; attempt < length_tries; ++attempt, length *= length_step) {
    std::vector<Item> trial = items;
    const Box strip(static_cast<Coord>(grid_per_width), static_cast<Coord>(std::llround(length * to_grid)));
    if (nest(trial, strip, gap, config) != 1 || !placed_apart(trial, strip)) continue;
    // The pile's extent along the strip; the strip's left edge at x = 0, the pile's start at y = 0.
    Coord low = std::numeric_limits<Coord>::max(), high = std::numeric_limits<Coord>::min();
    for (const Item& placed : trial) {
      const auto box = shapelike::boundingBox(placed.transformedShape());
      low = std::min(low, getY(box.minCorner()));
      high = std::max(high, getY(box.maxCorner()));
    }
    const double left = static_cast<double>(getX(strip.minCorner()));
    marker.nested = true;
    marker.length = static_cast<double>(high - low) / to_grid;
    marker.utilisation = area / (marker.width * marker.length);
    for (std::size_t k = 0; k < trial.size(); ++k) {
      const Item& placed = trial[k];
      const auto moved = placed.translation();
      marker.pieces.push_back({std::fmod(start_turns[k] + static_cast<double>(placed.rotation().toDegrees()) + 360.0, 360.0),
                               {(static_cast<double>(getX(moved)) - left) / to_grid, static_cast<double>(getY(moved) - low) / to_grid}});
    }
    return marker;
  }
  marker.why = "no strip up to " + std::to_string(length / length_step) + " long took every piece";
  return marker;
}

}  // namespace flatcut
