// Vendor-neutral tables: vendor names, QoS profiles, topic types, helpers.
#include <algorithm>
#include <cctype>
#include <thread>
#include <time.h>

#include "kairos/dds/dds.hpp"

namespace kairos::dds {

const char* to_string(Vendor v) {
  switch (v) {
    case Vendor::Cyclone: return "cyclone";
    case Vendor::FastDds: return "fastdds";
  }
  return "?";
}

std::optional<Vendor> parse_vendor(std::string_view name) {
  std::string s(name);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (s == "cyclone" || s == "cyclonedds") return Vendor::Cyclone;
  if (s == "fastdds" || s == "fastrtps" || s == "fast-dds") return Vendor::FastDds;
  return std::nullopt;
}

const char* to_string(QosProfile q) {
  switch (q) {
    case QosProfile::State: return "state";
    case QosProfile::Command: return "command";
    case QosProfile::Plan: return "plan";
    case QosProfile::Swarm: return "swarm";
    case QosProfile::Status: return "status";
    case QosProfile::Stream: return "stream";
  }
  return "?";
}

QosSpec qos_spec(QosProfile q) {
  QosSpec s;
  switch (q) {
    case QosProfile::State:
    case QosProfile::Command:
      s.writer_depth = kRepairDepth;  // reliable, keep-last 1 (writers kRepairDepth), volatile
      break;
    case QosProfile::Plan:
      s.transient_local = true;
      break;
    case QosProfile::Swarm:
      s.reliable = false;
      break;
    case QosProfile::Status:
      s.transient_local = true;
      s.liveliness_lease_ns = 400'000'000;
      s.liveliness_manual = true;
      break;
    case QosProfile::Stream:
      s.keep_all = true;
      s.depth = 0;
      s.max_blocking_ns = 10'000'000'000;
      break;
  }
  return s;
}

const char* type_name(TopicType t) {
  switch (t) {
    case TopicType::VehicleState: return "kairos::msg::VehicleState";
    case TopicType::Command: return "kairos::msg::Command";
    case TopicType::Plan: return "kairos::msg::Plan";
    case TopicType::SwarmState: return "kairos::msg::SwarmState";
    case TopicType::AgentStatus: return "kairos::msg::AgentStatus";
    case TopicType::TargetFix: return "kairos::msg::TargetFix";
  }
  return "?";
}

const char* short_name(TopicType t) {
  switch (t) {
    case TopicType::VehicleState: return "state";
    case TopicType::Command: return "command";
    case TopicType::Plan: return "plan";
    case TopicType::SwarmState: return "swarm";
    case TopicType::AgentStatus: return "status";
    case TopicType::TargetFix: return "target";
  }
  return "?";
}

std::optional<TopicType> parse_topic_type(std::string_view n) {
  for (TopicType t : {TopicType::VehicleState, TopicType::Command, TopicType::Plan, TopicType::SwarmState,
                      TopicType::AgentStatus, TopicType::TargetFix})
    if (n == short_name(t)) return t;
  return std::nullopt;
}

bool wait_until(const std::function<bool()>& pred, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (pred()) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void validate_domain_id(int domain_id) {
  if (domain_id < 0 || domain_id > kMaxDomainId)
    throw Error("invalid DDS domain id " + std::to_string(domain_id) + ": must be 0.." +
                std::to_string(kMaxDomainId));
}

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

}  // namespace kairos::dds
