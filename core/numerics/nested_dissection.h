// Nested dissection of a sparse symmetric matrix's graph by breadth-first level structures (George
// and Liu, "Computer Solution of Large Sparse Positive Definite Systems", 1981, ch. 8): a connected
// part is searched from a pseudo-peripheral vertex, and one of its levels, which every edge of the
// part crosses at most between neighbouring levels, separates the levels before it from those after
// it (the smallest level that leaves at least 30 % of the part on either side, else the median
// vertex's); both sides are dissected in turn and the separator is eliminated after them.
//
// On the flattening's systems (a mesh's vertex graph, with or without the springs across each edge's
// two triangles), with CAMD within its parts, its factors are a few per cent larger than METIS's and
// found in a fraction of METIS's time (docs/decisions.md, "nested dissection").
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace flatcut {

// A symmetric graph on vertices 0..n-1 given by the lower triangle of its matrix by columns: column
// j's rows in rows[column_start[j] .. column_start[j + 1]) (column_start holds n + 1 offsets), each
// edge once. Rows at or above the diagonal are ignored, so the whole matrix may be given as well.
struct SymmetricPattern {
  std::span<const int> column_start;
  std::span<const int> rows;
};

// The part of each vertex (n values from 0): eliminating the parts in increasing order, in any order
// within a part, is a nested-dissection order. Parts are connected pieces of at most `leaf_size`
// vertices, or separators; a separator's part comes after every part it separates. Meant to
// constrain a minimum-degree ordering within the parts (CAMD).
std::vector<int> nested_dissection_parts(const SymmetricPattern& pattern, int leaf_size = 200);

}  // namespace flatcut
