#include "lib/config/config_loader.h"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "lib/config/config_checker.h"
#include "lib/config/yaml_reader.h"

namespace ecodrive {
namespace {

// Sets root[a][b][c] = value for the key path "a.b.c" (creating mappings as needed) and
// records the override as the source of that key.
void ApplyOverride(YAML::Node root, const std::string& assignment, YamlSource& source) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set '" + assignment + "': expected KEY.PATH=VALUE");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (text.find_first_not_of(" \t") == std::string::npos) {
    throw ConfigError("--set '" + assignment + "': empty value (expected KEY.PATH=VALUE; an empty value would silently mean the default)");
  }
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
  source.AddOverride(key, assignment);
}

// Removed keys mark a config of an older version; then the keys it lacks are most likely
// the ones added since, which take today's defaults (perhaps not what the run used).
std::vector<std::string> OlderVersionNotes(const YamlSource& source) {
  std::vector<std::string> notes;
  if (source.removed_keys.empty()) return notes;
  for (const auto& [key, meaning] : source.removed_keys)
    notes.push_back(source.file + " was written by an older version: key '" + key +
                    "' is ignored: " + meaning);
  std::string absent;
  for (const auto& a : source.absent_keys) absent += (absent.empty() ? "" : ", ") + a;
  if (!absent.empty())
    notes.push_back(source.file + " lacks " + std::to_string(source.absent_keys.size()) +
                    " keys, which take today's defaults (`ecodrive config` prints them): " + absent);
  return notes;
}

}  // namespace

ExperimentConfig LoadExperimentConfig(const std::string& path,
                                      const std::vector<std::string>& overrides,
                                      std::vector<std::string>* notes) {
  YAML::Node root(YAML::NodeType::Map);
  auto source = std::make_shared<YamlSource>();
  source->file = "<embedded defaults>";
  if (!path.empty()) {
    std::ifstream in(path);
    if (!in) throw ConfigError(path + ": cannot open config file");
    std::vector<YAML::Node> documents;
    try {
      documents = YAML::LoadAll(in);
    } catch (const YAML::ParserException& e) {
      throw ConfigError(path + ": not valid YAML: " + e.what());
    }
    // An empty file would silently mean a full paper-length run on the defaults.
    if (documents.empty() || documents.front().IsNull()) {
      throw ConfigError(path + ": the config file is empty (expected a mapping of keys; give no CONFIG for the embedded defaults)");
    }
    if (documents.size() > 1) {
      throw ConfigError(path + ": holds " + std::to_string(documents.size()) +
                        " YAML documents ('---'); a config is one document");
    }
    root = documents.front();
    source->file = path;
  }
  if (!root.IsMap()) throw ConfigError(source->file + ": expected a mapping at the top level");
  for (const auto& o : overrides) ApplyOverride(root, o, *source);
  ExperimentConfig config;
  YamlReader reader(root, "", std::shared_ptr<const YamlSource>(source));
  config.Visit(reader);
  reader.Finish();
  std::vector<std::string> found = OlderVersionNotes(*source);
  if (notes) {
    *notes = std::move(found);
  } else {
    for (const auto& n : found) std::cerr << "ecodrive: note: " << n << "\n";
  }
  return config;
}

void ValidateExperimentConfig(const ExperimentConfig& config, const std::string& origin) {
  ConfigChecker checker(origin, "");
  const_cast<ExperimentConfig&>(config).Visit(checker);  // Visit only reads through a checker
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
  namespace fs = std::filesystem;
  const fs::path dir(config.data_dir);
  std::error_code ec;
  // A relative data_dir (the default "../shared/data") is taken from the current directory;
  // when it is not there, from the checkout the binary was built in, so that ecodrive also
  // works when started from elsewhere.
  if (dir.is_relative() && !fs::exists(dir, ec)) {
    const fs::path from_checkout = fs::path(ECODRIVE_CHECKOUT_DIR) / dir;
    if (fs::exists(from_checkout, ec)) return from_checkout.lexically_normal().string();
  }
  return config.data_dir;
}

}  // namespace ecodrive
