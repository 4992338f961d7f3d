// Every committed fuzz input (tests/fuzz/corpus/<target>/: the seeds and the findings fixed,
// named finding-*) through its fuzz target's body in the normal build, so a fixed finding stays
// fixed without clang or libFuzzer.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/fuzz/fuzz_entries.h"

namespace tofguard::fuzz {
namespace {

namespace fs = std::filesystem;

int RunCorpus(const std::string& target, int (*body)(const uint8_t*, size_t)) {
  int inputs = 0;
  const fs::path dir = fs::path(TOFGUARD_SOURCE_DIR) / "tests/fuzz/corpus" / target;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(body(bytes.data(), bytes.size()));
    ++inputs;
  }
  return inputs;
}

TEST(FuzzCorpusTest, CsvInputsAreReadOrRefusedCleanly) { EXPECT_GT(RunCorpus("csv", FuzzCsv), 0); }

TEST(FuzzCorpusTest, RecordingYamlInputsAreReadOrRefusedCleanly) {
  EXPECT_GT(RunCorpus("recording_yaml", FuzzRecordingYaml), 0);
}

TEST(FuzzCorpusTest, RecordingInputsReplayOrAreRefusedCleanly) {
  EXPECT_GT(RunCorpus("recording", FuzzRecording), 0);
}

TEST(FuzzCorpusTest, PngFrameInputsAreDecodedOrRefusedCleanly) {
  EXPECT_GT(RunCorpus("png_frame", FuzzPngFrame), 0);
}

}  // namespace
}  // namespace tofguard::fuzz
