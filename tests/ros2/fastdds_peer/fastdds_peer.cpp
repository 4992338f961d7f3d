// tofguard_fastdds_peer: a ROS 2-style node on eProsima Fast DDS, the independent DDS
// implementation tofguard's ROS 2 I/O (Cyclone DDS) is checked against. `listen` records what
// tofguard publishes (and its inputs as seen on the bus); `publish` plays a recording on
// tofguard's input topics as camera and laser drivers would, in lockstep with tofguard's scans
// or paced, optionally corrupted or in other encodings; `latency` measures a listen recording.
#include <algorithm>
#include <bit>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <nlohmann/json.hpp>

#include "engine/config.h"
#include "hw/trigger_chain.h"
#include "robot/recording_reader.h"
#include "ros2_types.h"

namespace tofguard::peer {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

constexpr int kExitError = 1;
constexpr int kExitTooFewScans = 2;
constexpr int kExitStepTimeout = 3;
constexpr auto kMatchTimeout = std::chrono::seconds(10);
// After a writer matched its reader, the reader's side may not have matched the writer yet and
// drops its samples: Cyclone DDS ignores a heartbeat of Fast DDS's discovery writers that comes
// before it has processed the participant, and Fast DDS 2.9 repeats it only after 1 s.
constexpr auto kSettle = std::chrono::milliseconds(1500);
constexpr auto kPoll = std::chrono::milliseconds(20);

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

int64_t SystemNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Time ToTime(int64_t ns) {
  return {static_cast<int32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000)};
}

bool operator==(const Time& a, const Time& b) { return a.sec == b.sec && a.nanosec == b.nanosec; }

// Sleeps until `until`, or less when a signal asks to stop.
void SleepUntil(Clock::time_point until) {
  while (!g_stop && Clock::now() < until) {
    std::this_thread::sleep_until(std::min(until, Clock::now() + kPoll));
  }
}

// Calls `handle` from Fast DDS's thread with every valid sample the reader takes and the
// system-clock time it was taken at.
template <class T>
class Sink final : public dds::DataReaderListener {
 public:
  explicit Sink(std::function<void(const T&, int64_t)> handle) : handle_(std::move(handle)) {}
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) handle_(sample_, SystemNs());
    }
  }

 private:
  std::function<void(const T&, int64_t)> handle_;
  T sample_;
};

// One participant with its publisher, subscriber, topics and the listeners of its readers.
class Node {
 public:
  // Loads `profile` (a Fast DDS XML file) over FASTRTPS_DEFAULT_PROFILES_FILE's, when given.
  Node(uint32_t domain, const std::string& profile) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    factory->load_profiles();
    if (!profile.empty()) {
      if (factory->load_XML_profiles_file(profile) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("cannot load the Fast DDS profile " + profile);
      }
      // 2.9 takes a file's default profile as the default QoS only when reset.
      factory->set_default_participant_qos(dds::PARTICIPANT_QOS_DEFAULT);
    }
    dds::DomainParticipantQos qos = factory->get_default_participant_qos();
    qos.name("tofguard_fastdds_peer");
    participant_ = factory->create_participant(domain, qos);
    if (!participant_) throw std::runtime_error("cannot create a Fast DDS participant");
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!publisher_ || !subscriber_)
      throw std::runtime_error("cannot create a publisher and subscriber");
  }
  ~Node() {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  // ROS 2's sensor data QoS: best effort, keep last 5, volatile.
  template <class T>
  dds::DataWriter* Writer(const std::string& topic) {
    dds::DataWriterQos qos = publisher_->get_default_datawriter_qos();
    qos.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
    qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 5;
    Limit(qos.resource_limits(), 5);
    qos.endpoint().history_memory_policy =
        eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    qos.data_sharing().off();
    dds::DataWriter* writer = publisher_->create_datawriter(Topic<T>(topic), qos);
    if (!writer) throw std::runtime_error("cannot create the writer of " + topic);
    return writer;
  }

  // Keep last `depth`, volatile; `handle` gets every sample (Sink).
  template <class T>
  dds::DataReader* Reader(const std::string& topic, bool reliable, int depth,
                          std::function<void(const T&, int64_t)> handle) {
    dds::DataReaderQos qos = subscriber_->get_default_datareader_qos();
    qos.reliability().kind =
        reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
    qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = depth;
    Limit(qos.resource_limits(), depth);
    qos.endpoint().history_memory_policy =
        eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    qos.data_sharing().off();
    listeners_.push_back(std::make_unique<Sink<T>>(std::move(handle)));
    dds::DataReader* reader =
        subscriber_->create_datareader(Topic<T>(topic), qos, listeners_.back().get());
    if (!reader) throw std::runtime_error("cannot create the reader of " + topic);
    return reader;
  }

 private:
  // Preallocates `depth` payloads, not the default 100: the image types preallocate 1.2 MB each.
  static void Limit(dds::ResourceLimitsQosPolicy& limits, int depth) {
    limits.allocated_samples = depth;
    limits.max_samples = std::max(limits.max_samples, depth);
  }

  template <class T>
  dds::Topic* Topic(const std::string& name) {
    auto found = topics_.find(name);
    if (found != topics_.end()) return found->second;
    dds::TypeSupport type(new CdrType<T>());
    if (participant_->find_type(type.get_type_name()).empty() &&
        type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register the type " + type.get_type_name());
    }
    dds::Topic* topic =
        participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (!topic) throw std::runtime_error("cannot create the topic " + name);
    topics_[name] = topic;
    return topic;
  }

  std::vector<std::unique_ptr<dds::DataReaderListener>> listeners_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, dds::Topic*> topics_;
};

// Waits until every writer has a matched reader (then kSettle); false after kMatchTimeout.
bool WaitMatched(const std::vector<dds::DataWriter*>& writers, dds::DataReader* reader) {
  const auto deadline = Clock::now() + kMatchTimeout;
  for (;;) {
    bool all = true;
    for (dds::DataWriter* writer : writers) {
      dds::PublicationMatchedStatus status;
      writer->get_publication_matched_status(status);
      if (status.current_count == 0) {
        all = false;
        if (Clock::now() > deadline) {
          std::fprintf(stderr, "error: nobody subscribes to %s within %lld s\n",
                       writer->get_topic()->get_name().c_str(),
                       static_cast<long long>(kMatchTimeout.count()));
          return false;
        }
      }
    }
    if (reader) {
      dds::SubscriptionMatchedStatus status;
      reader->get_subscription_matched_status(status);
      if (status.current_count == 0) {
        all = false;
        if (Clock::now() > deadline) {
          std::fprintf(stderr, "error: nobody publishes %s within %lld s\n",
                       reader->get_topicdescription()->get_name().c_str(),
                       static_cast<long long>(kMatchTimeout.count()));
          return false;
        }
      }
    }
    if (all) break;
    std::this_thread::sleep_for(kPoll);
  }
  std::this_thread::sleep_for(kSettle);
  return true;
}

// One CSV row; numbers in std::to_chars's shortest round-trip form (inf, -inf, nan), so that
// floats compare bit for bit.
class Row {
 public:
  template <class T>
  Row& operator<<(const T& value) {
    if (!line_.empty()) line_ += ',';
    if constexpr (std::is_same_v<T, bool>) {
      line_ += value ? '1' : '0';
    } else if constexpr (std::is_arithmetic_v<T>) {
      char buffer[64];
      line_.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
    } else {
      line_ += value;
    }
    return *this;
  }
  // Writes the row and flushes: a test may read the file while the peer runs.
  void WriteTo(std::ofstream& file) const { file << line_ << '\n' << std::flush; }

 private:
  std::string line_;
};

Row Stamped(int64_t recv_ns, const Header& header) {
  Row row;
  row << recv_ns << header.stamp.sec << header.stamp.nanosec << header.frame_id;
  return row;
}

std::ofstream OpenOut(const std::filesystem::path& path, const char* header) {
  std::ofstream file(path, std::ios::trunc);
  if (!file) throw std::runtime_error("cannot write " + path.string());
  if (header) file << header << '\n' << std::flush;
  return file;
}

struct Common {
  uint32_t domain = 0;
  std::string profile;
  std::string out = ".";
};

struct ListenOptions {
  std::string scan_topic = "rt/tofguard/scan";
  std::string points_topic = "rt/tofguard/points";
  std::string speed_limit_topic = "rt/speed_limit";
  std::string diagnostics_topic = "rt/diagnostics";
  // tofguard's inputs as this node sees them on the same bus: the laser's scans (stamps and
  // ranges) and the cameras' images (stamps and arrival times).
  std::string laser_in_topic = "rt/scan";  // "" = not recorded
  std::vector<std::string> input_cameras;  // camera names, none by default
  std::string camera_topics = "rt/{name}";
  uint64_t scans = 0;
  double timeout_s = 60.0;
  std::string until_file;
};

std::string CameraTopic(const std::string& pattern, const std::string& name) {
  std::string topic = pattern;
  const size_t at = topic.find("{name}");
  if (at != std::string::npos) topic.replace(at, 6, name);
  return topic;
}

int Listen(const Common& common, const ListenOptions& options) {
  const std::filesystem::path out(common.out);
  std::ofstream scan_csv = OpenOut(out / "scan.csv",
                                   "recv_ns,stamp_sec,stamp_nanosec,frame_id,angle_min,angle_max,"
                                   "angle_increment,time_increment,scan_time,range_min,range_max,"
                                   "ranges_count,intensities_count,ranges...");
  std::ofstream points_csv = OpenOut(out / "points.csv",
                                     "recv_ns,stamp_sec,stamp_nanosec,frame_id,height,width,"
                                     "point_step,row_step,is_bigendian,is_dense,fields,data_bytes");
  std::ofstream speed_csv = OpenOut(
      out / "speed_limit.csv", "recv_ns,stamp_sec,stamp_nanosec,frame_id,percentage,speed_limit");
  std::ofstream diagnostics_jsonl = OpenOut(out / "diagnostics.jsonl", nullptr);
  std::ofstream laser_in_csv;
  if (!options.laser_in_topic.empty()) {
    laser_in_csv = OpenOut(out / "laser_in.csv",
                           "recv_ns,stamp_sec,stamp_nanosec,frame_id,range_min,range_max,"
                           "ranges_count,ranges...");
  }
  std::ofstream camera_in_csv;
  if (!options.input_cameras.empty()) {
    camera_in_csv =
        OpenOut(out / "camera_in.csv", "recv_ns,stamp_sec,stamp_nanosec,frame_id,topic");
  }

  // Written from Fast DDS's threads, read by this one.
  std::mutex mutex;
  std::condition_variable changed;
  uint64_t scans = 0, clouds = 0, invalid_clouds = 0, limits = 0, diagnostics = 0;

  auto node = std::make_unique<Node>(common.domain, common.profile);
  node->Reader<LaserScan>(options.scan_topic, false, 5, [&](const LaserScan& m, int64_t recv_ns) {
    Row row = Stamped(recv_ns, m.header);
    row << m.angle_min << m.angle_max << m.angle_increment << m.time_increment << m.scan_time
        << m.range_min << m.range_max << m.ranges.size() << m.intensities.size();
    for (float range : m.ranges) row << range;
    std::lock_guard lock(mutex);
    row.WriteTo(scan_csv);
    ++scans;
    changed.notify_all();
  });
  node->Reader<PointCloud2>(
      options.points_topic, false, 5, [&](const PointCloud2& m, int64_t recv_ns) {
        std::string fields;
        for (const PointField& f : m.fields) {
          if (!fields.empty()) fields += ';';
          fields += f.name + ':' + std::to_string(f.offset) + ':' + std::to_string(f.datatype) +
                    ':' + std::to_string(f.count);
        }
        Row row = Stamped(recv_ns, m.header);
        row << m.height << m.width << m.point_step << m.row_step << m.is_bigendian << m.is_dense
            << fields << m.data.size();
        const bool valid = m.data.size() == uint64_t{m.row_step} * m.height &&
                           uint64_t{m.row_step} == uint64_t{m.point_step} * m.width;
        std::lock_guard lock(mutex);
        row.WriteTo(points_csv);
        ++clouds;
        if (!valid) ++invalid_clouds;
      });
  node->Reader<SpeedLimit>(options.speed_limit_topic, true, 10,
                           [&](const SpeedLimit& m, int64_t recv_ns) {
                             Row row = Stamped(recv_ns, m.header);
                             row << m.percentage << m.speed_limit;
                             std::lock_guard lock(mutex);
                             row.WriteTo(speed_csv);
                             ++limits;
                           });
  node->Reader<DiagnosticArray>(
      options.diagnostics_topic, false, 5, [&](const DiagnosticArray& m, int64_t recv_ns) {
        nlohmann::ordered_json line = {{"recv_ns", recv_ns},
                                       {"stamp_sec", m.header.stamp.sec},
                                       {"stamp_nanosec", m.header.stamp.nanosec},
                                       {"frame_id", m.header.frame_id},
                                       {"status", nlohmann::ordered_json::array()}};
        for (const DiagnosticStatus& s : m.status) {
          nlohmann::ordered_json values = nlohmann::ordered_json::object();
          for (const KeyValue& kv : s.values) values[kv.key] = kv.value;
          line["status"].push_back({{"level", int{s.level}},
                                    {"name", s.name},
                                    {"message", s.message},
                                    {"hardware_id", s.hardware_id},
                                    {"values", values}});
        }
        const std::string text =
            line.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
        std::lock_guard lock(mutex);
        diagnostics_jsonl << text << '\n' << std::flush;
        ++diagnostics;
      });

  if (!options.laser_in_topic.empty()) {
    node->Reader<LaserScan>(options.laser_in_topic, false, 5,
                            [&](const LaserScan& m, int64_t recv_ns) {
                              Row row = Stamped(recv_ns, m.header);
                              row << m.range_min << m.range_max << m.ranges.size();
                              for (float range : m.ranges) row << range;
                              std::lock_guard lock(mutex);
                              row.WriteTo(laser_in_csv);
                            });
  }
  for (const std::string& camera : options.input_cameras) {
    const std::string base = CameraTopic(options.camera_topics, camera);
    for (const char* stream :
         {"/depth/image_raw", "/amplitude/image_raw", "/intensity/image_raw"}) {
      const std::string topic = base + stream;
      node->Reader<Image>(topic, false, 5, [&, topic](const Image& m, int64_t recv_ns) {
        Row row = Stamped(recv_ns, m.header);
        row << topic;
        std::lock_guard lock(mutex);
        row.WriteTo(camera_in_csv);
      });
    }
  }

  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(options.timeout_s));
  bool timed_out = false;
  {
    std::unique_lock lock(mutex);
    while (!g_stop && !(options.scans > 0 && scans >= options.scans)) {
      if (!options.until_file.empty() && std::filesystem::exists(options.until_file)) break;
      if (options.timeout_s > 0 && Clock::now() >= deadline) {
        timed_out = true;
        break;
      }
      changed.wait_for(lock, std::chrono::milliseconds(100));
    }
  }
  node.reset();  // no more callbacks
  points_csv << "# invalid_clouds " << invalid_clouds << '\n' << std::flush;
  std::printf(
      "listen: %llu scans, %llu clouds (%llu invalid), %llu speed limits, %llu diagnostics\n",
      static_cast<unsigned long long>(scans), static_cast<unsigned long long>(clouds),
      static_cast<unsigned long long>(invalid_clouds), static_cast<unsigned long long>(limits),
      static_cast<unsigned long long>(diagnostics));
  if (timed_out && options.scans > 0) {
    std::fprintf(stderr, "error: %llu of %llu scans received on %s within %g s\n",
                 static_cast<unsigned long long>(scans),
                 static_cast<unsigned long long>(options.scans), options.scan_topic.c_str(),
                 options.timeout_s);
    return kExitTooFewScans;
  }
  return 0;
}

// --- latency: the README's table from a `listen --input-cameras` recording and run.json ----

struct LatencyOptions {
  std::string run_json;
  double window_ms = -1.0;  // < 0: from run.json
};

// The rows of a CSV file written by `listen`, without its header.
std::vector<std::vector<std::string>> ReadRows(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> row;
    size_t from = 0;
    for (size_t at; (at = line.find(',', from)) != std::string::npos; from = at + 1) {
      row.push_back(line.substr(from, at - from));
    }
    row.push_back(line.substr(from));
    rows.push_back(std::move(row));
  }
  return rows;
}

int64_t ToInt(const std::string& s) {
  int64_t v = 0;
  std::from_chars(s.data(), s.data() + s.size(), v);
  return v;
}

// recv_ns and the stamp of a row written by Stamped().
int64_t RowStampNs(const std::vector<std::string>& row) {
  return ToInt(row.at(1)) * 1'000'000'000 + ToInt(row.at(2));
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t rank = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<size_t>(rank, 1, v.size()) - 1];
}

// For each scan the Fast DDS node received (stamp S, received at R): the inputs the cycle used
// are the laser scan stamped S and, per camera, the newest frame (all three images) that had
// arrived when the cycle ticked. The tick is not on the bus; it lies within `window` before R
// (run.json's engine_latency max, tick to scan out, plus 1 ms for the sinks and DDS). A frame
// that arrived before R - window was there at the tick; one that arrived inside the window is
// taken as not used (the conservative reading: older inputs, a longer latency), and such scans
// are counted. (a) is R minus the oldest stamp used, (b) R minus the newest arrival used.
int Latency(const Common& common, const LatencyOptions& options) {
  const std::filesystem::path out(common.out);
  nlohmann::json run;
  if (!options.run_json.empty()) {
    std::ifstream in(options.run_json);
    if (!in) throw std::runtime_error("cannot read " + options.run_json);
    run = nlohmann::json::parse(in);
  }
  double window_ms = options.window_ms;
  if (window_ms < 0) {
    if (!run.contains("engine_latency_ms")) {
      throw std::runtime_error("--window-ms or --run-json with engine_latency_ms needed");
    }
    window_ms = run["engine_latency_ms"]["max"].get<double>() + 1.0;
  }
  const auto window_ns = static_cast<int64_t>(window_ms * 1e6);

  std::map<int64_t, int64_t> laser_arrival;  // stamp -> recv
  for (const auto& row : ReadRows(out / "laser_in.csv")) {
    laser_arrival.emplace(RowStampNs(row), ToInt(row[0]));
  }
  // Per camera (frame_id): stamp -> arrival of its last image, and how many images came.
  std::map<std::string, std::map<int64_t, std::pair<int64_t, int>>> images;
  for (const auto& row : ReadRows(out / "camera_in.csv")) {
    auto& frame = images[row.at(3)][RowStampNs(row)];
    frame.first = std::max(frame.first, ToInt(row[0]));
    ++frame.second;
  }
  // Per camera, its whole frames by arrival: (arrival, stamp).
  std::vector<std::vector<std::pair<int64_t, int64_t>>> frames;
  for (const auto& [camera, stamps] : images) {
    frames.emplace_back();
    for (const auto& [stamp, arrival] : stamps) {
      if (arrival.second == 3) frames.back().emplace_back(arrival.first, stamp);
    }
    std::sort(frames.back().begin(), frames.back().end());
  }
  if (frames.empty()) throw std::runtime_error("no camera images in camera_in.csv");

  std::vector<double> oldest_ms, newest_ms, laser_stamp_ms, laser_arrival_ms;
  uint64_t scans = 0, unmatched = 0, in_window = 0;
  for (const auto& row : ReadRows(out / "scan.csv")) {
    ++scans;
    const int64_t recv = ToInt(row.at(0));
    const int64_t stamp = RowStampNs(row);
    const auto laser = laser_arrival.find(stamp);
    if (laser == laser_arrival.end() || laser->second > recv) {
      ++unmatched;  // a blocked scan (stamped at the cycle), or its laser scan was not seen
      continue;
    }
    int64_t oldest = stamp, newest = laser->second;
    bool ambiguous = false, complete = true;
    for (const auto& camera : frames) {
      // The newest frame that arrived before R - window.
      auto after = std::upper_bound(camera.begin(), camera.end(),
                                    std::make_pair(recv - window_ns, INT64_MAX));
      if (after == camera.begin()) {
        complete = false;
        break;
      }
      const auto used = std::prev(after);
      ambiguous = ambiguous || (after != camera.end() && after->first <= recv);
      oldest = std::min(oldest, used->second);
      newest = std::max(newest, used->first);
    }
    if (!complete) {
      ++unmatched;
      continue;
    }
    in_window += ambiguous;
    oldest_ms.push_back((recv - oldest) * 1e-6);
    newest_ms.push_back((recv - newest) * 1e-6);
    laser_stamp_ms.push_back((recv - stamp) * 1e-6);
    laser_arrival_ms.push_back((recv - laser->second) * 1e-6);
  }
  std::printf(
      "latency: %llu scans received, %zu with their inputs seen on the bus (%llu not: "
      "blocked or before the first frames); window %.2f ms, %llu scans with a frame "
      "arriving inside it (taken as not used)\n",
      static_cast<unsigned long long>(scans), oldest_ms.size(),
      static_cast<unsigned long long>(unmatched), window_ms,
      static_cast<unsigned long long>(in_window));
  auto line = [](const char* what, const std::vector<double>& v) {
    std::printf("  %-58s p50 %7.1f ms  p99 %7.1f ms  max %7.1f ms\n", what, Percentile(v, 0.5),
                Percentile(v, 0.99), Percentile(v, 1.0));
  };
  line("(a) oldest input's stamp to scan received", oldest_ms);
  line("(b) newest input's arrival to scan received", newest_ms);
  line("    laser stamp to scan received", laser_stamp_ms);
  line("    laser arrival to scan received", laser_arrival_ms);
  if (run.contains("latency_ms")) {
    const auto& l = run["latency_ms"];
    const auto& e = run["engine_latency_ms"];
    std::printf("  tofguard's own latency, oldest input to scan out: p50 %.1f ms  p99 %.1f ms\n",
                l["p50"].get<double>(), l["p99"].get<double>());
    std::printf("  tofguard's tick to scan out: p50 %.2f ms  p99 %.2f ms  max %.2f ms\n",
                e["p50"].get<double>(), e["p99"].get<double>(), e["max"].get<double>());
  }
  if (run.contains("cpu_ms_per_cycle")) {
    std::printf("  CPU %.2f ms per cycle", run["cpu_ms_per_cycle"].get<double>());
    if (run.contains("allocations_per_cycle")) {
      std::printf(", %.1f allocations per cycle", run["allocations_per_cycle"].get<double>());
    }
    std::printf(" (%llu cycles)\n", static_cast<unsigned long long>(run["cycles"].get<uint64_t>()));
  }
  return oldest_ms.empty() ? kExitError : 0;
}

// The corruptions of `publish --fault`, for tofguard's bad-input tests.
enum class Fault {
  kNone,
  kWrongEncoding,  // depth as rgb8, 3 bytes per pixel
  kSizeMismatch,   // depth image one column narrower than its CameraInfo
  kTruncated,      // depth data one row short of step * height
  kNanFlood,       // every depth pixel NaN
  kInfFlood,       // every depth pixel +inf ("too far", REP 118)
  kFutureStamp,    // stamps 10 s ahead
  kFrameId,        // camera frame_id "wrong_frame"
  kBurst,          // sets at 10x the rate (and 1/10 of the laser delay)
  kBigEndian,      // images big-endian (is_bigendian = 1, bytes swapped)
};

const std::map<std::string, Fault> kFaults = {
    {"none", Fault::kNone},
    {"wrong_encoding", Fault::kWrongEncoding},
    {"size_mismatch", Fault::kSizeMismatch},
    {"truncated", Fault::kTruncated},
    {"nan_flood", Fault::kNanFlood},
    {"inf_flood", Fault::kInfFlood},
    {"future_stamp", Fault::kFutureStamp},
    {"frame_id", Fault::kFrameId},
    {"burst", Fault::kBurst},
    {"big_endian", Fault::kBigEndian},
};

struct PublishOptions {
  std::string recording;
  uint64_t cycles = 0;  // 0 = all
  std::string encoding = "32FC1";
  // Passes over the sets, each DEPTH/AMPLITUDE/INTENSITY encodings; "" = one pass, --encoding
  // for depth and 32FC1 for the others.
  std::string passes;
  std::string distortion;   // CameraInfo D: k1,k2,p1,p2,k3; "" = none
  std::string laser_beams;  // BEAM=RANGE,... set in every laser scan; "" = as recorded
  double laser_delay_ms = 20.0;
  int repeat = 3;
  double step_timeout_s = 5.0;
  double rate_hz = 0.0;  // 0 = the recording's
  std::string fault = "none";
  std::string camera_topics = "rt/{name}";  // {name}: the camera's config name
  std::string laser_topic = "rt/scan";
  std::string odom_topic = "rt/odom";  // "" = no odometry
  std::string scan_topic = "rt/tofguard/scan";
};

static_assert(std::endian::native == std::endian::little, "images are written little-endian");

// The encodings of `--passes`: 32FC1 (floats as recorded), 32FC1q (floats holding exactly what
// a 16-bit image of them decodes to in tofguard: the 32FC1 equivalent of 16UC1 and mono16),
// 16UC1 and mono16 (distance in millimetres, amplitude and intensity in counts, rounded).
const std::vector<std::string> kEncodings = {"32FC1", "32FC1q", "16UC1", "mono16"};

bool Is16Bit(const std::string& encoding) { return encoding == "16UC1" || encoding == "mono16"; }

// A pixel as 16 bits: distance in millimetres, amplitude and intensity in counts, rounded; 0
// for no reading or a value 16 bits cannot hold.
uint16_t To16(float value, bool distance) {
  const float x = std::round(distance ? value * 1000.0f : value);
  return x >= 0.0f && x <= 65535.0f ? static_cast<uint16_t>(x) : 0;
}

// What tofguard decodes a 16-bit pixel to (hw/ros2/ros2_sensors.cpp): millimetres * 0.001f,
// 0 = no reading; counts as they are.
float From16(uint16_t raw, bool distance) {
  return distance ? (raw == 0 ? kNaN : raw * 0.001f) : static_cast<float>(raw);
}

// `image` (rows x cols) as a ROS image of `encoding` (one of kEncodings); `distance`: the
// pixels are metres (else amplitude or intensity counts).
Image ToImage(const Header& header, const cv::Mat_<float>& image, const std::string& encoding,
              bool distance) {
  Image out;
  out.header = header;
  out.height = static_cast<uint32_t>(image.rows);
  out.width = static_cast<uint32_t>(image.cols);
  out.encoding = encoding == "32FC1q" ? "32FC1" : encoding;
  const bool two_bytes = Is16Bit(encoding);
  out.step = out.width * (two_bytes ? 2 : 4);
  out.data.resize(size_t{out.step} * out.height);
  uint8_t* dst = out.data.data();
  for (int r = 0; r < image.rows; ++r) {
    const float* row = image[r];
    if (encoding == "32FC1") {
      std::memcpy(dst, row, out.step);
    } else {
      for (int c = 0; c < image.cols; ++c) {
        const uint16_t value = To16(row[c], distance);
        if (two_bytes) {
          std::memcpy(dst + 2 * c, &value, 2);
        } else {
          const float decoded = From16(value, distance);
          std::memcpy(dst + 4 * c, &decoded, 4);
        }
      }
    }
    dst += out.step;
  }
  return out;
}

void SwapBytes(Image* image) {
  const size_t size = Is16Bit(image->encoding) ? 2 : 4;
  for (size_t i = 0; i + size <= image->data.size(); i += size) {
    std::reverse(image->data.begin() + i, image->data.begin() + i + size);
  }
  image->is_bigendian = 1;
}

CameraInfo MakeCameraInfo(const Header& header, const CameraIntrinsics& in,
                          const std::vector<double>& d) {
  CameraInfo info;
  info.header = header;
  info.width = static_cast<uint32_t>(in.width);
  info.height = static_cast<uint32_t>(in.height);
  const double fx = in.fx(), fy = in.fy();
  const double cx = (in.width - 1) / 2.0, cy = (in.height - 1) / 2.0;
  info.distortion_model = "plumb_bob";
  info.d = d;
  info.k = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
  info.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.p = {fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0};
  return info;
}

// The depth image of `distance`, with `fault`'s corruption if it has one for depth.
Image DepthImage(const Header& header, const cv::Mat_<float>& distance, const std::string& encoding,
                 Fault fault) {
  switch (fault) {
    case Fault::kWrongEncoding: {
      Image image = ToImage(header, distance, encoding, true);
      image.encoding = "rgb8";
      image.step = 3 * image.width;
      image.data.assign(size_t{image.step} * image.height, 0);
      return image;
    }
    case Fault::kSizeMismatch:
      return ToImage(header, distance.colRange(0, distance.cols - 1), encoding, true);
    case Fault::kTruncated: {
      Image image = ToImage(header, distance, encoding, true);
      image.data.resize(image.data.size() - image.step);
      return image;
    }
    case Fault::kNanFlood:
      return ToImage(header, cv::Mat_<float>(distance.size(), kNaN), encoding, true);
    case Fault::kInfFlood:
      return ToImage(header, cv::Mat_<float>(distance.size(), kInf), encoding, true);
    default:
      return ToImage(header, distance, encoding, true);
  }
}

void Write(dds::DataWriter* writer, void* sample) {
  if (!writer->write(sample)) {
    throw std::runtime_error("cannot write on " + writer->get_topic()->get_name());
  }
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  if (text.empty()) return parts;
  size_t from = 0;
  for (size_t at; (at = text.find(separator, from)) != std::string::npos; from = at + 1) {
    parts.push_back(text.substr(from, at - from));
  }
  parts.push_back(text.substr(from));
  return parts;
}

// A number as strtod reads it ("inf", "-inf", "nan" included), the whole text.
double ParseNumber(const std::string& text, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') throw std::runtime_error(what + ": not a number: " + text);
  return v;
}

struct Pass {
  std::string depth, amplitude, intensity;
};

std::vector<Pass> ParsePasses(const PublishOptions& options) {
  if (options.passes.empty()) return {{options.encoding, "32FC1", "32FC1"}};
  std::vector<Pass> passes;
  for (const std::string& text : Split(options.passes, ',')) {
    const std::vector<std::string> e = Split(text, '/');
    for (const std::string& encoding : e) {
      if (std::find(kEncodings.begin(), kEncodings.end(), encoding) == kEncodings.end()) {
        throw std::runtime_error("--passes: unknown encoding '" + encoding + "'");
      }
    }
    if (e.size() != 3) throw std::runtime_error("--passes: DEPTH/AMPLITUDE/INTENSITY: " + text);
    passes.push_back({e[0], e[1], e[2]});
  }
  return passes;
}

int Publish(const Common& common, const PublishOptions& options) {
  const Fault fault = kFaults.at(options.fault);
  const bool lockstep = options.repeat > 0 && fault == Fault::kNone;
  const std::vector<Pass> passes = ParsePasses(options);
  std::vector<double> distortion;
  for (const std::string& k : Split(options.distortion, ',')) {
    distortion.push_back(ParseNumber(k, "--distortion"));
  }
  if (!distortion.empty() && distortion.size() != 5) {
    throw std::runtime_error("--distortion: k1,k2,p1,p2,k3");
  }
  if (distortion.empty()) distortion.assign(5, 0.0);
  std::vector<std::pair<size_t, float>> laser_beams;
  for (const std::string& edit : Split(options.laser_beams, ',')) {
    const size_t at = edit.find('=');
    if (at == std::string::npos) throw std::runtime_error("--laser-beams: BEAM=RANGE: " + edit);
    laser_beams.emplace_back(static_cast<size_t>(ParseNumber(edit.substr(0, at), "--laser-beams")),
                             static_cast<float>(ParseNumber(edit.substr(at + 1), "--laser-beams")));
  }
  auto replay = robot::OpenReplay(options.recording);
  const engine::RobotConfig& config = replay->config;
  for (const auto& [beam, range] : laser_beams) {
    if (beam >= static_cast<size_t>(config.laser.beams)) {
      throw std::runtime_error("--laser-beams: no beam " + std::to_string(beam));
    }
  }
  const hw::TriggerChain chain(config.trigger, config.rate_hz, engine::IntegrationTimes(config));
  const uint64_t sets =
      options.cycles > 0 ? std::min<uint64_t>(options.cycles, replay->cycles()) : replay->cycles();
  // A burst runs the whole set 10x faster, the laser's delay included.
  const double speedup = fault == Fault::kBurst ? 10.0 : 1.0;
  const double rate_hz = (options.rate_hz > 0 ? options.rate_hz : config.rate_hz) * speedup;
  const auto laser_delay =
      std::chrono::duration<double, std::milli>(options.laser_delay_ms / speedup);

  const std::filesystem::path out(common.out);
  std::ofstream published = OpenOut(out / "published.csv", "k,stamp_sec,stamp_nanosec,pass");
  // Lockstep: tofguard's scans stamped with the current set's stamp, counted and written into
  // scans.csv from Fast DDS's thread (declared before the node, which stops its callbacks when
  // destroyed).
  std::ofstream scans_csv;
  if (lockstep) {
    scans_csv = OpenOut(out / "scans.csv",
                        "pass,k,recv_ns,stamp_sec,stamp_nanosec,range_min,range_max,ranges...");
  }
  std::mutex mutex;
  std::condition_variable answered;
  Time awaited;
  size_t awaited_pass = 0;
  uint64_t awaited_k = 0;
  int answers = 0;
  Node node(common.domain, common.profile);

  struct CameraWriters {
    dds::DataWriter *info, *depth, *amplitude, *intensity;
  };
  std::vector<CameraWriters> cameras;
  std::vector<dds::DataWriter*> writers;
  for (const CameraConfig& camera : config.cameras) {
    const std::string base = CameraTopic(options.camera_topics, camera.name);
    cameras.push_back({node.Writer<CameraInfo>(base + "/depth/camera_info"),
                       node.Writer<Image>(base + "/depth/image_raw"),
                       node.Writer<Image>(base + "/amplitude/image_raw"),
                       node.Writer<Image>(base + "/intensity/image_raw")});
    writers.insert(writers.end(), {cameras.back().info, cameras.back().depth,
                                   cameras.back().amplitude, cameras.back().intensity});
  }
  dds::DataWriter* laser = node.Writer<LaserScan>(options.laser_topic);
  writers.push_back(laser);
  dds::DataWriter* odom = nullptr;
  if (!options.odom_topic.empty())
    writers.push_back(odom = node.Writer<Odometry>(options.odom_topic));

  if (lockstep) {
    node.Reader<LaserScan>(options.scan_topic, false, 5, [&](const LaserScan& m, int64_t recv_ns) {
      std::lock_guard lock(mutex);
      if (m.header.stamp == awaited) {
        ++answers;
        Row row;
        row << awaited_pass << awaited_k << recv_ns << m.header.stamp.sec << m.header.stamp.nanosec
            << m.range_min << m.range_max;
        for (float range : m.ranges) row << range;
        row.WriteTo(scans_csv);
      }
      answered.notify_all();
    });
  }
  // tofguard publishes its scan only once it has our CameraInfo and a scan: the lockstep waits
  // for that, not the start.
  if (!WaitMatched(writers, nullptr)) return kExitError;

  TofFrame frame;
  tofguard::LaserScan scan;
  uint64_t done = 0, missing_frames = 0, missing_scans = 0;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  auto next = Clock::now();
  for (size_t pass = 0; pass < passes.size() && !g_stop; ++pass) {
    const Pass& encodings = passes[pass];
    for (uint64_t k = 0; k < sets && !g_stop; ++k) {
      const hw::CycleTiming timing = chain.Timing(replay->index->SensorCycle(k));
      const int64_t stamp_ns = SystemNs() + (fault == Fault::kFutureStamp ? 10'000'000'000 : 0);
      const Time stamp = ToTime(stamp_ns);
      {
        std::lock_guard lock(mutex);
        awaited = stamp;
        awaited_pass = pass;
        awaited_k = k;
        answers = 0;
      }
      for (size_t i = 0; i < cameras.size(); ++i) {
        const CameraConfig& camera = config.cameras[i];
        if (!replay->cameras[i]->Acquire(k, timing.camera[i], &frame)) {
          ++missing_frames;
          continue;
        }
        const Header header{
            stamp, fault == Fault::kFrameId ? "wrong_frame" : camera.name + "_optical_frame"};
        CameraInfo info = MakeCameraInfo(header, camera.intrinsics, distortion);
        Image depth = DepthImage(header, frame.distance_m, encodings.depth, fault);
        Image amplitude = ToImage(header, frame.amplitude, encodings.amplitude, false);
        Image intensity = ToImage(header, frame.intensity, encodings.intensity, false);
        if (fault == Fault::kBigEndian) {
          for (Image* image : {&depth, &amplitude, &intensity}) SwapBytes(image);
        }
        Write(cameras[i].info, &info);
        Write(cameras[i].depth, &depth);
        Write(cameras[i].amplitude, &amplitude);
        Write(cameras[i].intensity, &intensity);
      }

      std::this_thread::sleep_for(laser_delay);
      if (replay->laser->Acquire(k, timing.laser_stamp_ns, &scan)) {
        const LaserConfig& lc = config.laser;
        LaserScan m;
        m.header = {stamp, lc.name};
        m.angle_min = static_cast<float>(lc.first_angle_rad);
        m.angle_increment = static_cast<float>(lc.angle_step_rad);
        m.angle_max = static_cast<float>(lc.first_angle_rad + (lc.beams - 1) * lc.angle_step_rad);
        m.scan_time = static_cast<float>(1.0 / config.rate_hz);
        m.range_max = static_cast<float>(lc.max_range_m);
        m.ranges = scan.ranges_m;
        for (const auto& [beam, range] : laser_beams) m.ranges[beam] = range;
        Write(laser, &m);
      } else {
        ++missing_scans;
      }
      if (odom) {
        Odometry m;
        m.header = {stamp, "odom"};
        m.child_frame_id = "base_link";
        Write(odom, &m);
      }
      Row row;
      row << k << stamp.sec << stamp.nanosec << pass;
      row.WriteTo(published);
      ++done;

      if (lockstep) {
        std::unique_lock lock(mutex);
        const auto deadline =
            Clock::now() + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(options.step_timeout_s));
        while (!g_stop && answers < options.repeat) {
          if (Clock::now() >= deadline) {
            std::fprintf(stderr,
                         "error: pass %zu, set %llu: %d of %d scans stamped %d.%09u on %s "
                         "within %g s\n",
                         pass, static_cast<unsigned long long>(k), answers, options.repeat,
                         stamp.sec, stamp.nanosec, options.scan_topic.c_str(),
                         options.step_timeout_s);
            return kExitStepTimeout;
          }
          answered.wait_for(lock, kPoll);
        }
      } else {
        next += period;
        SleepUntil(next);
      }
    }
  }
  std::printf(
      "publish: %llu of %llu sets published (fault %s, %llu camera frames and %llu scans "
      "missing in the recording)\n",
      static_cast<unsigned long long>(done), static_cast<unsigned long long>(sets * passes.size()),
      options.fault.c_str(), static_cast<unsigned long long>(missing_frames),
      static_cast<unsigned long long>(missing_scans));
  return 0;
}

}  // namespace
}  // namespace tofguard::peer

int main(int argc, char** argv) {
  using namespace tofguard::peer;
  CLI::App cli{
      "tofguard_fastdds_peer: a ROS 2-style node on Fast DDS for tofguard's interop tests"};
  cli.require_subcommand(1);
  cli.fallthrough();
  Common common;
  cli.add_option("--domain", common.domain, "DDS domain id")->capture_default_str();
  cli.add_option("--profile", common.profile,
                 "Fast DDS XML profile file (its default participant profile is used), after "
                 "FASTRTPS_DEFAULT_PROFILES_FILE's");
  cli.add_option("--out", common.out, "Directory for the output files (created if missing)")
      ->capture_default_str();

  ListenOptions listen;
  CLI::App* listen_cmd = cli.add_subcommand(
      "listen", "Record tofguard's scans, clouds, speed limits and diagnostics into --out");
  listen_cmd->add_option("--scan-topic", listen.scan_topic)->capture_default_str();
  listen_cmd->add_option("--points-topic", listen.points_topic)->capture_default_str();
  listen_cmd->add_option("--speed-limit-topic", listen.speed_limit_topic)->capture_default_str();
  listen_cmd->add_option("--diagnostics-topic", listen.diagnostics_topic)->capture_default_str();
  listen_cmd->add_option("--scans", listen.scans, "Stop after N scans (0 = no count)");
  listen_cmd
      ->add_option("--timeout", listen.timeout_s,
                   "Stop after S seconds (0 = never); an error when --scans were not all received")
      ->capture_default_str();
  listen_cmd->add_option("--until-file", listen.until_file, "Stop when this file exists");
  listen_cmd
      ->add_option("--laser-in-topic", listen.laser_in_topic,
                   "tofguard's laser input, recorded into laser_in.csv (\"\" = not recorded)")
      ->capture_default_str();
  listen_cmd
      ->add_option("--input-cameras", listen.input_cameras,
                   "Cameras whose images (depth, amplitude, intensity) are recorded into "
                   "camera_in.csv: stamp and arrival")
      ->delimiter(',');
  listen_cmd
      ->add_option("--camera-topics", listen.camera_topics,
                   "Camera topic prefix of --input-cameras, {name} = the camera's name")
      ->capture_default_str();

  PublishOptions publish;
  CLI::App* publish_cmd = cli.add_subcommand(
      "publish", "Publish a tofguard recording's frames on tofguard's input topics");
  publish_cmd->add_option("--recording", publish.recording, "Recording directory")->required();
  publish_cmd->add_option("--cycles", publish.cycles, "Sets to publish (0 = all)");
  publish_cmd->add_option("--encoding", publish.encoding, "Depth encoding")
      ->check(CLI::IsMember({"32FC1", "16UC1"}))
      ->capture_default_str();
  publish_cmd->add_option(
      "--passes", publish.passes,
      "Publish the sets once per pass, each DEPTH/AMPLITUDE/INTENSITY encodings "
      "(32FC1, 32FC1q: floats holding what 16 bits carry, 16UC1, mono16), passes "
      "separated by commas (default: one pass, --encoding/32FC1/32FC1)");
  publish_cmd->add_option("--distortion", publish.distortion,
                          "CameraInfo D, k1,k2,p1,p2,k3 (default: none)");
  publish_cmd->add_option("--laser-beams", publish.laser_beams,
                          "BEAM=RANGE,...: ranges set in every laser scan (inf, -inf, nan too)");
  publish_cmd->add_option("--laser-delay-ms", publish.laser_delay_ms, "Cameras to laser scan")
      ->capture_default_str();
  publish_cmd
      ->add_option("--repeat", publish.repeat,
                   "Lockstep: after each set wait for R scans stamped with its stamp (0 = paced by "
                   "--rate instead)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  publish_cmd->add_option("--step-timeout", publish.step_timeout_s, "Lockstep wait, seconds")
      ->capture_default_str();
  publish_cmd->add_option("--rate", publish.rate_hz,
                          "Sets per second without lockstep "
                          "(default: the recording's rate)");
  std::vector<std::string> fault_names;
  for (const auto& [name, fault] : kFaults) fault_names.push_back(name);
  publish_cmd
      ->add_option("--fault", publish.fault,
                   "Corrupt every set (no lockstep, paced by --rate; burst: 10x --rate)")
      ->check(CLI::IsMember(fault_names))
      ->capture_default_str();
  publish_cmd
      ->add_option("--camera-topics", publish.camera_topics,
                   "Camera topic prefix, {name} = the camera's name; /depth/image_raw, "
                   "/amplitude/image_raw, /intensity/image_raw, /depth/camera_info follow")
      ->capture_default_str();
  publish_cmd->add_option("--laser-topic", publish.laser_topic)->capture_default_str();
  publish_cmd->add_option("--odom-topic", publish.odom_topic, "Odometry topic, \"\" = none")
      ->capture_default_str();
  publish_cmd->add_option("--scan-topic", publish.scan_topic, "tofguard's scans, for the lockstep")
      ->capture_default_str();

  LatencyOptions latency;
  CLI::App* latency_cmd = cli.add_subcommand(
      "latency",
      "From a `listen --input-cameras` recording in --out and the run's --json: per scan, the "
      "oldest input's stamp and the newest input's arrival to the scan received");
  latency_cmd->add_option("--run-json", latency.run_json, "The run's --json summary")->required();
  latency_cmd->add_option("--window-ms", latency.window_ms,
                          "Before a scan's arrival, where its cycle's tick lies (default: "
                          "run.json's engine_latency max + 1 ms)");

  CLI11_PARSE(cli, argc, argv);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    std::filesystem::create_directories(common.out);
    if (listen_cmd->parsed()) return Listen(common, listen);
    if (latency_cmd->parsed()) return Latency(common, latency);
    return Publish(common, publish);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitError;
  }
}
