// The printed pattern, read back by poppler: pdfinfo counts the pages and gives their size,
// pdftoppm renders the cover at 300 dpi, where the test square must measure its 100 mm to 0.5 mm.
#include "core/export/pattern_print.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "analytic_meshes.h"
#include "core/pipeline/flatten_pipeline.h"

namespace flatcut {
namespace {

std::string output_of(const std::string& command) {
  std::string text;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return text;
  char buffer[4096];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) text.append(buffer, n);
  pclose(pipe);
  return text;
}

// A grey-level image as pdftoppm -gray writes it (binary PGM).
struct GreyImage {
  int width = 0, height = 0;
  std::string pixels;
  unsigned char at(int x, int y) const { return static_cast<unsigned char>(pixels[static_cast<std::size_t>(y) * width + x]); }
};

GreyImage read_pgm(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int maximum = 0;
  GreyImage image;
  in >> magic >> image.width >> image.height >> maximum;
  in.get();
  image.pixels.resize(static_cast<std::size_t>(image.width) * image.height);
  in.read(image.pixels.data(), static_cast<std::streamsize>(image.pixels.size()));
  return magic == "P5" && in ? image : GreyImage{};
}

class PatternPrint : public ::testing::Test {
 protected:
  void SetUp() override {
    directory = std::filesystem::temp_directory_path() /
                ("flatcut_pattern_print_" + std::to_string(getpid()) + "_" +
                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(directory);
  }
  void TearDown() override { std::filesystem::remove_all(directory); }

  // A flat 500 x 300 mm rectangle: it flattens to itself, one piece, no seam.
  static FlattenJobResult rectangle() {
    const testing::Soup plate = testing::grid_surface(20, [](int i, int j) { return Vec3{25.0 * i, 15.0 * j, 0.0}; }, true);
    return run_flatten_job(plate.polygon_soup());
  }

  std::filesystem::path print(const PatternDrawing& drawing, const PrintOptions& options) const {
    const auto pdf = directory / "pattern.pdf";
    std::ofstream out(pdf, std::ios::binary);
    write_pattern_pdf(out, drawing, options);
    return pdf;
  }

  static int pages_of(const std::filesystem::path& pdf) {
    std::istringstream info(output_of("pdfinfo " + pdf.string()));
    for (std::string line; std::getline(info, line);) {
      if (line.rfind("Pages:", 0) == 0) return std::stoi(line.substr(6));
    }
    return -1;
  }

  std::filesystem::path directory;
};

// With a 10 mm allowance the rectangle's cut line is 320 x 520 mm (its long side, the principal axis,
// is its grain, along y). A4 portrait prints 190 x 277 mm inside its 10 mm margins and tiles step 15 mm
// less (the shared strip): 2 columns (175 + 175 + 15 >= 320) by 2 rows (262 + 262 + 15 >= 520);
// landscape would take 2 x 3. The cover makes 5 pages.
TEST_F(PatternPrint, TheRectangleTakesThePagesItsSizeImplies) {
  const FlattenJobResult result = rectangle();
  ASSERT_EQ(result.cut.opened.pieces.size(), 1u);
  const PatternView view{result.cut.graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv,
                         result.metrics, "mm", 10.0, 100.0, "rectangle"};
  const PatternDrawing drawing(view);
  const PrintLayout layout = print_layout(drawing, {});
  EXPECT_NEAR(layout.pattern_width, 320.0, 1e-6);
  EXPECT_NEAR(layout.pattern_height, 520.0, 1e-6);
  EXPECT_EQ(layout.columns, 2);
  EXPECT_EQ(layout.rows, 2);
  const auto pdf = print(drawing, {});
  EXPECT_EQ(pages_of(pdf), 5);
  EXPECT_NE(output_of("pdfinfo " + pdf.string()).find("595.276 x 841.89 pts (A4)"), std::string::npos);
  // At half size, 160 x 260 mm, on Letter: portrait prints 195.9 x 259.4 mm, so 1 column by 2 rows.
  const PrintLayout half = print_layout(drawing, {.paper = Paper::letter, .scale = 0.5});
  EXPECT_EQ(half.columns * half.rows, 2);
  EXPECT_EQ(pages_of(print(drawing, {.paper = Paper::letter, .scale = 0.5})), 3);
  // On a plotter, one page.
  EXPECT_EQ(pages_of(print(drawing, {.paper = Paper::plotter})), 1);
  // In cm the same numbers are ten times the length: 3,200 x 5,200 mm, 19 columns by 20 rows portrait
  // (landscape: 13 by 30).
  PatternView in_cm = view;
  in_cm.units = "cm";
  EXPECT_EQ(print_layout(PatternDrawing(in_cm), {}).pages(), 1 + 20 * 19);
}

// The cover's test square, rendered at 300 dpi: its outline's centre lines 100 mm apart to 0.5 mm.
TEST_F(PatternPrint, TheTestSquareMeasures100mmAt300Dpi) {
  const FlattenJobResult result = rectangle();
  const PatternView view{result.cut.graph, result.cut.cut, result.cut.opened, result.positions, result.flattening.uv,
                         result.metrics, "mm", 10.0, 100.0, "rectangle"};
  const auto pdf = print(PatternDrawing(view), {});
  ASSERT_EQ(std::system(("pdftoppm -r 300 -gray -f 1 -l 1 " + pdf.string() + " " + (directory / "cover").string()).c_str()), 0);
  const GreyImage cover = read_pgm(directory / "cover-1.pgm");
  ASSERT_GT(cover.width, 0);
  const double pixels_per_mm = 300.0 / 25.4;
  // Along the row through the square's middle (its top 46 mm down) and down a column through it 10 mm
  // in from its side, clear of its text:
  // the centres of the two dark runs, the square's two sides.
  const auto sides_apart = [&](bool across) {
    std::vector<double> runs;
    const int fixed = static_cast<int>((across ? 96.0 : 20.0) * pixels_per_mm);
    // From 5 mm before the square to 5 mm past it (its left side at 10 mm, its top at 46 mm).
    const double first = across ? 5.0 : 41.0;
    for (int i = static_cast<int>(first * pixels_per_mm), start = -1; i < static_cast<int>((first + 110.0) * pixels_per_mm); ++i) {
      const bool dark = (across ? cover.at(i, fixed) : cover.at(fixed, i)) < 128;
      if (dark && start < 0) start = i;
      if (!dark && start >= 0) runs.push_back((start + i - 1) / 2.0), start = -1;
    }
    return runs.size() >= 2 ? (runs[1] - runs[0]) / pixels_per_mm : 0.0;
  };
  EXPECT_NEAR(sides_apart(true), 100.0, 0.5);
  EXPECT_NEAR(sides_apart(false), 100.0, 0.5);
}

}  // namespace
}  // namespace flatcut
