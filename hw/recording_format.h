// The pieces of the recording format (docs/recording-format.md) that the writer
// (robot/recording_writer.h) and the reader (hw/replay_sensors.h) share: file names, the CSV
// rows and their strict parsers, bounded line reading and the frame files (version 2: 32-bit
// float TIFF, exactly the floats the engine processed; version 1: 16-bit PNG, scaled). Pure
// functions over plain data, thread-safe; parsers return the problem instead of throwing, so
// that callers can name the file and line, and never read past what they were given.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

namespace tofguard::hw::recording {

inline constexpr int kFormatVersion = 2;        // written
inline constexpr int kOldestFormatVersion = 1;  // still read

// frames.csv `flags`: the TofFrame flags, plus this bit when the camera delivered no frame that
// cycle (the row is there so that a cut-off file can be told from a failed camera; no PNGs).
inline constexpr uint32_t kFlagNoFrame = 1u << 31;

inline constexpr const char* kFrameCsvHeader =
    "seq,stamp_ns,exposure_start_ns,exposure_end_ns,integration_us,flags";
inline constexpr const char* kLaserCsvHeader = "seq,stamp_ns,ranges";
inline constexpr const char* kTruthCsvHeader = "seq,ranges";

// recording.yaml and robot.yaml are small: anything bigger is not one of ours.
inline constexpr size_t kMaxYamlBytes = size_t{1} << 20;

// Longest CSV line accepted for `beams` ranges: generous for the longest number text
// ("3.4028235e+38"), so that only a line that is not a row of this recording is refused.
size_t MaxLineBytes(int beams);

enum class Stream { kDistance, kAmplitude, kIntensity };
inline constexpr Stream kStreams[] = {Stream::kDistance, Stream::kAmplitude, Stream::kIntensity};
const char* StreamName(Stream stream);
// "000042_distance.png": the sequence number zero-padded to 6 digits (more when it needs them).
std::string FramePngName(uint64_t seq, Stream stream);
// "000042_distance.tiff": version 2's frame file.
std::string FrameTiffName(uint64_t seq, Stream stream);
// The frame file of `version` (1: FramePngName, 2: FrameTiffName).
std::string FrameFileName(uint64_t seq, Stream stream, int version);
// A camera name that can be a directory name: 1..64 of [A-Za-z0-9_-]. Refuses "..", "/", "".
bool IsValidCameraName(const std::string& name);

// Version 1: PNG value per unit of each stream (recording.yaml `scales`).
struct Scales {
  double distance_per_m = 1000.0;  // millimetres
  double amplitude = 4.0;          // quarter raw units: 0 .. 16383.75
  double intensity = 4.0;
  // The first problem, or "": every scale in (0, 1e6].
  std::string Validate() const;
};

// One row of cameras/<name>/frames.csv.
struct FrameRow {
  uint64_t seq = 0;
  int64_t stamp_ns = 0;  // frame ready (read out), sensor clock
  int64_t exposure_start_ns = 0;
  int64_t exposure_end_ns = 0;
  double integration_us = 0.0;
  uint32_t flags = 0;
};

// One row of laser.csv (stamped) or truth.csv (stamp 0). Empty ranges in laser.csv: the laser
// delivered no scan that cycle.
struct RangesRow {
  uint64_t seq = 0;
  int64_t stamp_ns = 0;
  std::vector<float> ranges_m;
};

// Row text, ending in '\n'. Ranges follow REP-117: "nan", "inf", else the shortest decimal
// that reads back to the same float; a negative range (not a reading) is written "nan".
void AppendFrameRow(const FrameRow& row, std::string* out);
void AppendLaserRow(uint64_t seq, int64_t stamp_ns, const std::vector<float>* ranges_m,
                    std::string* out);  // null ranges: no scan
void AppendTruthRow(uint64_t seq, const std::vector<float>& ranges_m, std::string* out);

// Row parsers: "" or the problem, e.g. "expected 6 columns, got 5", "column 2 (stamp_ns): 'x'
// is not an integer". `beams` is the scan length every ranges field must have.
std::string ParseFrameRow(std::string_view line, FrameRow* row);
std::string ParseLaserRow(std::string_view line, int beams, RangesRow* row);
std::string ParseTruthRow(std::string_view line, int beams, RangesRow* row);
// One range: "nan", "inf" or a finite decimal >= 0.
bool ParseRange(std::string_view text, float* range_m);

// Whole CSV files: header, rows in strictly increasing seq. Throws ConfigError
// "<source>:<line>: <problem>". A last line without its '\n' is a row the writer did not finish
// (the recording was cut off): it is left out and *cut_tail set.
std::vector<FrameRow> ReadFrameCsv(std::istream& in, const std::string& source, bool* cut_tail);
std::vector<RangesRow> ReadLaserCsv(std::istream& in, const std::string& source, int beams,
                                    bool* cut_tail);
std::vector<RangesRow> ReadTruthCsv(std::istream& in, const std::string& source, int beams,
                                    bool* cut_tail);

// Whole lines of a text file, bounded in length, numbered from 1. Not thread-safe.
class LineReader {
 public:
  // `source` names the file in errors and must outlive the reader. A last line without its
  // '\n' is a row the recording's writer did not finish (left out, cut_tail() set), unless
  // `last_line_may_lack_newline` (files written by other tools: it is a line).
  LineReader(std::istream& in, const std::string& source, size_t max_bytes,
             bool last_line_may_lack_newline = false);
  // The next line (without its '\n' and a '\r' before it); false at the end. Throws
  // ConfigError "<source>:<line>: line longer than ..." for a line beyond max_bytes.
  bool Next(std::string* line);
  int line_no() const { return line_no_; }
  bool cut_tail() const { return cut_tail_; }
  // Throws ConfigError "<source>:<line_no()>: <problem>".
  [[noreturn]] void Fail(const std::string& problem) const;

 private:
  std::istream& in_;
  const std::string& source_;
  size_t max_bytes_;
  bool last_line_may_lack_newline_;
  int line_no_ = 0;
  bool cut_tail_ = false;
};

// Splits at every `sep`; "a,,b" has an empty middle field, "" is one empty field.
void SplitFields(std::string_view line, char sep, std::vector<std::string_view>* fields);
// At most 40 characters of `text`, quoted, for a message (a binary field does not flood it).
std::string QuoteField(std::string_view text);
// A ranges field: `beams` ranges separated by single spaces (ParseRange each); empty is no scan
// when `allow_empty`. "" or the problem ("ranges: expected 361 ranges, got 360").
std::string ParseRangesField(std::string_view text, int beams, bool allow_empty,
                             std::vector<float>* ranges_m);

// 16-bit grayscale PNG of `image` scaled by `scale`, rounded and clamped to [0, 65535]. With
// `zero_is_nan` (distance) NaN and ranges <= 0 become 0 and every other value at least 1;
// otherwise NaN becomes 0. *clipped counts the pixels clamped at 65535. Returns "" or the
// problem.
std::string EncodePng16(const cv::Mat_<float>& image, double scale, bool zero_is_nan,
                        std::vector<uint8_t>* png, uint64_t* clipped);
// The inverse: checks the PNG header (signature, width x height, 16-bit grayscale) before
// decoding, so a damaged or foreign file is refused without decoding what it claims to be.
// `scratch` is reused between calls. Returns "" or the problem.
std::string DecodePng16(const uint8_t* data, size_t size, int width, int height, double scale,
                        bool zero_is_nan, cv::Mat* scratch, cv::Mat_<float>* image);
// Version 2: a single-channel 32-bit float TIFF of `image`, every float as it is (NaN, inf and
// negative included). Returns "" or the problem.
std::string EncodeTiff32(const cv::Mat_<float>& image, std::vector<uint8_t>* tiff);
// The inverse: checks the TIFF signature, then that it decodes to width x height 32-bit floats.
// Returns "" or the problem.
std::string DecodeTiff32(const uint8_t* data, size_t size, int width, int height, cv::Mat* scratch,
                         cv::Mat_<float>* image);
// Reads a file of at most max_bytes into *bytes (reused). Returns "" or the problem.
std::string ReadFileBytes(const std::string& path, size_t max_bytes, std::vector<uint8_t>* bytes);
// Largest frame file (PNG or TIFF) accepted for a width x height frame.
size_t MaxPngBytes(int width, int height);

}  // namespace tofguard::hw::recording
