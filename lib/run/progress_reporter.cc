#include "lib/run/progress_reporter.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

namespace ecodrive {

ProgressReporter::ProgressReporter(std::int64_t total_episodes, std::ostream& out, bool live,
                                   double plain_interval_s, ProgressUnits units)
    : total_(total_episodes), out_(out), live_(live), interval_s_(plain_interval_s), units_(std::move(units)) {}

bool ProgressReporter::StderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

std::string ProgressReporter::FormatDuration(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "--:--";
  const auto s = static_cast<long long>(std::llround(seconds));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%02lld:%02lld", s / 60, s % 60);
  }
  return buf;
}

std::string ProgressReporter::Line(std::int64_t done, std::int64_t transitions, const std::string& summary) const {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double ep_rate = elapsed > 0 ? (done - first_episodes_) / elapsed : 0.0;
  const double tr_rate = elapsed > 0 ? (transitions - first_transitions_) / elapsed : 0.0;
  const double eta = ep_rate > 0 ? (total_ - done) / ep_rate : -1.0;
  const double frac = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  std::ostringstream s;
  if (live_) {
    constexpr int kWidth = 24;
    const int filled = static_cast<int>(frac * kWidth);
    s << '[' << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] ";
  }
  char pct[16];
  std::snprintf(pct, sizeof pct, "%5.1f%%", 100.0 * frac);
  s << done << '/' << total_ << ' ' << units_.items << ' ' << pct << "  " << static_cast<long long>(tr_rate) << ' '
    << units_.work << "/s  elapsed " << FormatDuration(elapsed) << "  ETA " << FormatDuration(eta);
  if (!summary.empty()) s << "  " << summary;
  return s.str();
}

void ProgressReporter::Update(std::int64_t done, std::int64_t transitions, const std::string& summary, bool force) {
  const auto now = Clock::now();
  if (!started_) {
    started_ = true;
    start_ = last_ = now;
    first_episodes_ = done;
    first_transitions_ = transitions;
    if (!live_) out_ << units_.task << ": " << Line(done, transitions, summary) << std::endl;
    return;
  }
  const double since = std::chrono::duration<double>(now - last_).count();
  if (!force && since < (live_ ? 0.2 : interval_s_)) return;
  last_ = now;
  if (live_) {
    out_ << '\r' << Line(done, transitions, summary) << "\x1b[K" << std::flush;
  } else {
    out_ << units_.task << ": " << Line(done, transitions, summary) << std::endl;
  }
}

void ProgressReporter::Finish(std::int64_t done, std::int64_t transitions, const std::string& summary) {
  if (!started_) Update(done, transitions, summary);
  if (live_) {
    out_ << '\r' << Line(done, transitions, summary) << "\x1b[K\n" << std::flush;
  } else {
    out_ << units_.task << ": " << Line(done, transitions, summary) << std::endl;
  }
}

}  // namespace ecodrive
