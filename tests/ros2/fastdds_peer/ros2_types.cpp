#include "ros2_types.h"

#include <type_traits>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace tofguard::peer {
namespace {

using eprosima::fastcdr::Cdr;
using eprosima::fastrtps::rtps::SerializedPayload_t;

// Every struct's fields in IDL order, for the visitors below.
template <class V>
void Fields(V& v, Time& m) {
  v(m.sec), v(m.nanosec);
}
template <class V>
void Fields(V& v, Header& m) {
  v(m.stamp), v(m.frame_id);
}
template <class V>
void Fields(V& v, Point& m) {
  v(m.x), v(m.y), v(m.z);
}
template <class V>
void Fields(V& v, Quaternion& m) {
  v(m.x), v(m.y), v(m.z), v(m.w);
}
template <class V>
void Fields(V& v, Vector3& m) {
  v(m.x), v(m.y), v(m.z);
}
template <class V>
void Fields(V& v, Pose& m) {
  v(m.position), v(m.orientation);
}
template <class V>
void Fields(V& v, Twist& m) {
  v(m.linear), v(m.angular);
}
template <class V>
void Fields(V& v, PoseWithCovariance& m) {
  v(m.pose), v(m.covariance);
}
template <class V>
void Fields(V& v, TwistWithCovariance& m) {
  v(m.twist), v(m.covariance);
}
template <class V>
void Fields(V& v, Image& m) {
  v(m.header), v(m.height), v(m.width), v(m.encoding), v(m.is_bigendian), v(m.step), v(m.data);
}
template <class V>
void Fields(V& v, RegionOfInterest& m) {
  v(m.x_offset), v(m.y_offset), v(m.height), v(m.width), v(m.do_rectify);
}
template <class V>
void Fields(V& v, CameraInfo& m) {
  v(m.header), v(m.height), v(m.width), v(m.distortion_model), v(m.d), v(m.k), v(m.r), v(m.p);
  v(m.binning_x), v(m.binning_y), v(m.roi);
}
template <class V>
void Fields(V& v, LaserScan& m) {
  v(m.header), v(m.angle_min), v(m.angle_max), v(m.angle_increment), v(m.time_increment);
  v(m.scan_time), v(m.range_min), v(m.range_max), v(m.ranges), v(m.intensities);
}
template <class V>
void Fields(V& v, PointField& m) {
  v(m.name), v(m.offset), v(m.datatype), v(m.count);
}
template <class V>
void Fields(V& v, PointCloud2& m) {
  v(m.header), v(m.height), v(m.width), v(m.fields), v(m.is_bigendian), v(m.point_step);
  v(m.row_step), v(m.data), v(m.is_dense);
}
template <class V>
void Fields(V& v, Odometry& m) {
  v(m.header), v(m.child_frame_id), v(m.pose), v(m.twist);
}
template <class V>
void Fields(V& v, SpeedLimit& m) {
  v(m.header), v(m.percentage), v(m.speed_limit);
}
template <class V>
void Fields(V& v, KeyValue& m) {
  v(m.key), v(m.value);
}
template <class V>
void Fields(V& v, DiagnosticStatus& m) {
  v(m.level), v(m.name), v(m.message), v(m.hardware_id), v(m.values);
}
template <class V>
void Fields(V& v, DiagnosticArray& m) {
  v(m.header), v(m.status);
}

template <class T>
struct IsVector : std::false_type {};
template <class E>
struct IsVector<std::vector<E>> : std::true_type {};
template <class T>
struct IsArray : std::false_type {};
template <class E, size_t N>
struct IsArray<std::array<E, N>> : std::true_type {};

// CDR: a sequence is a uint32 length and its elements; a fixed array only its elements.
class Writer {
 public:
  explicit Writer(Cdr& cdr) : cdr_(cdr) {}
  template <class T>
  void operator()(T& value) {
    if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
      cdr_.serialize(value);
    } else if constexpr (IsArray<T>::value) {
      cdr_.serializeArray(value.data(), value.size());
    } else if constexpr (IsVector<T>::value) {
      cdr_.serialize(static_cast<uint32_t>(value.size()));
      if constexpr (std::is_arithmetic_v<typename T::value_type>) {
        cdr_.serializeArray(value.data(), value.size());
      } else {
        for (auto& element : value) (*this)(element);
      }
    } else {
      Fields(*this, value);
    }
  }

 private:
  Cdr& cdr_;
};

class Reader {
 public:
  Reader(Cdr& cdr, size_t length) : cdr_(cdr), length_(length) {}
  template <class T>
  void operator()(T& value) {
    if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
      cdr_.deserialize(value);
    } else if constexpr (IsArray<T>::value) {
      cdr_.deserializeArray(value.data(), value.size());
    } else if constexpr (IsVector<T>::value) {
      uint32_t size = 0;
      cdr_.deserialize(size);
      // Every element takes at least a byte: a longer sequence is a corrupt length, refused
      // before it is allocated.
      if (size > length_ - cdr_.getSerializedDataLength()) {
        throw eprosima::fastcdr::exception::NotEnoughMemoryException("sequence too long");
      }
      value.resize(size);
      if constexpr (std::is_arithmetic_v<typename T::value_type>) {
        cdr_.deserializeArray(value.data(), value.size());
      } else {
        for (auto& element : value) (*this)(element);
      }
    } else {
      Fields(*this, value);
    }
  }

 private:
  Cdr& cdr_;
  size_t length_;
};

// The serialized size after the encapsulation header, with XCDR1 alignment (each primitive at a
// multiple of its size, counted from the end of the header).
class Sizer {
 public:
  template <class T>
  void operator()(T& value) {
    if constexpr (std::is_arithmetic_v<T>) {
      Add(sizeof(T), 1);
    } else if constexpr (std::is_same_v<T, std::string>) {
      Add(4, 1);
      size_ += value.size() + 1;
    } else if constexpr (IsArray<T>::value) {
      Add(sizeof(typename T::value_type), value.size());
    } else if constexpr (IsVector<T>::value) {
      Add(4, 1);
      if constexpr (std::is_arithmetic_v<typename T::value_type>) {
        Add(sizeof(typename T::value_type), value.size());
      } else {
        for (auto& element : value) (*this)(element);
      }
    } else {
      Fields(*this, value);
    }
  }
  size_t size() const { return size_; }

 private:
  void Add(size_t element, size_t count) {
    size_ = (size_ + element - 1) / element * element + element * count;
  }
  size_t size_ = 0;
};

constexpr uint32_t kEncapsulation = 4;

// ROS 2's DDS type name, and the payload size Fast DDS preallocates (it grows them as needed:
// PREALLOCATED_WITH_REALLOC_MEMORY_MODE).
template <class T>
struct Traits;
template <>
struct Traits<Image> {
  static constexpr const char* kName = "sensor_msgs::msg::dds_::Image_";
  static constexpr uint32_t kSize = 640 * 480 * 4 + 1024;
};
template <>
struct Traits<CameraInfo> {
  static constexpr const char* kName = "sensor_msgs::msg::dds_::CameraInfo_";
  static constexpr uint32_t kSize = 4096;
};
template <>
struct Traits<LaserScan> {
  static constexpr const char* kName = "sensor_msgs::msg::dds_::LaserScan_";
  static constexpr uint32_t kSize = 2 * 4 * 8192 + 1024;
};
template <>
struct Traits<PointCloud2> {
  static constexpr const char* kName = "sensor_msgs::msg::dds_::PointCloud2_";
  static constexpr uint32_t kSize = 640 * 480 * 16 + 4096;
};
template <>
struct Traits<Odometry> {
  static constexpr const char* kName = "nav_msgs::msg::dds_::Odometry_";
  static constexpr uint32_t kSize = 1024;
};
template <>
struct Traits<SpeedLimit> {
  static constexpr const char* kName = "nav2_msgs::msg::dds_::SpeedLimit_";
  static constexpr uint32_t kSize = 512;
};
template <>
struct Traits<DiagnosticArray> {
  static constexpr const char* kName = "diagnostic_msgs::msg::dds_::DiagnosticArray_";
  static constexpr uint32_t kSize = 64 * 1024;
};

}  // namespace

template <class T>
CdrType<T>::CdrType() {
  setName(Traits<T>::kName);
  m_typeSize = Traits<T>::kSize;
  m_isGetKeyDefined = false;
  // No type object or type information: matched by name, as rmw_fastrtps_cpp's types are.
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

template <class T>
bool CdrType<T>::serialize(void* data, SerializedPayload_t* payload) {
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->max_size);
  Cdr cdr(buffer, Cdr::LITTLE_ENDIANNESS, Cdr::DDS_CDR);
  payload->encapsulation = CDR_LE;
  try {
    cdr.serialize_encapsulation();
    Writer writer(cdr);
    writer(*static_cast<T*>(data));
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
  payload->length = static_cast<uint32_t>(cdr.getSerializedDataLength());
  return true;
}

template <class T>
bool CdrType<T>::deserialize(SerializedPayload_t* payload, void* data) {
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->length);
  Cdr cdr(buffer, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();  // either byte order
    Reader reader(cdr, payload->length);
    reader(*static_cast<T*>(data));
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
  return true;
}

template <class T>
std::function<uint32_t()> CdrType<T>::getSerializedSizeProvider(void* data) {
  return [data] {
    Sizer sizer;
    sizer(*static_cast<T*>(data));
    return static_cast<uint32_t>(sizer.size()) + kEncapsulation;
  };
}

template class CdrType<Image>;
template class CdrType<CameraInfo>;
template class CdrType<LaserScan>;
template class CdrType<PointCloud2>;
template class CdrType<Odometry>;
template class CdrType<SpeedLimit>;
template class CdrType<DiagnosticArray>;

}  // namespace tofguard::peer
