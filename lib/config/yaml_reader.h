#pragma once
/// @file Strict YAML → config-struct reader. Config structs describe their fields
/// once in a `template <class V> void Visit(V& v)` member; this visitor reads them,
/// rejecting unknown and duplicate keys, empty values, wrong types and out-of-range values
/// (on the field's C++ type: an int never wraps around) with the key path and its source.

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "lib/config/bounds.h"
#include "lib/config/config_choice.h"
#include "lib/config/config_error.h"
#include "lib/core/number_text.h"

namespace ecodrive {

template <class T, class = void>
struct IsVisitable : std::false_type {};
template <class T>
struct IsVisitable<T, std::void_t<decltype(std::declval<T&>().Visit(std::declval<int&>()))>>
    : std::true_type {};

/// Where the YAML of one config came from: a file (or the embedded defaults) and the
/// `--set` overrides applied on top of it, so that a message cites the one that set a key.
struct YamlSource {
  std::string file;  ///< file name, or "<embedded defaults>"
  /// Dotted key path → the `--set` text that set it (a key below it came from it too).
  std::map<std::string, std::string> overrides;
  /// What the read found beyond the fields (filled while reading, hence mutable).
  mutable std::vector<std::pair<std::string, std::string>> removed_keys;  ///< {key path, what it meant} that Removed() accepted
  mutable std::vector<std::string> absent_keys;   ///< fields the YAML did not give (defaults kept)

  /// Records `assignment` ("a.b=v") as the source of `key_path` and everything below it.
  void AddOverride(const std::string& key_path, const std::string& assignment);
  /// The `--set` text that set `key_path` (or a mapping or list above it, e.g. the list of
  /// the item "a.b[1]"); nullptr: the file.
  const std::string* OverrideOf(const std::string& key_path) const;
};

/// Reads one YAML mapping into a config struct through its Visit member.
class YamlReader {
 public:
  /// @param node   the mapping (may be undefined/null: every field keeps its default)
  /// @param path   dotted key path of this mapping ("" at the root)
  /// @param source where the YAML came from, for messages (file name)
  YamlReader(YAML::Node node, std::string path, std::string source);
  /// As above, with the file and the `--set` overrides the node was assembled from.
  YamlReader(YAML::Node node, std::string path, std::shared_ptr<const YamlSource> source);

  template <class T>
  void Field(const char* key, T& value, Bounds bounds = Any()) {
    YAML::Node child;
    if (!Take(key, child)) return;
    if constexpr (IsVisitable<T>::value) {
      if (!child.IsMap()) Fail(key, "a mapping", child);
      YamlReader nested(child, Join(key), source_);
      value.Visit(nested);
      nested.Finish();
    } else if constexpr (std::is_same_v<T, bool>) {
      value = Scalar<bool>(key, child, "true or false");
    } else if constexpr (std::is_same_v<T, std::string>) {
      value = Scalar<std::string>(key, child, "a string");
    } else if constexpr (std::is_arithmetic_v<T>) {
      value = Number<T>(key, child, bounds);
    } else {  // std::vector of numbers or strings
      if (!child.IsSequence()) Fail(key, "a list", child);
      T out;
      for (std::size_t i = 0; i < child.size(); ++i) {
        using E = typename T::value_type;
        const std::string item = std::string(key) + "[" + std::to_string(i) + "]";
        if constexpr (std::is_same_v<E, std::string>) {
          out.push_back(Scalar<E>(item.c_str(), child[i], "a string"));
        } else {
          out.push_back(Number<E>(item.c_str(), child[i], bounds));
        }
      }
      value = out;
    }
  }

  /// A choice field (lib/config/config_choice.h): one of its enum's words, parsed into the enum.
  template <class E>
  void Choice(const char* key, E& value) {
    static_assert(IsChoice<E>::value, "a choice field is an enum with a ChoiceWords table");
    YAML::Node child;
    if (!Take(key, child)) return;
    const std::string expected = DescribeChoice<E>();
    const auto parsed = ParseChoice<E>(Scalar<std::string>(key, child, expected.c_str()));
    if (!parsed) Fail(key, expected, child);
    value = *parsed;
  }

  /// A key that an older version wrote and this one no longer has: accepted (so that old
  /// resolved configs, e.g. committed results/, still load) and recorded with `meaning`, what
  /// it did and what replaced it; its value is ignored.
  void Removed(const char* key, const char* meaning);

  /// A cross-field condition; `expected` says what must hold, in words.
  void Check(bool ok, const char* key, const std::string& expected);

  /// Rejects keys of this mapping that no field consumed, and keys given twice.
  void Finish() const;

 private:
  /// Marks `key` as known; true (and `child` set) when the mapping has the key. A key
  /// without a value gives a null `child`, which every reader rejects ("got nothing"):
  /// silently keeping the default would hide the mistake.
  bool Take(const char* key, YAML::Node& child);
  std::string Join(const char* key) const;
  /// "FILE" or "--set 'a.b=v'": where the value at key path `full` came from.
  std::string Where(const std::string& full) const;
  [[noreturn]] void Fail(const char* key, const std::string& expected, const YAML::Node& got) const;

  template <class T>
  T Scalar(const char* key, const YAML::Node& n, const char* expected) const {
    if (!n.IsScalar()) Fail(key, expected, n);
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      Fail(key, expected, n);
    }
  }

  /// An integer is parsed in its own type (out of range: an error, never a wrap-around);
  /// a real must be finite. Both must lie in `bounds`.
  template <class T>
  T Number(const char* key, const YAML::Node& n, const Bounds& bounds) const {
    if constexpr (std::is_integral_v<T>) {
      const std::string expected = DescribeInteger<T>(bounds);
      if (!n.IsScalar()) Fail(key, expected, n);
      const auto v = number_text::ParseInteger<T>(n.Scalar());
      if (!v || !bounds.Contains(static_cast<double>(*v))) Fail(key, expected, n);
      return *v;
    } else {
      static_assert(std::is_same_v<T, double>, "real config values are doubles");
      if (!n.IsScalar()) Fail(key, bounds.Describe(), n);
      const auto v = number_text::ParseReal(n.Scalar());
      if (!v || !bounds.Contains(*v)) Fail(key, bounds.Describe(), n);
      return *v;
    }
  }

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<const YamlSource> source_;
  std::set<std::string> taken_;
};

/// Writes a config struct as YAML through the same Visit member (the resolved config).
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Node& out) : out_(out) {}
  template <class T>
  void Field(const char* key, const T& value, Bounds = Any()) {
    if constexpr (IsVisitable<T>::value) {
      YAML::Node child(YAML::NodeType::Map);
      YamlWriter nested(child);
      const_cast<T&>(value).Visit(nested);
      out_[key] = child;
    } else {
      out_[key] = value;
    }
  }
  template <class E>
  void Choice(const char* key, const E& value) {
    out_[key] = ChoiceText(value);  // the YAML word: config.yaml reads as before the enums
  }
  void Removed(const char*, const char*) {}  // never written again
  void Check(bool, const char*, const std::string&) {}

 private:
  YAML::Node& out_;
};

}  // namespace ecodrive
