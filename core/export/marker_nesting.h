// The marker: the pieces (their cut lines) nested on a strip of fabric of a given width, as a cutting
// room lays them, with libnest2d (Cura's nesting library, Debian libnest2d-dev; no-fit-polygon
// placement, first fit, largest piece first). libnest2d packs into a bin of fixed size, so the strip's
// length is searched for: from the least it could be (the pieces' hull area over the width, or the
// tallest piece) up by 8 % steps until every piece fits one bin, inside it and apart from the others
// (checked with Clipper: libnest2d's placement does not always hold to either); the marker is as long
// as the pile.
// Pieces are nested by their convex hulls: libnest2d 5.0's no-fit polygons hold for convex shapes only
// (its own stated limit), and concave pieces nested as they are came out overlapping. So no two
// pieces overlap, and a piece's concave bays are not filled with others.
// This header is C++17: libnest2d 5.0 does not compile as C++20, so its one translation unit is built
// apart (core/CMakeLists.txt).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace flatcut {

struct NestOptions {
  double width = 0.0;  // of the strip, in the outlines' units
  double gap = 0.0;    // between pieces, at least (libnest2d needs some: 0 is taken as a millionth of the width)
  // Turns allowed, in degrees counter-clockwise; 0 and 180 keep each piece's grain along the strip.
  std::vector<double> rotations{0.0, 180.0};
};

struct NestedPiece {
  double rotation = 0.0;           // degrees counter-clockwise, about the pattern's origin
  std::array<double, 2> offset{};  // then moved by this
};

struct Marker {
  bool nested = false;  // every piece placed on the strip
  std::string why;      // when not: a piece wider than the strip at every allowed turn, or the search ran out
  double width = 0.0, length = 0.0;
  double utilisation = 0.0;  // the pieces' own area over width x length
  std::vector<NestedPiece> pieces;  // per outline
};

// The area a closed polygon (either orientation, not crossing itself) encloses.
double polygon_area(const std::vector<std::array<double, 2>>& loop);

// outlines: per piece its outer cut line (a closed polygon, either orientation).
Marker nest_on_strip(const std::vector<std::vector<std::array<double, 2>>>& outlines, const NestOptions& options);

}  // namespace flatcut
