// Palette PNGs as image editors write them: 4 bits per pixel for up to 16 colours (a 13-class
// map fits), written here with libpng directly so the reader meets a file it did not write.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <png.h>
#include <harc/base/error.hpp>

#include <cstdio>
#include <vector>

#include "harc/semantic_prior/semantic_map.hpp"
#include "test_dir.hpp"

using namespace harc::semantic_prior;
using harc::semantic_prior::test::error_of;
using harc::semantic_prior::test::TempDir;
using harc::semantic_prior::test::write_text;
using ::testing::HasSubstr;

namespace {

/// Writes a width × height palette PNG at `depth` bits with the given indices (row-major).
void write_palette_png(const std::string& path, int width, int height, int depth,
                       const std::vector<std::uint8_t>& indices) {
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, width, height, depth, PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  std::vector<png_color> palette(16);
  for (int i = 0; i < 16; ++i)
    palette[static_cast<std::size_t>(i)] = {static_cast<png_byte>(i * 15), 0, 0};
  png_set_PLTE(png, info, palette.data(), 1 << depth < 16 ? 1 << depth : 16);
  png_write_info(png, info);
  png_set_packing(png);  // rows given one index per byte
  std::vector<std::uint8_t> row(static_cast<std::size_t>(width));
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c)
      row[static_cast<std::size_t>(c)] = indices[static_cast<std::size_t>(r * width + c)];
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

const char* kYaml =
    "image: p.png\nclasses: {0: pedestrian area, 1: vehicle road, 2: bicycle road, 3: grass, "
    "4: tree foliage, 5: building, 6: entrance, 7: obstacle, 8: parking, 9: sitting area, "
    "10: stairs, 11: shaded area, 12: intersection zone}\n";

}  // namespace

TEST(PalettePng, FourBitPaletteIndicesAreTheClasses) {
  TempDir dir;
  std::vector<std::uint8_t> idx;
  for (int i = 0; i < 5 * 3; ++i) idx.push_back(static_cast<std::uint8_t>(i % 13));
  write_palette_png(dir.file("p.png"), 5, 3, 4, idx);
  write_text(dir.file("p.yaml"), kYaml);
  const SemanticMap m = read_semantic_map(dir.file("p.yaml"));
  EXPECT_EQ(m.width, 5);
  EXPECT_EQ(m.height, 3);
  EXPECT_EQ(m.cells, idx);
}

TEST(PalettePng, AnIndexPastTheClassesIsNamedByPixel) {
  TempDir dir;
  std::vector<std::uint8_t> idx(4 * 2, 3);
  idx[1 * 4 + 2] = 15;  // x = 2, y = 1
  write_palette_png(dir.file("p.png"), 4, 2, 4, idx);
  write_text(dir.file("p.yaml"), kYaml);
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_semantic_map(dir.file("p.yaml")); }),
              HasSubstr("pixel (x=2, y=1) holds class 15"));
}
