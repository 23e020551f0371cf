#pragma once
/// @file Strict YAML → config-struct reader. Config structs describe their fields
/// once in a `template <class V> void Visit(V& v)` member; this visitor reads them,
/// rejecting unknown keys, wrong types and out-of-range values with the key path.

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "lib/config/bounds.h"
#include "lib/config/config_error.h"

namespace ecodrive {

template <class T, class = void>
struct IsVisitable : std::false_type {};
template <class T>
struct IsVisitable<T, std::void_t<decltype(std::declval<T&>().Visit(std::declval<int&>()))>>
    : std::true_type {};

/// Reads one YAML mapping into a config struct through its Visit member.
class YamlReader {
 public:
  /// @param node   the mapping (may be undefined/null: every field keeps its default)
  /// @param path   dotted key path of this mapping ("" at the root)
  /// @param source where the YAML came from, for messages (file name)
  YamlReader(YAML::Node node, std::string path, std::string source);

  template <class T>
  void Field(const char* key, T& value, Bounds bounds = Any()) {
    YAML::Node child;
    if (!Take(key, child)) return;
    if constexpr (IsVisitable<T>::value) {
      if (!child.IsMap() && !child.IsNull()) Fail(key, "a mapping", child);
      YamlReader nested(child, Join(key), source_);
      value.Visit(nested);
      nested.Finish();
    } else if constexpr (std::is_same_v<T, bool>) {
      value = Scalar<bool>(key, child, "true or false");
    } else if constexpr (std::is_same_v<T, std::string>) {
      value = Scalar<std::string>(key, child, "a string");
    } else if constexpr (std::is_integral_v<T>) {
      const long long v = Scalar<long long>(key, child, "an integer");
      if (!bounds.Contains(static_cast<double>(v))) Fail(key, "an integer, " + bounds.Describe(), child);
      value = static_cast<T>(v);
    } else if constexpr (std::is_floating_point_v<T>) {
      const double v = Scalar<double>(key, child, "a number");
      if (!bounds.Contains(v)) Fail(key, bounds.Describe(), child);
      value = static_cast<T>(v);
    } else {  // std::vector of numbers or strings
      if (!child.IsSequence()) Fail(key, "a list", child);
      T out;
      for (std::size_t i = 0; i < child.size(); ++i) {
        using E = typename T::value_type;
        const std::string item = std::string(key) + "[" + std::to_string(i) + "]";
        E e = Scalar<E>(item.c_str(), child[i], std::is_same_v<E, std::string> ? "a string" : "a number");
        if constexpr (std::is_arithmetic_v<E>) {
          if (!bounds.Contains(static_cast<double>(e))) Fail(item.c_str(), bounds.Describe(), child[i]);
        }
        out.push_back(e);
      }
      value = out;
    }
  }

  /// A string field restricted to a fixed set of words.
  void Choice(const char* key, std::string& value, std::initializer_list<const char*> allowed);

  /// A cross-field condition; `expected` says what must hold, in words.
  void Check(bool ok, const char* key, const std::string& expected);

  /// Rejects keys of this mapping that no field consumed.
  void Finish() const;

 private:
  /// Marks `key` as known; true (and `child` set) when the mapping has a non-null value.
  bool Take(const char* key, YAML::Node& child);
  std::string Join(const char* key) const;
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

  YAML::Node node_;
  std::string path_;
  std::string source_;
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
  void Choice(const char* key, const std::string& value, std::initializer_list<const char*>) {
    out_[key] = value;
  }
  void Check(bool, const char*, const std::string&) {}

 private:
  YAML::Node& out_;
};

}  // namespace ecodrive
