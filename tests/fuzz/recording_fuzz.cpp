// libFuzzer target: see tests/fuzz/fuzz_entries.h and tests/fuzz/run.sh.
#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return tofguard::fuzz::FuzzRecording(data, size);
}
