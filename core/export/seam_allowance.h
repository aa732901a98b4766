// The cut line of a pattern piece: its sew line (the flattened outline) offset outward by the seam
// allowance, which is where a cutting room cuts. Corners are mitred; a point whose mitre would reach
// more than `miter_limit` allowances out is squared off instead, one allowance from the point across
// its bisector, as pattern makers square the points of an allowance. Holes in a piece shrink by the
// allowance. Edges may have widths of their own. The offsetting is Clipper's (Angus Johnson's Clipper 6, Debian's libpolyclipping).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "core/mesh/vector_math.h"

namespace flatcut {

struct SeamAllowance {
  double width = 0.0;        // in the pattern's units; 0: the cut line is the sew line
  double miter_limit = 2.0;  // a corner's mitre reaches at most this many widths from the sew line
};

// One piece's cut line from its sew loops (closed, the outer ones running one way and holes the other,
// as a piece's boundary runs; either way round as a whole). The loops of the result are closed, outer
// ones counter-clockwise and holes clockwise (y up). An outline that crosses itself is cut around the
// area it covers. covered: triangles (corners either way round) whose ground the piece covers besides
// (its flipped ones: where a fold lies over the piece, the outline winds round it as many times one
// way as the other, and the area it encloses leaves it out).
std::vector<std::vector<Vec2>> cut_line(std::span<const std::vector<Vec2>> sew_loops, const SeamAllowance& allowance,
                                        std::span<const std::array<Vec2, 3>> covered = {});

// The same with a width per edge: widths[l][i] for the edge from loop l's corner i to the next (a
// hem wider than the seams, one seam with an allowance of its own). Each edge is offset by its own
// width; where two meet at an outward corner, the cut line runs on to where their offset lines cross
// if that is within miter_limit of the larger width of the corner, and is bevelled across otherwise
// (a step where the width changes along a straight run). Equal widths give the cut line above.
std::vector<std::vector<Vec2>> cut_line(std::span<const std::vector<Vec2>> sew_loops, std::span<const std::vector<double>> widths,
                                        double miter_limit = SeamAllowance{}.miter_limit, std::span<const std::array<Vec2, 3>> covered = {});

}  // namespace flatcut
