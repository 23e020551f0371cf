#include "lib/config/yaml_reader.h"

#include <map>
#include <sstream>

namespace ecodrive {

void YamlSource::AddOverride(const std::string& key_path, const std::string& assignment) {
  // A later override of a mapping replaces what earlier ones set below it.
  const std::string below = key_path + ".";
  for (auto it = overrides.lower_bound(below); it != overrides.end() && it->first.rfind(below, 0) == 0;) {
    it = overrides.erase(it);
  }
  overrides[key_path] = assignment;
}

const std::string* YamlSource::OverrideOf(const std::string& key_path) const {
  // Up the path one step at a time: "a.b[1]" (a list item) → "a.b" → "a".
  for (std::string p = key_path;;) {
    if (const auto it = overrides.find(p); it != overrides.end()) return &it->second;
    const auto up = p.find_last_of(".[");
    if (up == std::string::npos) return nullptr;
    p.erase(up);
  }
}

YamlReader::YamlReader(YAML::Node node, std::string path, std::string source)
    : YamlReader(std::move(node), std::move(path), std::make_shared<const YamlSource>(YamlSource{std::move(source), {}})) {}

YamlReader::YamlReader(YAML::Node node, std::string path, std::shared_ptr<const YamlSource> source)
    : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {}

bool YamlReader::Take(const char* key, YAML::Node& child) {
  taken_.insert(key);
  const bool is_map = node_.IsDefined() && node_.IsMap();
  const YAML::Node& map = node_;  // const lookup: never inserts the key
  const YAML::Node found = is_map ? map[key] : YAML::Node();
  if (!is_map || !found.IsDefined()) {
    source_->absent_keys.push_back(Join(key));
    return false;
  }
  child = found;
  return true;
}

void YamlReader::Removed(const char* key, const char* meaning) {
  YAML::Node child;
  if (!Take(key, child)) {
    source_->absent_keys.pop_back();  // a removed key is never "absent"
    return;
  }
  source_->removed_keys.emplace_back(Join(key), meaning);
}

std::string YamlReader::Join(const char* key) const {
  return path_.empty() ? std::string(key) : path_ + "." + key;
}

std::string YamlReader::Where(const std::string& full) const {
  if (const std::string* o = source_->OverrideOf(full)) return "--set '" + *o + "'";
  return source_->file;
}

void YamlReader::Fail(const char* key, const std::string& expected, const YAML::Node& got) const {
  std::ostringstream msg;
  const std::string full = Join(key);
  msg << Where(full) << ": key '" << full << "': expected " << expected << ", got ";
  if (got.IsScalar()) {
    msg << "'" << got.Scalar() << "'";
  } else if (got.IsSequence()) {
    msg << "a list";
  } else if (got.IsMap()) {
    msg << "a mapping";
  } else {
    msg << "nothing";
  }
  // Lines are the file's; an override's value was parsed on its own (its "line 1" is no line).
  if (source_->OverrideOf(full) == nullptr && got.Mark().line >= 0) msg << " (line " << got.Mark().line + 1 << ")";
  throw ConfigError(msg.str());
}

void YamlReader::Check(bool ok, const char* key, const std::string& expected) {
  if (ok) return;
  const std::string full = Join(key);
  std::string where = Where(full);
  if (where == source_->file && !source_->overrides.empty()) where += " (with --set overrides)";
  throw ConfigError(where + ": key '" + full + "': expected " + expected);
}

void YamlReader::Finish() const {
  if (!node_.IsDefined()) return;
  if (!node_.IsMap()) {
    throw ConfigError(Where(path_) + ": key '" + (path_.empty() ? "<root>" : path_) +
                      "': expected a mapping");
  }
  std::map<std::string, int> line_of;  // first line of each key, to name both of a duplicate
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    const std::string full = Join(k.c_str());
    const int line = kv.first.Mark().line + 1;
    if (taken_.count(k) == 0) {
      std::string known;
      for (const auto& t : taken_) known += (known.empty() ? "" : ", ") + t;
      const std::string* o = source_->OverrideOf(full);
      throw ConfigError(Where(full) + ": unknown key '" + full + "'" +
                        (o ? "" : " (line " + std::to_string(line) + ")") + "; known keys here: " + known);
    }
    const auto [it, first] = line_of.emplace(k, line);
    if (!first) {
      throw ConfigError(Where(full) + ": key '" + full + "' is given twice (lines " +
                        std::to_string(it->second) + " and " + std::to_string(line) + ")");
    }
  }
}

}  // namespace ecodrive
