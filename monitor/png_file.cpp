#include "monitor/png_file.h"

#include <png.h>

#include <cstdio>
#include <memory>

#include "core/yaml_reader.h"

namespace tofguard::monitor {

namespace {

struct FileCloser {
  void operator()(FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<FILE, FileCloser>;

// libpng reports errors by longjmp: the functions that call setjmp hold no C++ objects of their
// own (only pointers to the caller's), so nothing is skipped or clobbered when it jumps.
bool Encode(FILE* f, int width, int height, png_bytep* rows, png_text* chunks, int n_chunks) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_text(png, info, chunks, n_chunks);
  png_set_compression_level(png, 9);
  png_set_rows(png, info, rows);
  png_write_png(png, info, PNG_TRANSFORM_BGR, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

// Calls `add` for every text chunk; false when `f` is no PNG.
bool DecodeText(FILE* f, void (*add)(void*, const char*, const char*), void* context) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, f);
  png_read_info(png, info);
  png_textp text = nullptr;
  const int n = png_get_text(png, info, &text, nullptr);
  for (int i = 0; i < n; ++i) add(context, text[i].key, text[i].text);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

void WritePng(const std::string& path, const cv::Mat& image, const PngText& text) {
  if (image.type() != CV_8UC3 || !image.isContinuous()) {
    throw ConfigError(path + ": only a continuous 8-bit BGR image is written");
  }
  std::vector<png_text> chunks(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    const auto& [key, value] = text[i];
    if (key.empty() || key.size() > 79) throw ConfigError(path + ": PNG keyword '" + key + "'");
    chunks[i].compression = PNG_TEXT_COMPRESSION_NONE;
    chunks[i].key = const_cast<char*>(key.c_str());
    chunks[i].text = const_cast<char*>(value.c_str());
  }
  std::vector<png_bytep> rows(static_cast<size_t>(image.rows));
  for (int r = 0; r < image.rows; ++r) rows[r] = const_cast<png_bytep>(image.ptr<uint8_t>(r));
  const File f(std::fopen(path.c_str(), "wb"));
  if (!f) throw ConfigError(path + ": cannot write the PNG");
  if (!Encode(f.get(), image.cols, image.rows, rows.data(), chunks.data(),
              static_cast<int>(chunks.size())) ||
      std::ferror(f.get())) {
    throw ConfigError(path + ": cannot write the PNG");
  }
}

PngText ReadPngText(const std::string& path) {
  const File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw ConfigError(path + ": cannot open");
  PngText out;
  const auto add = [](void* context, const char* key, const char* text) {
    static_cast<PngText*>(context)->emplace_back(key, text);
  };
  if (!DecodeText(f.get(), add, &out)) throw ConfigError(path + ": not a PNG");
  return out;
}

}  // namespace tofguard::monitor
