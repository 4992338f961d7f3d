#include "hw/ros2/dds.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace tofguard::hw::ros2 {

namespace {

std::string Error(const std::string& what, dds_return_t rc) {
  return what + ": " + dds_strretcode(rc);
}

dds_qos_t* MakeQos(const Ros2Qos& q) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos,
                       q.reliability == Ros2Qos::Reliability::kReliable
                           ? DDS_RELIABILITY_RELIABLE
                           : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(qos, q.durability == Ros2Qos::Durability::kTransientLocal
                               ? DDS_DURABILITY_TRANSIENT_LOCAL
                               : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, q.depth);
  return qos;
}

}  // namespace

Participant::Participant(int domain_id, const std::string& config) : domain_id_(domain_id) {
  // A file name (not inline XML) that does not open: say where it was looked for, which
  // Cyclone's "can't open configuration file" does not.
  if (!config.empty() && config.front() != '<' && !std::ifstream(config)) {
    throw std::runtime_error("DDS configuration '" + config + "': cannot open it (a relative " +
                             "path is taken from the working directory, " +
                             std::filesystem::current_path().string() + ")");
  }
  if (!config.empty()) {
    const dds_entity_t domain =
        dds_create_domain(static_cast<dds_domainid_t>(domain_id), config.c_str());
    if (domain > 0) {
      domain_ = domain;
    } else if (domain != DDS_RETCODE_PRECONDITION_NOT_MET) {  // not: exists already
      throw std::runtime_error(Error("DDS configuration " + config, domain));
    }
  }
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain_id), nullptr, nullptr);
  if (participant_ < 0) {
    const dds_return_t rc = participant_;
    if (domain_ > 0) dds_delete(domain_);
    throw std::runtime_error(Error("DDS participant on domain " + std::to_string(domain_id), rc));
  }
}

Participant::~Participant() {
  dds_delete(participant_);
  if (domain_ > 0) dds_delete(domain_);
}

Endpoint::Endpoint(const Participant& participant, const dds_topic_descriptor_t* type,
                   const std::string& ros_topic, const Ros2Qos& qos, Kind kind)
    : topic_(DdsTopicName(ros_topic)), kind_(kind) {
  if (topic_.empty()) throw std::runtime_error("not a ROS 2 topic name: '" + ros_topic + "'");
  topic_entity_ = dds_create_topic(participant.handle(), type, topic_.c_str(), nullptr, nullptr);
  if (topic_entity_ < 0) throw std::runtime_error(Error("DDS topic " + topic_, topic_entity_));
  dds_qos_t* q = MakeQos(qos);
  entity_ = kind == Kind::kReader
                ? dds_create_reader(participant.handle(), topic_entity_, q, nullptr)
                : dds_create_writer(participant.handle(), topic_entity_, q, nullptr);
  dds_delete_qos(q);
  if (entity_ < 0) {
    const dds_return_t rc = entity_;
    dds_delete(topic_entity_);
    throw std::runtime_error(Error("DDS endpoint on " + topic_, rc));
  }
}

Endpoint::~Endpoint() {
  dds_delete(entity_);
  dds_delete(topic_entity_);
}

int Endpoint::matched() const {
  if (kind_ == Kind::kWriter) {
    dds_publication_matched_status_t s;
    if (dds_get_publication_matched_status(entity_, &s) != DDS_RETCODE_OK) return 0;
    return static_cast<int>(s.current_count);
  }
  dds_subscription_matched_status_t s;
  if (dds_get_subscription_matched_status(entity_, &s) != DDS_RETCODE_OK) return 0;
  return static_cast<int>(s.current_count);
}

bool Endpoint::WaitForMatch(double timeout_s) const {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (matched() == 0) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace tofguard::hw::ros2
