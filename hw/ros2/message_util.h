// Internal to hw/ros2's sources: filling idlc's C messages for one dds_write. The messages
// borrow the caller's strings and buffers; nothing is copied or kept.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include <dds/dds.h>

#include "hw/ros2/dds.h"
#include "hw/ros2/ros2_sensors.h"
#include "ros2_messages.h"

namespace tofguard::hw::ros2 {

inline char* Borrow(const std::string& s) { return const_cast<char*>(s.c_str()); }

template <typename Seq, typename T>
void BorrowSeq(Seq* seq, const T* data, size_t n) {
  seq->_buffer = const_cast<T*>(data);
  seq->_length = static_cast<uint32_t>(n);
  seq->_maximum = static_cast<uint32_t>(n);
  seq->_release = false;
}

inline void SetHeader(std_msgs_msg_dds__Header_* h, int64_t stamp_ns, const std::string& frame_id) {
  SplitStamp(stamp_ns, &h->stamp_.sec_, &h->stamp_.nanosec_);
  h->frame_id_ = Borrow(frame_id);
}

inline void Write(const Endpoint& writer, const void* sample) {
  if (const dds_return_t rc = dds_write(writer.handle(), sample); rc != DDS_RETCODE_OK) {
    throw std::runtime_error("DDS write on " + writer.topic() + ": " + dds_strretcode(rc));
  }
}

}  // namespace tofguard::hw::ros2
