#include "sim/world_file.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim/knobs.h"

namespace evoloop::sim {
namespace {

std::string KindOf(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Null:
      return "nothing";
    default:
      return "'" + node.Scalar() + "'";
  }
}

// Applies every leaf under `node` as the knob `prefix.key`.
void Apply(const YAML::Node& node, const std::string& prefix, WorldOptions& options) {
  for (const auto& entry : node) {
    const std::string key = prefix + entry.first.as<std::string>();
    const YAML::Node& value = entry.second;
    if (value.IsMap()) {
      Apply(value, key + ".", options);
    } else if (value.IsScalar()) {
      SetKnob(options, key, value.Scalar());
    } else {
      // An unknown key is reported as such, whatever its value.
      GetKnob(options, key);
      throw std::invalid_argument(key + ": expected a value, got " + KindOf(value));
    }
  }
}

}  // namespace

WorldOptions ParseWorldYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(source + ": YAML error at line " + std::to_string(e.mark.line + 1) +
                             ": " + e.msg);
  }
  if (root.IsNull()) return WorldOptions{};
  if (!root.IsMap()) {
    throw std::runtime_error(source + ": expected a map of knobs, got " + KindOf(root));
  }
  try {
    WorldOptions options;
    if (const YAML::Node preset = root["preset"]) {
      if (!preset.IsScalar()) {
        throw std::invalid_argument("preset: expected a name, got " + KindOf(preset));
      }
      options = WorldPreset(preset.Scalar());
    }
    YAML::Node rest = YAML::Clone(root);
    rest.remove("preset");
    Apply(rest, "", options);
    CheckWorldOptions(options);
    return options;
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(source + ": " + e.what());
  }
}

WorldOptions LoadWorldFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the world file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseWorldYaml(text.str(), path);
}

}  // namespace evoloop::sim
