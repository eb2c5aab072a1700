#include "sim/render/image.hpp"

#include <png.h>

#include <cstring>
#include <stdexcept>

#include "core/error.hpp"
#include "core/fs.hpp"

namespace rlnav {

// libpng's simplified API: errors come back in png_image::message, no setjmp needed.

void write_png(const std::string& file, const Image& img) {
  RLNAV_CHECK(img.width > 0 && img.height > 0 && img.rgb.size() == static_cast<std::size_t>(img.width) * img.height * 3);
  png_image pi;
  std::memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  pi.width = static_cast<png_uint_32>(img.width);
  pi.height = static_cast<png_uint_32>(img.height);
  pi.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  if (!png_image_write_get_memory_size(pi, size, 0, img.rgb.data(), 0, nullptr))
    throw std::runtime_error(file + ": PNG encoding failed: " + pi.message);
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&pi, bytes.data(), &size, 0, img.rgb.data(), 0, nullptr))
    throw std::runtime_error(file + ": PNG encoding failed: " + pi.message);
  bytes.resize(size);
  write_file_atomic(file, bytes);
}

Image read_png(const std::string& file) {
  png_image pi;
  std::memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&pi, file.c_str())) throw InputError(file + ": cannot read as PNG: " + pi.message);
  pi.format = PNG_FORMAT_RGB;  // converts grey/alpha/palette images; alpha is composited on black
  Image img(static_cast<int>(pi.width), static_cast<int>(pi.height));
  if (!png_image_finish_read(&pi, nullptr, img.rgb.data(), 0, nullptr)) {
    const std::string msg = pi.message;
    png_image_free(&pi);
    throw InputError(file + ": cannot read as PNG: " + msg);
  }
  return img;
}

}  // namespace rlnav
