#include "png_file.hpp"

#include <png.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

namespace acsmesh::cli {

namespace {

// libpng reports errors by longjmp, so the code between setjmp and the last libpng call lives
// in this function, whose locals are not modified after setjmp (no -Wclobbered hazard).
bool write_rows(png_structp png, png_infop info, FILE* file, png_bytep* rows, int width,
                int height) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

void write_png_file(const std::string& path, const RasterImage& image) {
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!file) throw std::runtime_error(path + ": cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": libpng could not start");
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y) {
    rows[y] =
        const_cast<png_bytep>(image.rgb.data() + 3 * static_cast<std::size_t>(y) * image.width);
  }
  const bool ok = write_rows(png, info, file.get(), rows.data(), image.width, image.height);
  png_destroy_write_struct(&png, &info);
  if (!ok || std::fflush(file.get()) != 0) throw std::runtime_error(path + ": PNG write failed");
}

}  // namespace acsmesh::cli
