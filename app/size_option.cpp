#include "app/size_option.h"

#include <charconv>

#include "core/yaml_reader.h"

namespace tofguard::app {

namespace {

// The digits of `text` from `*pos` as a side in [min, max]; false when there are none, or
// more, or the value is out of range.
bool ReadSide(const std::string& text, size_t* pos, int min, int max, int* side) {
  const char* begin = text.data() + *pos;
  const char* end = text.data() + text.size();
  if (begin == end || *begin < '0' || *begin > '9') return false;
  const auto [ptr, ec] = std::from_chars(begin, end, *side);
  if (ec != std::errc()) return false;
  *pos += ptr - begin;
  return *side >= min && *side <= max;
}

}  // namespace

std::pair<int, int> ParseSize(const std::string& text, const std::string& option, int min_side,
                              int max_side) {
  int w = 0;
  int h = 0;
  size_t pos = 0;
  const bool ok = ReadSide(text, &pos, min_side, max_side, &w) && pos < text.size() &&
                  text[pos++] == 'x' && ReadSide(text, &pos, min_side, max_side, &h) &&
                  pos == text.size();
  if (!ok) {
    throw ConfigError(option + ": '" + text.substr(0, 40) + "' is not WIDTHxHEIGHT (" +
                      std::to_string(min_side) + ".." + std::to_string(max_side) + ")");
  }
  return {w, h};
}

}  // namespace tofguard::app
