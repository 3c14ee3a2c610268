#include "bag/metadata.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "bag/errors.h"

namespace evoloop::bag {
namespace {

namespace fs = std::filesystem;

constexpr const char* kRootKey = "rosbag2_bagfile_information";

void EmitNs(YAML::Emitter& out, const char* key, const char* unit, int64_t value) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap << YAML::Key << unit << YAML::Value
      << value << YAML::EndMap;
}

void EmitTopic(YAML::Emitter& out, const TopicMetadata& t) {
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << t.name;
  out << YAML::Key << "type" << YAML::Value << t.type;
  out << YAML::Key << "serialization_format" << YAML::Value << t.serialization_format;
  out << YAML::Key << "offered_qos_profiles" << YAML::Value << YAML::DoubleQuoted
      << t.offered_qos_profiles;
  out << YAML::Key << "type_description_hash" << YAML::Value << YAML::DoubleQuoted
      << t.type_description_hash;
  out << YAML::EndMap;
}

// A scalar below node, or fallback when the key is absent (older metadata versions).
template <class T>
T Scalar(const YAML::Node& node, const char* key, T fallback) {
  const YAML::Node value = node[key];
  if (!value || value.IsNull()) return fallback;
  return value.as<T>();
}

int64_t Nested(const YAML::Node& node, const char* key, const char* unit, int64_t fallback) {
  const YAML::Node value = node[key];
  if (!value || !value.IsMap()) return fallback;
  return Scalar<int64_t>(value, unit, fallback);
}

TopicMetadata ParseTopic(const YAML::Node& node) {
  TopicMetadata t;
  t.name = Scalar<std::string>(node, "name", "");
  t.type = Scalar<std::string>(node, "type", "");
  t.serialization_format = Scalar<std::string>(node, "serialization_format", "cdr");
  t.offered_qos_profiles = Scalar<std::string>(node, "offered_qos_profiles", "");
  t.type_description_hash = Scalar<std::string>(node, "type_description_hash", "");
  return t;
}

}  // namespace

std::string MetadataToYaml(const BagMetadata& m) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << kRootKey << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "version" << YAML::Value << m.version;
  out << YAML::Key << "storage_identifier" << YAML::Value << m.storage_identifier;
  EmitNs(out, "duration", "nanoseconds", m.duration_ns);
  EmitNs(out, "starting_time", "nanoseconds_since_epoch", m.starting_time_ns);
  out << YAML::Key << "message_count" << YAML::Value << m.message_count;
  out << YAML::Key << "topics_with_message_count" << YAML::Value << YAML::BeginSeq;
  for (const TopicWithCount& t : m.topics_with_message_count) {
    out << YAML::BeginMap << YAML::Key << "topic_metadata" << YAML::Value;
    EmitTopic(out, t.topic);
    out << YAML::Key << "message_count" << YAML::Value << t.message_count << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "compression_format" << YAML::Value << YAML::DoubleQuoted
      << m.compression_format;
  out << YAML::Key << "compression_mode" << YAML::Value << YAML::DoubleQuoted << m.compression_mode;
  out << YAML::Key << "relative_file_paths" << YAML::Value << YAML::BeginSeq;
  for (const std::string& path : m.relative_file_paths) out << path;
  out << YAML::EndSeq;
  out << YAML::Key << "files" << YAML::Value << YAML::BeginSeq;
  for (const FileInfo& f : m.files) {
    out << YAML::BeginMap;
    out << YAML::Key << "path" << YAML::Value << f.path;
    EmitNs(out, "starting_time", "nanoseconds_since_epoch", f.starting_time_ns);
    EmitNs(out, "duration", "nanoseconds", f.duration_ns);
    out << YAML::Key << "message_count" << YAML::Value << f.message_count;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "custom_data" << YAML::Value << YAML::Null;
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

BagMetadata MetadataFromYaml(const std::string& text, const std::string& origin) {
  try {
    const YAML::Node root = YAML::Load(text);
    const YAML::Node info = root.IsMap() ? root[kRootKey] : YAML::Node();
    if (!info || !info.IsMap()) {
      throw Error(origin + " is not rosbag2 metadata (no " + kRootKey + ")");
    }
    BagMetadata m;
    m.version = Scalar<int>(info, "version", 1);
    m.storage_identifier = Scalar<std::string>(info, "storage_identifier", "");
    m.duration_ns = Nested(info, "duration", "nanoseconds", 0);
    m.starting_time_ns = Nested(info, "starting_time", "nanoseconds_since_epoch", kNoStartTime);
    m.message_count = Scalar<uint64_t>(info, "message_count", 0);
    if (const YAML::Node topics = info["topics_with_message_count"];
        topics && topics.IsSequence()) {
      for (const YAML::Node& t : topics) {
        m.topics_with_message_count.push_back(
            {ParseTopic(t["topic_metadata"]), Scalar<uint64_t>(t, "message_count", 0)});
      }
    }
    m.compression_format = Scalar<std::string>(info, "compression_format", "");
    m.compression_mode = Scalar<std::string>(info, "compression_mode", "");
    if (const YAML::Node paths = info["relative_file_paths"]; paths && paths.IsSequence()) {
      for (const YAML::Node& p : paths) m.relative_file_paths.push_back(p.as<std::string>());
    }
    if (const YAML::Node files = info["files"]; files && files.IsSequence()) {
      for (const YAML::Node& f : files) {
        FileInfo file;
        file.path = Scalar<std::string>(f, "path", "");
        file.starting_time_ns = Nested(f, "starting_time", "nanoseconds_since_epoch", kNoStartTime);
        file.duration_ns = Nested(f, "duration", "nanoseconds", 0);
        file.message_count = Scalar<uint64_t>(f, "message_count", 0);
        m.files.push_back(file);
      }
    }
    return m;
  } catch (const YAML::Exception& e) {
    const std::string where =
        e.mark.line >= 0 ? " (line " + std::to_string(e.mark.line + 1) + ")" : std::string();
    throw Error(origin + " is not valid rosbag2 metadata: " + e.msg + where);
  }
}

BagMetadata ReadMetadataFile(const fs::path& folder) {
  const fs::path path = folder / kMetadataFileName;
  std::ifstream in(path);
  if (!in) throw Error("cannot read " + path.string());
  std::stringstream text;
  text << in.rdbuf();
  return MetadataFromYaml(text.str(), path.string());
}

void WriteMetadataFile(const fs::path& folder, const BagMetadata& metadata) {
  const fs::path path = folder / kMetadataFileName;
  const fs::path partial = folder / (std::string(kMetadataFileName) + ".partial");
  {
    std::ofstream out(partial, std::ios::trunc);
    out << MetadataToYaml(metadata);
    out.flush();
    if (!out) throw Error("cannot write " + partial.string());
  }
  std::error_code ec;
  fs::rename(partial, path, ec);
  if (ec) throw Error("cannot replace " + path.string() + ": " + ec.message());
}

}  // namespace evoloop::bag
