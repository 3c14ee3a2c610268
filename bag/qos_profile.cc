#include "bag/qos_profile.h"

#include <yaml-cpp/yaml.h>

namespace evoloop::bag {
namespace {

void EmitDuration(YAML::Emitter& out, const char* key, const RosDuration& d) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "sec" << YAML::Value << d.sec;
  out << YAML::Key << "nsec" << YAML::Value << d.nsec;
  out << YAML::EndMap;
}

template <class T>
T Get(const YAML::Node& node, const char* key, T fallback) {
  const YAML::Node value = node[key];
  return value && value.IsScalar() ? value.as<T>() : fallback;
}

RosDuration GetDuration(const YAML::Node& node, const char* key) {
  RosDuration d;
  const YAML::Node value = node[key];
  if (value && value.IsMap()) {
    d.sec = Get<int64_t>(value, "sec", 0);
    d.nsec = Get<int64_t>(value, "nsec", 0);
  }
  return d;
}

}  // namespace

std::string FormatOfferedQos(const std::vector<OfferedQos>& offers) {
  if (offers.empty()) return "";
  YAML::Emitter out;
  out << YAML::BeginSeq;
  for (const OfferedQos& q : offers) {
    out << YAML::BeginMap;
    out << YAML::Key << "history" << YAML::Value << q.history;
    out << YAML::Key << "depth" << YAML::Value << q.depth;
    out << YAML::Key << "reliability" << YAML::Value << q.reliability;
    out << YAML::Key << "durability" << YAML::Value << q.durability;
    EmitDuration(out, "deadline", q.deadline);
    EmitDuration(out, "lifespan", q.lifespan);
    out << YAML::Key << "liveliness" << YAML::Value << q.liveliness;
    EmitDuration(out, "liveliness_lease_duration", q.liveliness_lease_duration);
    out << YAML::Key << "avoid_ros_namespace_conventions" << YAML::Value
        << q.avoid_ros_namespace_conventions;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  return out.c_str();
}

std::vector<OfferedQos> ParseOfferedQos(const std::string& text) {
  std::vector<OfferedQos> offers;
  if (text.empty()) return offers;
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsSequence()) return offers;
    for (const YAML::Node& node : root) {
      if (!node.IsMap()) continue;
      OfferedQos q;
      q.history = Get<int>(node, "history", q.history);
      q.depth = Get<int>(node, "depth", q.depth);
      q.reliability = Get<int>(node, "reliability", q.reliability);
      q.durability = Get<int>(node, "durability", q.durability);
      q.deadline = GetDuration(node, "deadline");
      q.lifespan = GetDuration(node, "lifespan");
      q.liveliness = Get<int>(node, "liveliness", q.liveliness);
      q.liveliness_lease_duration = GetDuration(node, "liveliness_lease_duration");
      q.avoid_ros_namespace_conventions = Get<bool>(node, "avoid_ros_namespace_conventions", false);
      offers.push_back(q);
    }
  } catch (const YAML::Exception&) {
    offers.clear();  // QoS is advice for playback: an unreadable text means the defaults
  }
  return offers;
}

CompatibleQos CompatibleWith(const std::vector<OfferedQos>& offers) {
  CompatibleQos qos;
  if (offers.empty()) return qos;
  qos.transient_local = true;
  for (const OfferedQos& q : offers) {
    if (q.reliability == OfferedQos::kBestEffort) qos.reliable = false;
    if (q.durability != OfferedQos::kTransientLocal) qos.transient_local = false;
  }
  return qos;
}

}  // namespace evoloop::bag
