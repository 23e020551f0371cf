#pragma once
/// @file Progress of long work (training, evaluation) on stderr: a live bar with rate and
/// ETA on a terminal, plain periodic lines otherwise (log files, CI).

#include <chrono>
#include <cstdint>
#include <ostream>
#include <string>

namespace ecodrive {

/// What is being counted: "training: 10/5000 episodes … 2000 transitions/s".
struct ProgressUnits {
  std::string task = "training";      ///< prefix of plain lines
  std::string items = "episodes";     ///< what `done` counts (the ETA is in these)
  std::string work = "transitions";   ///< what the rate counts
};

class ProgressReporter {
 public:
  /// @param total_episodes  episodes of the whole run
  /// @param out             where to write (stderr in the app)
  /// @param live            true: redraw one line in place (`\r`), at most 5 times/s;
  ///                        false: one full line every `plain_interval_s` seconds
  ProgressReporter(std::int64_t total_episodes, std::ostream& out, bool live, double plain_interval_s = 30.0,
                   ProgressUnits units = ProgressUnits());

  /// `live` when stderr is a terminal (isatty(STDERR_FILENO)).
  static bool StderrIsTerminal();

  /// Reports the state after a vectorised step. `episodes_done`/`transitions` are totals
  /// of the run (including before a resume); the rate and ETA use only this session.
  /// `summary` is a short text (e.g. the last mean return).
  void Update(std::int64_t episodes_done, std::int64_t transitions, const std::string& summary, bool force = false);
  /// Final line (ends the live line with a newline).
  void Finish(std::int64_t episodes_done, std::int64_t transitions, const std::string& summary);

  /// "1:02:03" / "12:34" for a duration in seconds ("--:--" when unknown).
  static std::string FormatDuration(double seconds);

 private:
  std::string Line(std::int64_t episodes_done, std::int64_t transitions, const std::string& summary) const;

  using Clock = std::chrono::steady_clock;
  std::int64_t total_;
  std::ostream& out_;
  bool live_;
  double interval_s_;
  ProgressUnits units_;
  Clock::time_point start_;
  Clock::time_point last_;
  bool started_ = false;
  std::int64_t first_episodes_ = 0;
  std::int64_t first_transitions_ = 0;
};

}  // namespace ecodrive
