#include "lib/config/config_loader.h"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "lib/config/yaml_reader.h"

namespace ecodrive {
namespace {

// Sets root[a][b][c] = value for the key path "a.b.c" (creating mappings as needed).
void ApplyOverride(YAML::Node root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set '" + assignment + "': expected KEY.PATH=VALUE");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set '" + assignment + "': value is not valid YAML: " + e.what());
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw ConfigError("--set '" + assignment + "': empty key component");
    parts.push_back(p);
  }
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next && !next.IsMap() && !next.IsNull()) {
      throw ConfigError("--set '" + assignment + "': '" + parts[i] + "' is not a mapping");
    }
    if (!next || next.IsNull()) chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
    chain.push_back(chain.back()[parts[i]]);
  }
  chain.back()[parts.back()] = value;
}

}  // namespace

ExperimentConfig LoadExperimentConfig(const std::string& path,
                                      const std::vector<std::string>& overrides) {
  YAML::Node root(YAML::NodeType::Map);
  std::string source = "<embedded defaults>";
  if (!path.empty()) {
    std::ifstream in(path);
    if (!in) throw ConfigError(path + ": cannot open config file");
    try {
      root = YAML::Load(in);
    } catch (const YAML::ParserException& e) {
      throw ConfigError(path + ": not valid YAML: " + e.what());
    }
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    source = path;
  }
  if (!root.IsMap()) throw ConfigError(source + ": expected a mapping at the top level");
  for (const auto& o : overrides) ApplyOverride(root, o);
  if (!overrides.empty()) source += " (with --set overrides)";
  ExperimentConfig config;
  YamlReader reader(root, "", source);
  config.Visit(reader);
  reader.Finish();
  return config;
}

std::string ToYaml(const ExperimentConfig& config) {
  YAML::Node root(YAML::NodeType::Map);
  YamlWriter writer(root);
  const_cast<ExperimentConfig&>(config).Visit(writer);
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << root;
  return std::string(out.c_str()) + "\n";
}

std::string ResolveDataDir(const ExperimentConfig& config) {
  if (const char* env = std::getenv("ECODRIVE_DATA_DIR"); env && *env) return env;
  return config.data_dir;
}

}  // namespace ecodrive
