#include "lib/config/yaml_reader.h"

#include <sstream>

namespace ecodrive {

YamlReader::YamlReader(YAML::Node node, std::string path, std::string source)
    : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {}

bool YamlReader::Take(const char* key, YAML::Node& child) {
  taken_.insert(key);
  if (!node_.IsDefined() || !node_.IsMap()) return false;
  const YAML::Node& map = node_;  // const lookup: never inserts the key
  const YAML::Node found = map[key];
  if (!found.IsDefined() || found.IsNull()) return false;
  child = found;
  return true;
}

std::string YamlReader::Join(const char* key) const {
  return path_.empty() ? std::string(key) : path_ + "." + key;
}

void YamlReader::Fail(const char* key, const std::string& expected, const YAML::Node& got) const {
  std::ostringstream msg;
  msg << source_ << ": key '" << Join(key) << "': expected " << expected << ", got ";
  if (got.IsScalar()) {
    msg << "'" << got.Scalar() << "'";
  } else if (got.IsSequence()) {
    msg << "a list";
  } else if (got.IsMap()) {
    msg << "a mapping";
  } else {
    msg << "nothing";
  }
  if (got.Mark().line >= 0) msg << " (line " << got.Mark().line + 1 << ")";
  throw ConfigError(msg.str());
}

void YamlReader::Choice(const char* key, std::string& value,
                        std::initializer_list<const char*> allowed) {
  YAML::Node child;
  if (!Take(key, child)) return;
  std::string expected = "one of";
  for (const char* a : allowed) expected += std::string(" '") + a + "'";
  const std::string v = Scalar<std::string>(key, child, expected.c_str());
  for (const char* a : allowed) {
    if (v == a) {
      value = v;
      return;
    }
  }
  Fail(key, expected, child);
}

void YamlReader::Check(bool ok, const char* key, const std::string& expected) {
  if (ok) return;
  throw ConfigError(source_ + ": key '" + Join(key) + "': expected " + expected);
}

void YamlReader::Finish() const {
  if (!node_.IsDefined() || node_.IsNull()) return;
  if (!node_.IsMap()) {
    throw ConfigError(source_ + ": key '" + (path_.empty() ? "<root>" : path_) +
                      "': expected a mapping");
  }
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (taken_.count(k) == 0) {
      std::string known;
      for (const auto& t : taken_) known += (known.empty() ? "" : ", ") + t;
      throw ConfigError(source_ + ": unknown key '" + Join(k.c_str()) + "' (line " +
                        std::to_string(kv.first.Mark().line + 1) + "); known keys here: " + known);
    }
  }
}

}  // namespace ecodrive
