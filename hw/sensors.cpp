#include "hw/sensors.h"

#include <chrono>

namespace tofguard::hw {

int64_t SystemClock::NowNs() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace tofguard::hw
