#include "bag/names.h"

#include <vector>

namespace evoloop::bag {
namespace {

constexpr const char* kTopicPrefix = "rt";
constexpr const char* kDdsTypeInfix = "::dds_::";

std::vector<std::string> Split(const std::string& text, const std::string& separator) {
  std::vector<std::string> parts;
  size_t begin = 0;
  for (size_t at; (at = text.find(separator, begin)) != std::string::npos;) {
    parts.push_back(text.substr(begin, at - begin));
    begin = at + separator.size();
  }
  parts.push_back(text.substr(begin));
  return parts;
}

std::string Join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) out += (i == 0 ? "" : separator) + parts[i];
  return out;
}

bool HasEmptyPart(const std::vector<std::string>& parts) {
  for (const std::string& p : parts) {
    if (p.empty()) return true;
  }
  return false;
}

}  // namespace

std::string RosTopicToDds(const std::string& ros_topic) {
  if (ros_topic.size() < 2 || ros_topic[0] != '/') return ros_topic;
  return kTopicPrefix + ros_topic;
}

std::string DdsTopicToRos(const std::string& dds_topic) {
  const std::string prefix = std::string(kTopicPrefix) + "/";
  if (dds_topic.size() <= prefix.size() || dds_topic.compare(0, prefix.size(), prefix) != 0) {
    return dds_topic;
  }
  return dds_topic.substr(prefix.size() - 1);
}

std::string RosTypeToDds(const std::string& ros_type) {
  std::vector<std::string> parts = Split(ros_type, "/");
  if (parts.size() < 2 || HasEmptyPart(parts)) return ros_type;
  const std::string name = parts.back();
  parts.pop_back();
  return Join(parts, "::") + kDdsTypeInfix + name + "_";
}

std::string DdsTypeToRos(const std::string& dds_type) {
  const size_t at = dds_type.rfind(kDdsTypeInfix);
  if (at == std::string::npos || dds_type.back() != '_') return dds_type;
  const std::vector<std::string> scope = Split(dds_type.substr(0, at), "::");
  const size_t name_begin = at + std::string(kDdsTypeInfix).size();
  const std::string name = dds_type.substr(name_begin, dds_type.size() - name_begin - 1);
  if (name.empty() || HasEmptyPart(scope) || name.find(':') != std::string::npos) return dds_type;
  return Join(scope, "/") + "/" + name;
}

std::string TopicArgumentToDds(const std::string& topic) { return RosTopicToDds(topic); }

}  // namespace evoloop::bag
