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

// libpng reports errors by longjmp; it is called only from code with no objects to unwind.
bool Encode(FILE* f, const cv::Mat& bgr, const PngText& text) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  std::vector<png_text> chunks(text.size());
  std::vector<png_bytep> rows(static_cast<size_t>(bgr.rows));
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(bgr.cols), static_cast<png_uint_32>(bgr.rows), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  for (size_t i = 0; i < text.size(); ++i) {
    chunks[i].compression = PNG_TEXT_COMPRESSION_NONE;
    chunks[i].key = const_cast<char*>(text[i].first.c_str());
    chunks[i].text = const_cast<char*>(text[i].second.c_str());
  }
  png_set_text(png, info, chunks.data(), static_cast<int>(chunks.size()));
  png_set_compression_level(png, 9);
  png_set_bgr(png);
  for (int r = 0; r < bgr.rows; ++r) rows[r] = const_cast<png_bytep>(bgr.ptr<uint8_t>(r));
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_BGR, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void WritePng(const std::string& path, const cv::Mat& image, const PngText& text) {
  if (image.type() != CV_8UC3 || !image.isContinuous()) {
    throw ConfigError(path + ": only a continuous 8-bit BGR image is written");
  }
  for (const auto& [key, value] : text) {
    if (key.empty() || key.size() > 79) throw ConfigError(path + ": PNG keyword '" + key + "'");
  }
  const File f(std::fopen(path.c_str(), "wb"));
  if (!f) throw ConfigError(path + ": cannot write the PNG");
  if (!Encode(f.get(), image, text) || std::ferror(f.get())) {
    throw ConfigError(path + ": cannot write the PNG");
  }
}

PngText ReadPngText(const std::string& path) {
  const File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw ConfigError(path + ": cannot open");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  PngText out;
  if (png == nullptr || info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw ConfigError(path + ": not a PNG");
  }
  png_init_io(png, f.get());
  png_read_info(png, info);
  png_textp text = nullptr;
  const int n = png_get_text(png, info, &text, nullptr);
  for (int i = 0; i < n; ++i) out.emplace_back(text[i].key, text[i].text);
  png_destroy_read_struct(&png, &info, nullptr);
  return out;
}

}  // namespace tofguard::monitor
