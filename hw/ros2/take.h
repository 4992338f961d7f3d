// Taking samples from a Cyclone DDS reader on loan (no copy into our buffers): calls f for
// every valid sample that has arrived, oldest first, and returns how many there were.
#pragma once

#include <dds/dds.h>

namespace tofguard::hw::ros2 {

template <typename Msg, typename F>
int TakeEach(dds_entity_t reader, F&& f) {
  constexpr int kBatch = 16;
  int taken = 0;
  while (true) {
    void* samples[kBatch] = {nullptr};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      f(*static_cast<const Msg*>(samples[i]));
      ++taken;
    }
    dds_return_loan(reader, samples, n);
    if (n < kBatch) break;
  }
  return taken;
}

}  // namespace tofguard::hw::ros2
