// The recording format's rows, files and frames (hw/recording_format.h), on literal text.
#include "hw/recording_format.h"

#include <cmath>
#include <functional>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/types.h"
#include "core/yaml_reader.h"

namespace tofguard::hw::recording {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::vector<RangesRow> Laser(const std::string& text, int beams, bool* cut = nullptr) {
  std::istringstream in(text);
  bool cut_tail = false;
  std::vector<RangesRow> rows = ReadLaserCsv(in, "laser.csv", beams, &cut_tail);
  if (cut != nullptr) *cut = cut_tail;
  return rows;
}

std::vector<FrameRow> Frames(const std::string& text, bool* cut = nullptr) {
  std::istringstream in(text);
  bool cut_tail = false;
  std::vector<FrameRow> rows = ReadFrameCsv(in, "frames.csv", &cut_tail);
  if (cut != nullptr) *cut = cut_tail;
  return rows;
}

TEST(RecordingFormatTest, FrameRowReadsBackWhatWasWritten) {
  FrameRow row;
  row.seq = 12;
  row.stamp_ns = 1249300000;
  row.exposure_start_ns = 1200200000;
  row.exposure_end_ns = -5;
  row.integration_us = 1500.25;
  row.flags = kFrameExposureOverlap | kFlagNoFrame;
  std::string text;
  AppendFrameRow(row, &text);
  EXPECT_EQ(text, "12,1249300000,1200200000,-5,1500.25,2147483649\n");
  FrameRow back;
  ASSERT_EQ(ParseFrameRow(text.substr(0, text.size() - 1), &back), "");
  EXPECT_EQ(back.seq, 12u);
  EXPECT_EQ(back.stamp_ns, 1249300000);
  EXPECT_EQ(back.exposure_end_ns, -5);
  EXPECT_EQ(back.integration_us, 1500.25);
  EXPECT_EQ(back.flags, row.flags);
}

TEST(RecordingFormatTest, LaserRangesFollowRep117AndReadBackExactly) {
  const std::vector<float> ranges = {0.1f, kInf, kNaN, 7.999999f, 0.0f, -1.0f};
  std::string text;
  AppendLaserRow(3, 100, &ranges, &text);
  EXPECT_EQ(text, "3,100,0.1 inf nan 7.999999 0 nan\n") << "negative is no reading: nan";
  RangesRow row;
  ASSERT_EQ(ParseLaserRow(text.substr(0, text.size() - 1), 6, &row), "");
  ASSERT_EQ(row.ranges_m.size(), 6u);
  EXPECT_EQ(row.ranges_m[0], 0.1f);
  EXPECT_TRUE(std::isinf(row.ranges_m[1]));
  EXPECT_TRUE(std::isnan(row.ranges_m[2]));
  EXPECT_EQ(row.ranges_m[3], 7.999999f);
  EXPECT_TRUE(std::isnan(row.ranges_m[5]));
}

TEST(RecordingFormatTest, ALaserRowWithoutRangesIsAScanThatWasNotDelivered) {
  std::string text;
  AppendLaserRow(4, 200, nullptr, &text);
  EXPECT_EQ(text, "4,200,\n");
  RangesRow row;
  EXPECT_EQ(ParseLaserRow("4,200,", 361, &row), "");
  EXPECT_TRUE(row.ranges_m.empty());
}

TEST(RecordingFormatTest, RangeParserAcceptsOnlyNumbersAtLeastZeroNanAndInf) {
  float r = 0.0f;
  for (const char* good : {"0", "1.5", "1e-3", ".5", "nan", "inf"}) {
    EXPECT_TRUE(ParseRange(good, &r)) << good;
  }
  for (const char* bad :
       {"", "-1", "+1", " 1", "1 ", "NaN", "-inf", "infinity", "1e99", "0x1", "1.5m", "nan(1)"}) {
    EXPECT_FALSE(ParseRange(bad, &r)) << bad;
  }
}

TEST(RecordingFormatTest, RowParsersNameTheColumnCountAndTheBadField) {
  FrameRow f;
  EXPECT_EQ(ParseFrameRow("1,2,3,4,450", &f), "expected 6 columns, got 5");
  EXPECT_EQ(ParseFrameRow("1,abc,3,4,450,0", &f), "column 2 (stamp_ns): 'abc' is not an integer");
  EXPECT_EQ(ParseFrameRow("-1,2,3,4,450,0", &f),
            "column 1 (seq): '-1' is not a non-negative integer");
  EXPECT_THAT(ParseFrameRow("1,2,3,4,0,0", &f), HasSubstr("column 5 (integration_us)"));
  EXPECT_THAT(ParseFrameRow("1,2,3,4,450,4294967296", &f), HasSubstr("column 6 (flags)"));
  RangesRow r;
  EXPECT_EQ(ParseLaserRow("1,2", 3, &r), "expected 3 columns, got 2");
  EXPECT_EQ(ParseLaserRow("1,2,1 2", 3, &r), "ranges: expected 3 ranges, got 2");
  EXPECT_EQ(ParseLaserRow("1,2,1 2 3 4", 3, &r), "ranges: more than the 3 ranges of a scan");
  EXPECT_THAT(ParseLaserRow("1,2,1  3", 3, &r), HasSubstr("range 1: '' is not a range"));
  EXPECT_EQ(ParseTruthRow("1,", 3, &r), "ranges: expected 3 ranges, got none");
}

TEST(RecordingFormatTest, CsvErrorsNameTheFileAndLine) {
  EXPECT_EQ(ErrorOf([] { Laser("seq,stamp_ns,ranges\n0,0,1\n1,0,x\n", 1); }),
            "laser.csv:3: ranges: range 0: 'x' is not a range (a number >= 0, nan or inf)");
  EXPECT_EQ(ErrorOf([] { Laser("seq,stamp,ranges\n", 1); }),
            "laser.csv:1: expected the header 'seq,stamp_ns,ranges', got 'seq,stamp,ranges'");
  EXPECT_EQ(ErrorOf([] { Laser("", 1); }),
            "laser.csv:1: expected the header 'seq,stamp_ns,ranges', got an empty file");
  EXPECT_EQ(ErrorOf([] { Frames(std::string(kFrameCsvHeader) + "\n0,1,2,3,450\n"); }),
            "frames.csv:2: expected 6 columns, got 5");
}

TEST(RecordingFormatTest, SeqMustIncreaseFromRowToRow) {
  EXPECT_EQ(ErrorOf([] { Laser("seq,stamp_ns,ranges\n0,0,1\n1,0,1\n1,0,1\n", 1); }),
            "laser.csv:4: seq 1 repeats the previous row's (rows must be in increasing seq)");
  EXPECT_EQ(ErrorOf([] { Laser("seq,stamp_ns,ranges\n5,0,1\n2,0,1\n", 1); }),
            "laser.csv:3: seq 2 comes after seq 5 (rows must be in increasing seq)");
  EXPECT_EQ(Laser("seq,stamp_ns,ranges\n0,0,1\n7,0,1\n", 1).size(), 2u) << "gaps are fine";
}

TEST(RecordingFormatTest, AVeryLongLineIsRefusedWithoutReadingItAll) {
  const std::string text = "seq,stamp_ns,ranges\n0,0," + std::string(1000000, '1') + "\n";
  EXPECT_THAT(ErrorOf([&] { Laser(text, 3); }),
              HasSubstr("laser.csv:2: line longer than " + std::to_string(MaxLineBytes(3))));
}

TEST(RecordingFormatTest, AnUnfinishedLastLineIsLeftOutAsCutOff) {
  bool cut = false;
  const auto rows = Laser("seq,stamp_ns,ranges\n0,0,1 2\n1,0,1", 2, &cut);
  EXPECT_EQ(rows.size(), 1u);
  EXPECT_TRUE(cut);
  Laser("seq,stamp_ns,ranges\r\n0,0,1 2\r\n", 2, &cut);
  EXPECT_FALSE(cut) << "CRLF line ends are whole lines";
}

TEST(RecordingFormatTest, FrameNamesAreZeroPaddedToSixDigits) {
  EXPECT_EQ(FramePngName(42, Stream::kDistance), "000042_distance.png");
  EXPECT_EQ(FramePngName(1234567, Stream::kIntensity), "1234567_intensity.png");
}

TEST(RecordingFormatTest, CameraNamesMustBePlainFolderNames) {
  EXPECT_TRUE(IsValidCameraName("left"));
  EXPECT_TRUE(IsValidCameraName("cam_B-2"));
  for (const char* bad : {"", ".", "..", "a/b", "../x", "a b", "ä"}) {
    EXPECT_FALSE(IsValidCameraName(bad)) << bad;
  }
}

cv::Mat_<float> Image(std::initializer_list<float> values) {
  cv::Mat_<float> m(2, 3);
  std::copy(values.begin(), values.end(), m.begin());
  return m;
}

TEST(RecordingFormatTest, DistancePngKeepsMillimetresAndNoReading) {
  const cv::Mat_<float> in = Image({0.6204f, kNaN, 0.0002f, 65.6f, 0.0f, 1.0f});
  std::vector<uint8_t> png;
  uint64_t clipped = 0;
  ASSERT_EQ(EncodePng16(in, 1000.0, true, &png, &clipped), "");
  EXPECT_EQ(clipped, 1u) << "65.6 m does not fit 16 bits of mm";
  cv::Mat scratch;
  cv::Mat_<float> out;
  ASSERT_EQ(DecodePng16(png.data(), png.size(), 3, 2, 1000.0, true, &scratch, &out), "");
  EXPECT_FLOAT_EQ(out(0, 0), 0.620f);
  EXPECT_TRUE(std::isnan(out(0, 1)));
  EXPECT_FLOAT_EQ(out(0, 2), 0.001f) << "a reading stays a reading";
  EXPECT_FLOAT_EQ(out(1, 0), 65.535f);
  EXPECT_TRUE(std::isnan(out(1, 1))) << "0 m is no reading";
  EXPECT_FLOAT_EQ(out(1, 2), 1.0f);
}

TEST(RecordingFormatTest, AmplitudePngKeepsZeroAndQuarterUnits) {
  const cv::Mat_<float> in = Image({0.0f, 29.13f, 156.0f, kNaN, 16383.75f, 20000.0f});
  std::vector<uint8_t> png;
  uint64_t clipped = 0;
  ASSERT_EQ(EncodePng16(in, 4.0, false, &png, &clipped), "");
  EXPECT_EQ(clipped, 1u);
  cv::Mat scratch;
  cv::Mat_<float> out;
  ASSERT_EQ(DecodePng16(png.data(), png.size(), 3, 2, 4.0, false, &scratch, &out), "");
  EXPECT_EQ(out(0, 0), 0.0f);
  EXPECT_EQ(out(0, 1), 29.25f);
  EXPECT_EQ(out(0, 2), 156.0f);
  EXPECT_EQ(out(1, 0), 0.0f);
  EXPECT_EQ(out(1, 1), 16383.75f);
}

TEST(RecordingFormatTest, DecodeRefusesDamagedAndForeignPngs) {
  std::vector<uint8_t> png;
  uint64_t clipped = 0;
  ASSERT_EQ(EncodePng16(Image({1, 2, 3, 4, 5, 6}), 1000.0, true, &png, &clipped), "");
  cv::Mat scratch;
  cv::Mat_<float> out;
  EXPECT_EQ(DecodePng16(png.data(), png.size(), 4, 2, 1.0, true, &scratch, &out),
            "image is 3x2, the camera's is 4x2");
  EXPECT_EQ(DecodePng16(png.data(), 20, 3, 2, 1.0, true, &scratch, &out), "not a PNG file");
  EXPECT_THAT(DecodePng16(png.data(), png.size() / 2, 3, 2, 1.0, true, &scratch, &out),
              HasSubstr("cannot decode"));
  const uint8_t text[] = "hello, this is not a PNG file at all";
  EXPECT_EQ(DecodePng16(text, sizeof(text), 3, 2, 1.0, true, &scratch, &out), "not a PNG file");
  std::vector<uint8_t> png8;
  cv::imencode(".png", cv::Mat_<uint8_t>(2, 3, uint8_t{7}), png8);
  EXPECT_THAT(DecodePng16(png8.data(), png8.size(), 3, 2, 1.0, true, &scratch, &out),
              HasSubstr("not a 16-bit grayscale PNG"));
}

// The replay reuses one decode buffer for every PNG it reads: a PNG that does not decode must
// fail, not leave the previous image in the buffer to be read as this one.
TEST(RecordingFormatTest, ADamagedPngAfterAGoodOneIsRefusedNotReplacedByTheGoodOne) {
  std::vector<uint8_t> good;
  std::vector<uint8_t> next;
  uint64_t clipped = 0;
  ASSERT_EQ(EncodePng16(Image({1, 2, 3, 4, 5, 6}), 1000.0, true, &good, &clipped), "");
  ASSERT_EQ(EncodePng16(Image({6, 5, 4, 3, 2, 1}), 1000.0, true, &next, &clipped), "");
  std::vector<std::pair<std::string, std::vector<uint8_t>>> damaged;
  for (size_t byte = 29; byte < 33; ++byte) {  // the IHDR chunk's CRC
    std::vector<uint8_t> flipped = next;
    flipped[byte] ^= 0x10;
    damaged.emplace_back("IHDR CRC bit flip at byte " + std::to_string(byte), flipped);
  }
  for (size_t cut = 33; cut <= 40; ++cut) {
    damaged.emplace_back("cut to " + std::to_string(cut) + " bytes",
                         std::vector<uint8_t>(next.begin(), next.begin() + cut));
  }
  cv::Mat scratch;
  cv::Mat_<float> out;
  for (const auto& [what, png] : damaged) {
    ASSERT_EQ(DecodePng16(good.data(), good.size(), 3, 2, 1000.0, true, &scratch, &out), "");
    EXPECT_THAT(DecodePng16(png.data(), png.size(), 3, 2, 1000.0, true, &scratch, &out),
                HasSubstr("cannot decode"))
        << what;
  }
}

TEST(RecordingFormatTest, ReadFileBytesRefusesMissingOversizedAndSpecialFiles) {
  std::vector<uint8_t> bytes;
  EXPECT_THAT(ReadFileBytes("/nonexistent/x.png", 100, &bytes), HasSubstr("cannot open"));
  EXPECT_EQ(ReadFileBytes("/dev/zero", 100, &bytes), "not a regular file");
  EXPECT_THAT(ReadFileBytes(std::string(TOFGUARD_SOURCE_DIR) + "/CMakeLists.txt", 100, &bytes),
              HasSubstr("more than the 100 expected"));
}

}  // namespace
}  // namespace tofguard::hw::recording
