#include "index_png.hpp"

#include <png.h>
#include <harc/base/error.hpp>
#include <harc/base/file.hpp>

#include <csetjmp>
#include <cstdio>
#include <cstring>

#include "harc/semantic_prior/grid.hpp"

namespace harc::semantic_prior::detail {
namespace {

constexpr std::size_t kMaxPngBytes = std::size_t{64} << 20;

/// What the libpng callbacks share; plain data only, because libpng reports errors by
/// longjmp and nothing with a destructor may live between setjmp and the jump.
struct PngContext {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
  std::size_t at = 0;
  char error[256] = {0};
};

void on_error(png_structp png, png_const_charp message) {
  auto* ctx = static_cast<PngContext*>(png_get_error_ptr(png));
  std::snprintf(ctx->error, sizeof(ctx->error), "%s", message);
  png_longjmp(png, 1);
}
void on_warning(png_structp /*png*/, png_const_charp /*message*/) {}

void on_read(png_structp png, png_bytep out, png_size_t n) {
  auto* ctx = static_cast<PngContext*>(png_get_io_ptr(png));
  if (ctx->size - ctx->at < n) png_error(png, "truncated file");
  std::memcpy(out, ctx->data + ctx->at, n);
  ctx->at += n;
}

/// Decodes into `rows` (height pointers into a buffer of width bytes each). Returns false
/// with ctx.error set on failure. No C++ object lives in this frame.
bool decode(PngContext& ctx, png_bytep* rows) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &ctx, on_error, on_warning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, &ctx, on_read);
  png_read_info(png, info);
  if (png_get_bit_depth(png, info) < 8) png_set_packing(png);  // one index per byte, unscaled
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != png_get_image_width(png, info)) {
    png_error(png, "unexpected row size");
  }
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

std::uint32_t be32(const std::string& d, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(d[at + i]);
  return v;
}

const char* colour_type_name(int type) {
  switch (type) {
    case 0: return "greyscale";
    case 2: return "RGB colour";
    case 3: return "palette";
    case 4: return "greyscale + alpha";
    case 6: return "RGBA colour";
    default: return "unknown";
  }
}

struct WriteContext {
  FILE* file = nullptr;
  char error[256] = {0};
};

bool encode(WriteContext& ctx, int width, int height, png_bytep* rows, const png_color* palette,
            int palette_size) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &ctx, on_error, on_warning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, ctx.file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               palette != nullptr ? PNG_COLOR_TYPE_PALETTE : PNG_COLOR_TYPE_GRAY,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (palette != nullptr) png_set_PLTE(png, info, palette, palette_size);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

IndexImage read_index_png(const std::string& path) {
  return decode_index_png(read_file(path, kMaxPngBytes), path);
}

IndexImage decode_index_png(const std::string& data, const std::string& path) {
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (data.size() < 8 || data.compare(0, 8, kSignature, 8) != 0) {
    throw FormatError(str(path, ": not a PNG image (a semantic map is an 8-bit PNG)"));
  }
  if (data.size() < 33 || data.compare(12, 4, "IHDR") != 0) {
    throw FormatError(str(path, ": PNG without an IHDR header"));
  }
  const std::uint32_t width = be32(data, 16);
  const std::uint32_t height = be32(data, 20);
  const int depth = static_cast<unsigned char>(data[24]);
  const int type = static_cast<unsigned char>(data[25]);
  if (width < 1 || height < 1 || width > static_cast<std::uint32_t>(kMaxGridSide) ||
      height > static_cast<std::uint32_t>(kMaxGridSide) ||
      static_cast<std::size_t>(width) * height > kMaxGridCells) {
    throw FormatError(str(path, ": image of ", width, "x", height, " pixels; a map has 1..",
                          kMaxGridSide, " a side and at most ", kMaxGridCells, " pixels"));
  }
  if (type != 0 && type != 3) {
    throw FormatError(str(path, ": wrong image type: ", colour_type_name(type), " PNG (", depth,
                          " bit); a semantic map is an 8-bit single-channel PNG of class "
                          "indices, or a palette PNG"));
  }
  if (depth > 8) {
    throw FormatError(str(path, ": wrong image type: ", depth, "-bit ", colour_type_name(type),
                          " PNG; a semantic map is 8-bit"));
  }
  IndexImage image;
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  image.palette = type == 3;
  image.pixels.resize(static_cast<std::size_t>(width) * height);
  std::vector<png_bytep> rows(height);
  for (std::uint32_t r = 0; r < height; ++r) rows[r] = image.pixels.data() + std::size_t{r} * width;
  PngContext ctx;
  ctx.data = reinterpret_cast<const unsigned char*>(data.data());
  ctx.size = data.size();
  if (!decode(ctx, rows.data())) {
    throw FormatError(
        str(path, ": cannot decode the PNG: ", ctx.error[0] != '\0' ? ctx.error : "libpng failed"));
  }
  return image;
}

void write_index_png(const std::string& path, const IndexImage& image, bool palette) {
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  std::vector<std::uint8_t> copy = image.pixels;  // libpng takes non-const rows
  for (int r = 0; r < image.height; ++r) {
    rows[static_cast<std::size_t>(r)] = copy.data() + static_cast<std::size_t>(r) * image.width;
  }
  std::vector<png_color> colours;
  if (palette) {
    for (const Colour& c : class_colours()) colours.push_back(png_color{c.r, c.g, c.b});
  }
  WriteContext ctx;
  ctx.file = std::fopen(path.c_str(), "wb");
  if (ctx.file == nullptr) throw IoError(str(path, ": cannot open for writing"));
  const bool ok = encode(ctx, image.width, image.height, rows.data(),
                         palette ? colours.data() : nullptr, static_cast<int>(colours.size()));
  const bool closed = std::fclose(ctx.file) == 0;
  if (!ok || !closed) {
    throw IoError(str(path, ": cannot write the PNG", ctx.error[0] != '\0' ? ": " : "", ctx.error));
  }
}

}  // namespace harc::semantic_prior::detail
