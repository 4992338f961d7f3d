#include "hw/recording_format.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <istream>
#include <limits>

#include <opencv2/imgcodecs.hpp>

#include "core/yaml_reader.h"

namespace tofguard::hw::recording {

namespace {

constexpr size_t kMaxFrameLineBytes = 256;

// Splits at every `sep`; "a,,b" has an empty middle field, "" is one empty field.
void Split(std::string_view line, char sep, std::vector<std::string_view>* fields) {
  fields->clear();
  size_t start = 0;
  while (true) {
    const size_t at = line.find(sep, start);
    if (at == std::string_view::npos) {
      fields->push_back(line.substr(start));
      return;
    }
    fields->push_back(line.substr(start, at - start));
    start = at + 1;
  }
}

// At most 40 characters of `text` for a message, so that a binary or endless field does not
// flood it.
std::string Quote(std::string_view text) {
  std::string out = "'";
  for (char c : text.substr(0, 40)) out += (c >= 32 && c < 127) ? c : '?';
  if (text.size() > 40) out += "...";
  return out + "'";
}

template <typename Int>
bool ParseInteger(std::string_view text, Int* out) {
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *out);
  return ec == std::errc() && end == text.data() + text.size();
}

std::string IntegerField(const std::vector<std::string_view>& fields, size_t i, const char* name,
                         uint64_t* out) {
  // from_chars for unsigned refuses '-'; a leading '+' or blank is refused by every parser here.
  if (ParseInteger(fields[i], out)) return "";
  return "column " + std::to_string(i + 1) + " (" + name + "): " + Quote(fields[i]) +
         " is not a non-negative integer";
}

std::string IntegerField(const std::vector<std::string_view>& fields, size_t i, const char* name,
                         int64_t* out) {
  if (ParseInteger(fields[i], out)) return "";
  return "column " + std::to_string(i + 1) + " (" + name + "): " + Quote(fields[i]) +
         " is not an integer";
}

std::string ColumnCount(const std::vector<std::string_view>& fields, size_t expected) {
  if (fields.size() == expected) return "";
  return "expected " + std::to_string(expected) + " columns, got " + std::to_string(fields.size());
}

std::string ParseRanges(std::string_view text, int beams, bool allow_empty,
                        std::vector<float>* ranges) {
  ranges->clear();
  if (text.empty()) {
    if (allow_empty) return "";
    return "ranges: expected " + std::to_string(beams) + " ranges, got none";
  }
  size_t start = 0;
  int index = 0;
  while (start <= text.size()) {
    const size_t at = text.find(' ', start);
    const std::string_view item =
        text.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start);
    if (index >= beams) {
      return "ranges: more than the " + std::to_string(beams) + " ranges of a scan";
    }
    float r = 0.0f;
    if (!ParseRange(item, &r)) {
      return "ranges: range " + std::to_string(index) + ": " + Quote(item) +
             " is not a range (a number >= 0, nan or inf)";
    }
    ranges->push_back(r);
    ++index;
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
  if (index != beams) {
    return "ranges: expected " + std::to_string(beams) + " ranges, got " + std::to_string(index);
  }
  return "";
}

void AppendRange(float r, std::string* out) {
  if (std::isnan(r) || r < 0.0f) {
    out->append("nan");
  } else if (std::isinf(r)) {
    out->append("inf");
  } else {
    char text[32];
    const auto result = std::to_chars(text, text + sizeof(text), r == 0.0f ? 0.0f : r);
    out->append(text, result.ptr);
  }
}

void AppendInteger(int64_t v, std::string* out) {
  char text[24];
  const auto result = std::to_chars(text, text + sizeof(text), v);
  out->append(text, result.ptr);
}

void AppendUnsigned(uint64_t v, std::string* out) {
  char text[24];
  const auto result = std::to_chars(text, text + sizeof(text), v);
  out->append(text, result.ptr);
}

void AppendRanges(const std::vector<float>& ranges, std::string* out) {
  for (size_t i = 0; i < ranges.size(); ++i) {
    if (i > 0) out->push_back(' ');
    AppendRange(ranges[i], out);
  }
}

template <typename Row, typename Parse>
std::vector<Row> ReadCsv(std::istream& in, const std::string& source, const char* header,
                         size_t max_bytes, bool* cut_tail, Parse parse) {
  LineReader lines(in, source, max_bytes);
  std::string line;
  if (!lines.Next(&line)) {
    throw ConfigError(source + ":1: expected the header '" + header + "', got " +
                      (lines.cut_tail() ? "an unfinished line" : "an empty file"));
  }
  if (line != header) {
    lines.Fail("expected the header '" + std::string(header) + "', got " + Quote(line));
  }
  std::vector<Row> rows;
  while (lines.Next(&line)) {
    Row row;
    if (const std::string problem = parse(line, &row); !problem.empty()) lines.Fail(problem);
    if (!rows.empty() && row.seq <= rows.back().seq) {
      lines.Fail("seq " + std::to_string(row.seq) +
                 (row.seq == rows.back().seq
                      ? " repeats the previous row's"
                      : " comes after seq " + std::to_string(rows.back().seq)) +
                 " (rows must be in increasing seq)");
    }
    rows.push_back(std::move(row));
  }
  if (in.bad()) throw ConfigError(source + ": read error");
  *cut_tail = lines.cut_tail();
  return rows;
}

uint32_t ReadBigEndian32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}

}  // namespace

LineReader::LineReader(std::istream& in, const std::string& source, size_t max_bytes,
                       bool last_line_may_lack_newline)
    : in_(in),
      source_(source),
      max_bytes_(max_bytes),
      last_line_may_lack_newline_(last_line_may_lack_newline) {}

bool LineReader::Next(std::string* line) {
  line->clear();
  std::streambuf* buffer = in_.rdbuf();
  if (buffer == nullptr) return false;
  while (true) {
    const int c = buffer->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      if (line->empty()) return false;
      if (!last_line_may_lack_newline_) {
        cut_tail_ = true;
        return false;
      }
      // (the next call meets the end again with an empty line)
    }
    if (c == '\n' || c == std::char_traits<char>::eof()) {
      ++line_no_;
      if (!line->empty() && line->back() == '\r') line->pop_back();
      return true;
    }
    if (line->size() >= max_bytes_) {
      throw ConfigError(source_ + ":" + std::to_string(line_no_ + 1) + ": line longer than " +
                        std::to_string(max_bytes_) + " bytes");
    }
    line->push_back(static_cast<char>(c));
  }
}

void LineReader::Fail(const std::string& problem) const {
  throw ConfigError(source_ + ":" + std::to_string(line_no_) + ": " + problem);
}

void SplitFields(std::string_view line, char sep, std::vector<std::string_view>* fields) {
  Split(line, sep, fields);
}

std::string QuoteField(std::string_view text) { return Quote(text); }

std::string ParseRangesField(std::string_view text, int beams, bool allow_empty,
                             std::vector<float>* ranges_m) {
  return ParseRanges(text, beams, allow_empty, ranges_m);
}

size_t MaxLineBytes(int beams) { return 128 + static_cast<size_t>(beams > 0 ? beams : 0) * 24; }

const char* StreamName(Stream stream) {
  switch (stream) {
    case Stream::kDistance:
      return "distance";
    case Stream::kAmplitude:
      return "amplitude";
    case Stream::kIntensity:
      return "intensity";
  }
  return "?";
}

std::string FramePngName(uint64_t seq, Stream stream) {
  char name[64];
  std::snprintf(name, sizeof(name), "%06llu_%s.png", static_cast<unsigned long long>(seq),
                StreamName(stream));
  return name;
}

std::string FrameTiffName(uint64_t seq, Stream stream) {
  char name[64];
  std::snprintf(name, sizeof(name), "%06llu_%s.tiff", static_cast<unsigned long long>(seq),
                StreamName(stream));
  return name;
}

std::string FrameFileName(uint64_t seq, Stream stream, int version) {
  return version == 1 ? FramePngName(seq, stream) : FrameTiffName(seq, stream);
}

bool IsValidCameraName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string Scales::Validate() const {
  const std::pair<const char*, double> scales[] = {
      {"distance", distance_per_m}, {"amplitude", amplitude}, {"intensity", intensity}};
  for (const auto& [name, value] : scales) {
    if (!(value > 0.0 && value <= 1e6)) {
      return std::string("scales.") + name + ": " + std::to_string(value) + " is outside (0, 1e6]";
    }
  }
  return "";
}

void AppendFrameRow(const FrameRow& row, std::string* out) {
  AppendUnsigned(row.seq, out);
  out->push_back(',');
  AppendInteger(row.stamp_ns, out);
  out->push_back(',');
  AppendInteger(row.exposure_start_ns, out);
  out->push_back(',');
  AppendInteger(row.exposure_end_ns, out);
  out->push_back(',');
  char text[32];
  const auto result = std::to_chars(text, text + sizeof(text), row.integration_us);
  out->append(text, result.ptr);
  out->push_back(',');
  AppendUnsigned(row.flags, out);
  out->push_back('\n');
}

void AppendLaserRow(uint64_t seq, int64_t stamp_ns, const std::vector<float>* ranges_m,
                    std::string* out) {
  AppendUnsigned(seq, out);
  out->push_back(',');
  AppendInteger(stamp_ns, out);
  out->push_back(',');
  if (ranges_m != nullptr) AppendRanges(*ranges_m, out);
  out->push_back('\n');
}

void AppendTruthRow(uint64_t seq, const std::vector<float>& ranges_m, std::string* out) {
  AppendUnsigned(seq, out);
  out->push_back(',');
  AppendRanges(ranges_m, out);
  out->push_back('\n');
}

bool ParseRange(std::string_view text, float* range_m) {
  if (text == "nan") {
    *range_m = std::numeric_limits<float>::quiet_NaN();
    return true;
  }
  if (text == "inf") {
    *range_m = std::numeric_limits<float>::infinity();
    return true;
  }
  if (text.empty() || !((text[0] >= '0' && text[0] <= '9') || text[0] == '.')) return false;
  float r = 0.0f;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), r);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(r) || r < 0.0f) {
    return false;
  }
  *range_m = r;
  return true;
}

std::string ParseFrameRow(std::string_view line, FrameRow* row) {
  std::vector<std::string_view> f;
  Split(line, ',', &f);
  if (std::string problem = ColumnCount(f, 6); !problem.empty()) return problem;
  std::string problem;
  if (!(problem = IntegerField(f, 0, "seq", &row->seq)).empty()) return problem;
  if (!(problem = IntegerField(f, 1, "stamp_ns", &row->stamp_ns)).empty()) return problem;
  if (!(problem = IntegerField(f, 2, "exposure_start_ns", &row->exposure_start_ns)).empty()) {
    return problem;
  }
  if (!(problem = IntegerField(f, 3, "exposure_end_ns", &row->exposure_end_ns)).empty()) {
    return problem;
  }
  double us = 0.0;
  const std::string_view us_text = f[4];
  const auto [end, ec] = std::from_chars(us_text.data(), us_text.data() + us_text.size(), us);
  if (us_text.empty() || ec != std::errc() || end != us_text.data() + us_text.size() ||
      !(us > 0.0 && us <= 1e6)) {
    return "column 5 (integration_us): " + Quote(us_text) + " is not a number in (0, 1e6]";
  }
  row->integration_us = us;
  uint64_t flags = 0;
  if (!ParseInteger(f[5], &flags) || flags > 0xffffffffu) {
    return "column 6 (flags): " + Quote(f[5]) + " is not a 32-bit unsigned integer";
  }
  row->flags = static_cast<uint32_t>(flags);
  return "";
}

std::string ParseLaserRow(std::string_view line, int beams, RangesRow* row) {
  std::vector<std::string_view> f;
  Split(line, ',', &f);
  if (std::string problem = ColumnCount(f, 3); !problem.empty()) return problem;
  std::string problem;
  if (!(problem = IntegerField(f, 0, "seq", &row->seq)).empty()) return problem;
  if (!(problem = IntegerField(f, 1, "stamp_ns", &row->stamp_ns)).empty()) return problem;
  return ParseRanges(f[2], beams, true, &row->ranges_m);
}

std::string ParseTruthRow(std::string_view line, int beams, RangesRow* row) {
  std::vector<std::string_view> f;
  Split(line, ',', &f);
  if (std::string problem = ColumnCount(f, 2); !problem.empty()) return problem;
  if (std::string problem = IntegerField(f, 0, "seq", &row->seq); !problem.empty()) return problem;
  row->stamp_ns = 0;
  return ParseRanges(f[1], beams, false, &row->ranges_m);
}

std::vector<FrameRow> ReadFrameCsv(std::istream& in, const std::string& source, bool* cut_tail) {
  return ReadCsv<FrameRow>(
      in, source, kFrameCsvHeader, kMaxFrameLineBytes, cut_tail,
      [](std::string_view line, FrameRow* row) { return ParseFrameRow(line, row); });
}

std::vector<RangesRow> ReadLaserCsv(std::istream& in, const std::string& source, int beams,
                                    bool* cut_tail) {
  return ReadCsv<RangesRow>(
      in, source, kLaserCsvHeader, MaxLineBytes(beams), cut_tail,
      [beams](std::string_view line, RangesRow* row) { return ParseLaserRow(line, beams, row); });
}

std::vector<RangesRow> ReadTruthCsv(std::istream& in, const std::string& source, int beams,
                                    bool* cut_tail) {
  return ReadCsv<RangesRow>(
      in, source, kTruthCsvHeader, MaxLineBytes(beams), cut_tail,
      [beams](std::string_view line, RangesRow* row) { return ParseTruthRow(line, beams, row); });
}

std::string EncodePng16(const cv::Mat_<float>& image, double scale, bool zero_is_nan,
                        std::vector<uint8_t>* png, uint64_t* clipped) {
  cv::Mat_<uint16_t> raw(image.rows, image.cols);
  for (int v = 0; v < image.rows; ++v) {
    const float* in = image[v];
    uint16_t* out = raw[v];
    for (int u = 0; u < image.cols; ++u) {
      const double x = in[u];
      double q = 0.0;
      if (std::isnan(x) || x <= 0.0) {
        q = 0.0;
      } else {
        q = std::round(x * scale);
        if (zero_is_nan && q < 1.0) q = 1.0;
      }
      if (q > 65535.0) {
        q = 65535.0;
        ++*clipped;
      }
      out[u] = static_cast<uint16_t>(q);
    }
  }
  try {
    if (!cv::imencode(".png", raw, *png, {cv::IMWRITE_PNG_COMPRESSION, 1})) {
      return "PNG encoding failed";
    }
  } catch (const std::exception& e) {
    return std::string("PNG encoding failed: ") + e.what();
  }
  return "";
}

std::string DecodePng16(const uint8_t* data, size_t size, int width, int height, double scale,
                        bool zero_is_nan, cv::Mat* scratch, cv::Mat_<float>* image) {
  static constexpr uint8_t kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  // Signature, then the IHDR chunk: length 13, "IHDR", width, height, bit depth, colour type.
  if (size < 33 || std::memcmp(data, kSignature, 8) != 0) return "not a PNG file";
  if (ReadBigEndian32(data + 8) != 13 || std::memcmp(data + 12, "IHDR", 4) != 0) {
    return "not a PNG file (no IHDR chunk first)";
  }
  const uint32_t w = ReadBigEndian32(data + 16);
  const uint32_t h = ReadBigEndian32(data + 20);
  if (w != static_cast<uint32_t>(width) || h != static_cast<uint32_t>(height)) {
    return "image is " + std::to_string(w) + "x" + std::to_string(h) + ", the camera's is " +
           std::to_string(width) + "x" + std::to_string(height);
  }
  if (data[24] != 16 || data[25] != 0) {
    return "not a 16-bit grayscale PNG (bit depth " + std::to_string(data[24]) + ", colour type " +
           std::to_string(data[25]) + ")";
  }
  try {
    const cv::Mat buffer(1, static_cast<int>(size), CV_8U, const_cast<uint8_t*>(data));
    // imdecode leaves its output untouched when the header does not decode (a damaged IHDR
    // CRC, say): emptied first, the previous frame's pixels can never pass for this one's.
    scratch->release();
    cv::imdecode(buffer, cv::IMREAD_UNCHANGED, scratch);
  } catch (const std::exception& e) {
    return std::string("cannot decode: ") + e.what();
  }
  if (scratch->empty()) return "cannot decode (damaged or truncated)";
  if (scratch->type() != CV_16UC1 || scratch->rows != height || scratch->cols != width) {
    return "decoded to an unexpected image type";
  }
  image->create(height, width);
  const double inverse = 1.0 / scale;
  for (int v = 0; v < height; ++v) {
    const uint16_t* in = scratch->ptr<uint16_t>(v);
    float* out = (*image)[v];
    for (int u = 0; u < width; ++u) {
      out[u] = (zero_is_nan && in[u] == 0) ? std::numeric_limits<float>::quiet_NaN()
                                           : static_cast<float>(in[u] * inverse);
    }
  }
  return "";
}

std::string EncodeTiff32(const cv::Mat_<float>& image, std::vector<uint8_t>* tiff) {
  try {
    if (!cv::imencode(".tiff", image, *tiff)) return "TIFF encoding failed";
  } catch (const std::exception& e) {
    return std::string("TIFF encoding failed: ") + e.what();
  }
  return "";
}

std::string DecodeTiff32(const uint8_t* data, size_t size, int width, int height, cv::Mat* scratch,
                         cv::Mat_<float>* image) {
  static constexpr uint8_t kLittle[4] = {'I', 'I', 42, 0};
  static constexpr uint8_t kBig[4] = {'M', 'M', 0, 42};
  if (size < 8 || (std::memcmp(data, kLittle, 4) != 0 && std::memcmp(data, kBig, 4) != 0)) {
    return "not a TIFF file";
  }
  try {
    const cv::Mat buffer(1, static_cast<int>(size), CV_8U, const_cast<uint8_t*>(data));
    scratch->release();  // (as in DecodePng16: never the previous frame's pixels)
    cv::imdecode(buffer, cv::IMREAD_UNCHANGED, scratch);
  } catch (const std::exception& e) {
    return std::string("cannot decode: ") + e.what();
  }
  if (scratch->empty()) return "cannot decode (damaged or truncated)";
  if (scratch->type() != CV_32FC1) return "not a single-channel 32-bit float TIFF";
  if (scratch->rows != height || scratch->cols != width) {
    return "image is " + std::to_string(scratch->cols) + "x" + std::to_string(scratch->rows) +
           ", the camera's is " + std::to_string(width) + "x" + std::to_string(height);
  }
  scratch->copyTo(*image);
  return "";
}

std::string ReadFileBytes(const std::string& path, size_t max_bytes, std::vector<uint8_t>* bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return std::string("cannot open: ") + std::strerror(errno);
  struct stat st {};
  std::string problem;
  if (::fstat(fd, &st) != 0) {
    problem = std::string("cannot stat: ") + std::strerror(errno);
  } else if (!S_ISREG(st.st_mode)) {
    problem = "not a regular file";
  } else if (static_cast<uint64_t>(st.st_size) > max_bytes) {
    problem = "file of " + std::to_string(st.st_size) + " bytes, more than the " +
              std::to_string(max_bytes) + " expected at most";
  } else {
    bytes->resize(static_cast<size_t>(st.st_size));
    size_t done = 0;
    while (done < bytes->size()) {
      const ssize_t n = ::read(fd, bytes->data() + done, bytes->size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        problem = std::string("read error: ") + std::strerror(errno);
        break;
      }
      if (n == 0) {
        bytes->resize(done);  // shrank while reading
        break;
      }
      done += static_cast<size_t>(n);
    }
  }
  ::close(fd);
  return problem;
}

size_t MaxPngBytes(int width, int height) {
  return 65536 + static_cast<size_t>(width > 0 ? width : 0) * (height > 0 ? height : 0) * 4;
}

}  // namespace tofguard::hw::recording
