#pragma once
/// @file Config choices: a key whose YAML value is one of a fixed set of words is an enum in
/// C++, parsed once by the config reader, so no code below lib/config compares config words.
/// Each choice enum E declares, next to it, its words in one table found by argument-
/// dependent lookup:
///
///     enum class BackupPolicy { kBrake, kLinearFeedback };
///     constexpr std::array<ChoiceWord<BackupPolicy>, 2> ChoiceWords(BackupPolicy) {
///       return {{{BackupPolicy::kBrake, "brake"}, {BackupPolicy::kLinearFeedback, "linear_feedback"}}};
///     }
///
/// The table is the only spelling: the reader, the writer of the resolved config.yaml, the
/// checker and every message (ChoiceText) use it, so the YAML spelling cannot drift.

#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace ecodrive {

/// One value of a choice enum and its YAML word.
template <class E>
struct ChoiceWord {
  E value;
  const char* word;
};

/// True for an enum E with a ChoiceWords(E) table.
template <class E, class = void>
struct IsChoice : std::false_type {};
template <class E>
struct IsChoice<E, std::void_t<decltype(ChoiceWords(std::declval<E>()))>> : std::is_enum<E> {};

/// The YAML word of `value`; nullptr for a value outside its table (only a cast can make one).
template <class E>
const char* ChoiceWordOrNull(E value) {
  for (const auto& w : ChoiceWords(value))
    if (w.value == value) return w.word;
  return nullptr;
}

/// The YAML word of `value` (what config.yaml, CSV columns and messages write).
template <class E, std::enable_if_t<IsChoice<E>::value, int> = 0>
std::string ChoiceText(E value) {
  const char* word = ChoiceWordOrNull(value);
  return word ? word : "<invalid " + std::to_string(static_cast<long long>(value)) + ">";
}

/// The value whose word is `word` (exact, case-sensitive); nullopt when there is none.
template <class E>
std::optional<E> ParseChoice(std::string_view word) {
  for (const auto& w : ChoiceWords(E{}))
    if (word == w.word) return w.value;
  return std::nullopt;
}

/// "one of 'brake' 'linear_feedback'": what a config error says was expected.
template <class E>
std::string DescribeChoice() {
  std::string s = "one of";
  for (const auto& w : ChoiceWords(E{})) s += std::string(" '") + w.word + "'";
  return s;
}

/// Streams a choice as its YAML word (messages, Markdown summaries, SUMO files).
template <class E, std::enable_if_t<IsChoice<E>::value, int> = 0>
std::ostream& operator<<(std::ostream& os, E value) {
  return os << ChoiceText(value);
}

}  // namespace ecodrive
