// A PNG with text chunks (tEXt), through libpng: what made a snapshot (the config, preset, floor
// methods, source and cycle) travels inside the picture, where `identify -verbose`, exiftool or
// any PNG reader finds it. OpenCV's imwrite writes no text.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace tofguard::monitor {

using PngText = std::vector<std::pair<std::string, std::string>>;  // keyword (1-79 chars), text

// Writes 8-bit BGR `image` to `path`. Throws ConfigError naming the path when it cannot.
void WritePng(const std::string& path, const cv::Mat& image, const PngText& text);
// The text chunks of the PNG at `path`, in file order. Throws ConfigError when it is no PNG.
PngText ReadPngText(const std::string& path);

}  // namespace tofguard::monitor
