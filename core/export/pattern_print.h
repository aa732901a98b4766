// The pattern as a PDF to print at true scale, made with cairo. On sheet paper (A4, Letter, A0) the
// pattern is tiled: page 1 is a cover with the title, the print scale, a test square of 100 mm (4 in
// when the units are inches or the paper is Letter) and a map of the tiles; then one page per tile,
// row by row, each labelled with its row letter and column number (A1, A2, ..., B1, ...). Neighbouring
// tiles share an overlap strip with registration crosses in it, so that the pages are taped together
// by laying one page's crosses over the next one's. On a plotter the whole pattern is one page, the
// title and test square below it. The pattern is drawn as the SVG draws it: cut lines solid, sew lines
// dashed (solid without an allowance), seams red, the notch marks, the grain lines and the labels.
#pragma once

#include <optional>
#include <ostream>
#include <string_view>

#include "core/export/pattern_drawing.h"

namespace flatcut {

enum class Paper { a4, letter, a0, plotter };
const char* to_string(Paper paper);
std::optional<Paper> parse_paper(std::string_view name);

struct PrintOptions {
  Paper paper = Paper::a4;
  double scale = 1.0;  // printed length over true length (0.5: half size)
};

// Where the pattern's pages fall; lengths in mm on paper.
struct PrintLayout {
  double page_width = 0.0, page_height = 0.0;  // every page's size, portrait or landscape, whichever
                                               // takes fewer pages
  double margin = 10.0;   // a page's unprinted edge
  double overlap = 15.0;  // the strip neighbouring tiles share
  double pattern_width = 0.0, pattern_height = 0.0;  // the pattern's box at scale
  int rows = 1, columns = 1;  // of tiles
  bool one_page = false;      // a plotter's: the pattern, title and test square on one page
  double millimetres_per_unit = 1.0;  // of the pattern's units; mm for units it does not know
  double test_square = 100.0;         // its side
  int pages() const { return one_page ? 1 : 1 + rows * columns; }
};

PrintLayout print_layout(const PatternDrawing& drawing, const PrintOptions& options);

void write_pattern_pdf(std::ostream& out, const PatternDrawing& drawing, const PrintOptions& options);

}  // namespace flatcut
