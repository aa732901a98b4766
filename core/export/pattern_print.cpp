#include "core/export/pattern_print.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include <cairo-pdf.h>
#include <cairo.h>

#include "core/export/pattern_files.h"

namespace flatcut {

const char* to_string(Paper paper) {
  switch (paper) {
    case Paper::a4: return "a4";
    case Paper::letter: return "letter";
    case Paper::a0: return "a0";
    case Paper::plotter: return "plotter";
  }
  return "unknown";
}

std::optional<Paper> parse_paper(std::string_view name) {
  for (Paper paper : {Paper::a4, Paper::letter, Paper::a0, Paper::plotter}) {
    if (name == to_string(paper)) return paper;
  }
  return std::nullopt;
}

namespace {

// Below the pattern on a plotter's page: the title lines and the test square.
constexpr double plotter_footer = 140.0;

}  // namespace

PrintLayout print_layout(const PatternDrawing& drawing, const PrintOptions& options) {
  PrintLayout layout;
  layout.millimetres_per_unit = millimetres_per_unit(drawing.view.units).value_or(1.0);  // unknown units as mm
  layout.test_square = drawing.view.units == "in" || options.paper == Paper::letter ? 101.6 : 100.0;
  const double to_paper = layout.millimetres_per_unit * options.scale;
  layout.pattern_width = (drawing.high[0] - drawing.low[0]) * to_paper;
  layout.pattern_height = (drawing.high[1] - drawing.low[1]) * to_paper;
  if (options.paper == Paper::plotter) {
    layout.one_page = true;
    layout.page_width = std::max(layout.pattern_width, layout.test_square + 100.0) + 2 * layout.margin;
    layout.page_height = layout.pattern_height + 2 * layout.margin + plotter_footer;
    return layout;
  }
  const double short_side = options.paper == Paper::a4 ? 210.0 : options.paper == Paper::letter ? 215.9 : 841.0;
  const double long_side = options.paper == Paper::a4 ? 297.0 : options.paper == Paper::letter ? 279.4 : 1189.0;
  const auto tiles = [&](double printable, double length) {
    const double step = printable - layout.overlap;
    return std::max(1, static_cast<int>(std::ceil((length - layout.overlap) / step - 1e-9)));
  };
  int best = 0;
  for (const auto& [width, height] : {std::pair{short_side, long_side}, std::pair{long_side, short_side}}) {
    const int columns = tiles(width - 2 * layout.margin, layout.pattern_width);
    const int rows = tiles(height - 2 * layout.margin, layout.pattern_height);
    if (best == 0 || rows * columns < best) {
      best = rows * columns;
      layout.page_width = width, layout.page_height = height, layout.rows = rows, layout.columns = columns;
    }
  }
  return layout;
}

namespace {

constexpr double points_per_mm = 72.0 / 25.4;

struct CairoDeleter {
  void operator()(cairo_surface_t* surface) const { cairo_surface_destroy(surface); }
  void operator()(cairo_t* context) const { cairo_destroy(context); }
};

cairo_status_t write_to_stream(void* closure, const unsigned char* data, unsigned int length) {
  auto& out = *static_cast<std::ostream*>(closure);
  out.write(reinterpret_cast<const char*>(data), length);
  return out ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

// Draws on one page, in mm from its top left corner.
class Page {
 public:
  explicit Page(cairo_t* context) : cr_(context) {
    cairo_save(cr_);
    cairo_scale(cr_, points_per_mm, points_per_mm);
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  }
  ~Page() {
    cairo_restore(cr_);
    cairo_show_page(cr_);
  }
  Page(const Page&) = delete;
  Page& operator=(const Page&) = delete;

  cairo_t* context() const { return cr_; }

  void text(double x, double y, double size, const std::string& line, bool centred = false) {
    cairo_set_source_rgb(cr_, 0, 0, 0);
    cairo_set_font_size(cr_, size);
    cairo_text_extents_t extents;
    cairo_text_extents(cr_, line.c_str(), &extents);
    cairo_move_to(cr_, centred ? x - extents.x_advance / 2 : x, y);
    cairo_show_text(cr_, line.c_str());
  }

  // A registration cross: two 10 mm strokes and a 3 mm circle.
  void cross(double x, double y) {
    cairo_set_source_rgb(cr_, 0, 0, 0);
    cairo_set_line_width(cr_, 0.2);
    cairo_move_to(cr_, x - 5, y);
    cairo_line_to(cr_, x + 5, y);
    cairo_move_to(cr_, x, y - 5);
    cairo_line_to(cr_, x, y + 5);
    cairo_stroke(cr_);
    cairo_arc(cr_, x, y, 1.5, 0, 2 * M_PI);
    cairo_stroke(cr_);
  }

  // The test square, its outline's centre line `side` long, its top left corner at (x, y).
  void test_square(double x, double y, double side) {
    cairo_set_source_rgb(cr_, 0, 0, 0);
    cairo_set_line_width(cr_, 0.3);
    cairo_rectangle(cr_, x, y, side, side);
    cairo_stroke(cr_);
    text(x + side / 2, y + 12, 5, side == 100.0 ? "100 mm" : "4 in", true);
    text(x + side / 2, y + 20, 3, "test square: measure it before cutting", true);
  }

 private:
  cairo_t* cr_;
};

// Draws the pattern with (left, top) of its box at the current origin, in mm at scale.
void draw_pattern(cairo_t* cr, const PatternDrawing& drawing, double to_paper) {
  const PatternView& pattern = drawing.view;
  const auto at = [&](const Vec2& q) {
    return std::pair{(q[0] - drawing.low[0]) * to_paper, (drawing.high[1] - q[1]) * to_paper};
  };
  const auto path = [&](const auto& corners, auto corner) {
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const auto [x, y] = at(corner(corners[i]));
      if (i == 0) cairo_move_to(cr, x, y); else cairo_line_to(cr, x, y);
    }
    cairo_close_path(cr);
  };
  const auto line = [&](const Vec2& a, const Vec2& b) {
    const auto [x0, y0] = at(a);
    const auto [x1, y1] = at(b);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
  };
  const bool allowance = drawing.has_allowance;
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 0.4);
  for (const auto& piece : drawing.cut_lines) {
    for (const auto& loop : piece) path(loop, [](const Vec2& q) { return q; });
  }
  cairo_stroke(cr);
  cairo_set_line_width(cr, 0.25);
  if (allowance) {
    const double dashes[] = {3.0, 1.5};
    cairo_set_dash(cr, dashes, 2, 0.0);
  }
  for (const auto& loop : drawing.loops) path(loop, [&](std::uint32_t v) { return pattern.uv[v]; });
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_source_rgb(cr, 0.85, 0, 0);
  for (const OutlineEdge& e : drawing.edges) {
    if (e.seam) line(pattern.uv[e.from], pattern.uv[e.to]);
  }
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 0.3);
  for (const auto& [from, to] : notch_marks(drawing)) line(from, to);
  // Grain lines, with an arrowhead at each end.
  for (const auto& [a, b] : drawing.grain_lines) {
    const auto [x0, y0] = at(a);
    const auto [x1, y1] = at(b);
    if (!(x1 - x0 > 6.0)) continue;
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
    for (const auto& [tip, back] : {std::pair{x0, 3.0}, std::pair{x1, -3.0}}) {
      cairo_move_to(cr, tip + back, y0 - 1.2);
      cairo_line_to(cr, tip, y0);
      cairo_line_to(cr, tip + back, y0 + 1.2);
    }
  }
  cairo_stroke(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  for (const PieceLabel& label : drawing.labels) {
    const double height = label.height * to_paper;
    cairo_set_font_size(cr, height);
    const auto [x, y] = at(label.at);
    for (std::size_t i = 0; i < label.lines.size(); ++i) {
      cairo_text_extents_t extents;
      cairo_text_extents(cr, label.lines[i].c_str(), &extents);
      const double baseline = y - 0.6 * height * static_cast<double>(label.lines.size() - 1) + 1.2 * height * static_cast<double>(i) + 0.35 * height;
      cairo_move_to(cr, x - extents.x_advance / 2, baseline);
      cairo_show_text(cr, label.lines[i].c_str());
    }
  }
}

// Rows are lettered as spreadsheet columns are: A ... Z, AA, AB, ...
std::string row_name(int row) {
  std::string name;
  for (int r = row + 1; r > 0; r = (r - 1) / 26) name.insert(name.begin(), static_cast<char>('A' + (r - 1) % 26));
  return name;
}

std::string tile_name(int row, int column) { return row_name(row) + std::to_string(column + 1); }

std::string title_of(const PatternDrawing& drawing) {
  return "flatcut pattern" + (drawing.view.job.empty() ? std::string() : ": " + drawing.view.job);
}

std::string scale_line(const PatternDrawing& drawing, const PrintOptions& options) {
  const std::string& units = drawing.view.units;
  const bool known = millimetres_per_unit(units).has_value();
  return "scale " + pattern_number(options.scale) + " of true size, units " + units +
         (known ? std::string() : " (printed as mm)") + "; seam allowance " + pattern_number(drawing.view.seam_allowance) + " " + units +
         (drawing.view.hem_allowance ? ", hems " + pattern_number(*drawing.view.hem_allowance) + " " + units : std::string()) +
         (drawing.view.seam_allowances.empty() ? std::string() : ", some seams their own");
}

}  // namespace

void write_pattern_pdf(std::ostream& out, const PatternDrawing& drawing, const PrintOptions& options) {
  const PrintLayout layout = print_layout(drawing, options);
  const double to_paper = layout.millimetres_per_unit * options.scale;
  std::unique_ptr<cairo_surface_t, CairoDeleter> surface(cairo_pdf_surface_create_for_stream(
      write_to_stream, &out, layout.page_width * points_per_mm, layout.page_height * points_per_mm));
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_TITLE, title_of(drawing).c_str());
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "flatcut");
  std::unique_ptr<cairo_t, CairoDeleter> context(cairo_create(surface.get()));
  cairo_t* cr = context.get();
  const double m = layout.margin;
  if (layout.one_page) {
    Page page(cr);
    cairo_save(cr);
    cairo_translate(cr, m, m);
    draw_pattern(cr, drawing, to_paper);
    cairo_restore(cr);
    const double footer = m + layout.pattern_height + 10;
    page.text(m, footer + 5, 5, title_of(drawing));
    page.text(m, footer + 12, 3.5, scale_line(drawing, options));
    page.test_square(m, footer + 20, layout.test_square);
  } else {
    {
      Page cover(cr);
      cover.text(m, m + 8, 7, title_of(drawing));
      cover.text(m, m + 16, 3.5, scale_line(drawing, options));
      cover.text(m, m + 22, 3.5, std::to_string(layout.rows) + " rows x " + std::to_string(layout.columns) +
                                     " columns of " + to_string(options.paper) + " pages follow, A1 top left; tape each");
      cover.text(m, m + 27, 3.5, "page over its neighbours with their crosses laid over each other.");
      const double square_top = m + 36;
      cover.test_square(m, square_top, layout.test_square);
      // The map: the tiles and the pattern, shrunk to the space under the test square.
      const double map_top = square_top + layout.test_square + 12;
      const double step_x = layout.page_width - 2 * m - layout.overlap, step_y = layout.page_height - 2 * m - layout.overlap;
      const double whole_w = step_x * layout.columns + layout.overlap, whole_h = step_y * layout.rows + layout.overlap;
      const double shrink = std::min((layout.page_width - 2 * m) / whole_w, (layout.page_height - m - map_top) / whole_h);
      cairo_save(cr);
      cairo_translate(cr, m, map_top);
      cairo_scale(cr, shrink, shrink);
      cairo_save(cr);
      draw_pattern(cr, drawing, to_paper);
      cairo_restore(cr);
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.8);
      cairo_set_line_width(cr, 0.3 / shrink);
      for (int r = 0; r < layout.rows; ++r) {
        for (int c = 0; c < layout.columns; ++c) {
          cairo_rectangle(cr, c * step_x, r * step_y, step_x + layout.overlap, step_y + layout.overlap);
          cairo_stroke(cr);
          cover.text(c * step_x + 4 / shrink, r * step_y + 10 / shrink, 6 / shrink, tile_name(r, c));
        }
      }
      cairo_restore(cr);
    }
    const double printable_w = layout.page_width - 2 * m, printable_h = layout.page_height - 2 * m;
    const double step_x = printable_w - layout.overlap, step_y = printable_h - layout.overlap;
    for (int r = 0; r < layout.rows; ++r) {
      for (int c = 0; c < layout.columns; ++c) {
        Page tile(cr);
        cairo_save(cr);
        cairo_rectangle(cr, m, m, printable_w, printable_h);
        cairo_clip(cr);
        cairo_translate(cr, m - c * step_x, m - r * step_y);
        draw_pattern(cr, drawing, to_paper);
        cairo_restore(cr);
        // Crosses in the middle of the strips this tile shares: they fall on the neighbours' own.
        const double half = layout.overlap / 2;
        for (const double x : {m + half, m + printable_w - half}) {
          for (const double y : {m + half, m + printable_h - half}) tile.cross(x, y);
        }
        cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
        cairo_set_line_width(cr, 0.15);
        cairo_rectangle(cr, m, m, printable_w, printable_h);
        cairo_stroke(cr);
        tile.text(m, m - 3, 4, tile_name(r, c) + "  (row " + row_name(r) + ", column " + std::to_string(c + 1) + " of " + std::to_string(layout.rows) + " x " +
                                   std::to_string(layout.columns) + ")  " + title_of(drawing));
      }
    }
  }
  context.reset();
  cairo_surface_finish(surface.get());
}

}  // namespace flatcut
