// The DDS entities tofguard's ROS 2 I/O is made of, through Cyclone DDS's C API: a participant
// (one per process and domain), and readers and writers of ROS 2 message types on ROS 2 topics
// (hw/ros2_options.h: "rt/" names, ROS 2 QoS). The message types themselves (ros2_messages.idl,
// compiled by idlc) stay inside hw/ros2's sources.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <dds/dds.h>

#include "hw/ros2_options.h"

namespace tofguard::hw::ros2 {

// A DDS participant on `domain_id`. `config` is a Cyclone XML file (or "" for CYCLONEDDS_URI,
// else Cyclone's defaults); a domain another participant of this process created first keeps
// its configuration. Throws std::runtime_error naming the file when Cyclone refuses it.
class Participant {
 public:
  Participant(int domain_id, const std::string& config);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return participant_; }
  int domain_id() const { return domain_id_; }

 private:
  int domain_id_;
  dds_entity_t domain_ = 0;  // ours to delete, 0 when it existed already
  dds_entity_t participant_ = 0;
};

// A reader or writer of one topic; deleting it deletes its topic's reference too.
class Endpoint {
 public:
  enum class Kind { kReader, kWriter };
  // `type` is the idlc descriptor of the message type; `ros_topic` a ROS 2 name. Throws
  // std::runtime_error naming the topic.
  Endpoint(const Participant& participant, const dds_topic_descriptor_t* type,
           const std::string& ros_topic, const Ros2Qos& qos, Kind kind);
  ~Endpoint();
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  dds_entity_t handle() const { return entity_; }
  const std::string& topic() const { return topic_; }  // the DDS name, "rt/..."
  // Matched remote (or local) endpoints: subscriptions for a writer, publications for a reader.
  int matched() const;
  // Waits up to `timeout_s` for at least one match; returns whether there is one.
  bool WaitForMatch(double timeout_s) const;

 private:
  std::string topic_;
  Kind kind_;
  dds_entity_t topic_entity_ = 0;
  dds_entity_t entity_ = 0;
};

}  // namespace tofguard::hw::ros2
