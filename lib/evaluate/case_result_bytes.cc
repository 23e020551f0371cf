#include "lib/evaluate/case_result_bytes.h"

#include <cstdint>
#include <sstream>

#include "lib/core/binary_io.h"

namespace ecodrive {
namespace {

/// The one list of CaseResult's fields (a new field must be added here too, or sharded
/// evaluations lose it: the MPI evaluation test compares against a single-process run).
template <class Row, class F>
void VisitFields(Row& r, F&& f) {
  f(r.case_index);
  f(r.case_name);
  f(r.leader);
  f(r.controller);
  f(r.scenario);
  f(r.d0);
  f(r.event_id);
  f(r.time_headway);
  f(r.steps);
  f(r.seed);
  f(r.cav_kj_per_km);
  f(r.hdv_kj_per_km);
  f(r.holistic_kj_per_km);
  f(r.cav_kj_per_km_steady);
  f(r.hdv_kj_per_km_steady);
  f(r.holistic_kj_per_km_steady);
  f(r.min_gap_pc);
  f(r.min_gap_ch);
  f(r.min_ttc);
  f(r.state_violations);
  f(r.input_violations);
  f(r.collisions);
  f(r.collisions_ch);
  f(r.fallbacks);
  f(r.fallbacks_shifted_plan);
  f(r.fallbacks_backup_brake);
  f(r.fallbacks_linear_feedback);
  f(r.fallbacks_invalid_input);
  f(r.tube_flags);
  f(r.max_w_excess);
  f(r.violations_certified_in_W);
  f(r.preview_flags);
  f(r.prediction_error_flags);
  f(r.mean_time_gap_s);
  f(r.max_speed_c);
  f(r.time_above_speed_limit_s);
  f(r.decision_ms_mean);
  f(r.decision_ms_max);
  f(r.mean_abs_rl_correction);
  f(r.p95_abs_rl_correction);
  f(r.frac_rl_correction_above);
  f(r.mean_abs_T_error);
  f(r.final_T_hat);
  f(r.recorded_follower_kj_per_km);
  f(r.recorded_follower_kj_per_km_steady);
  f(r.cav_kj_per_km_steady_kinetic_neutral);
  f(r.hdv_kj_per_km_steady_kinetic_neutral);
  f(r.holistic_kj_per_km_steady_kinetic_neutral);
  f(r.recorded_follower_kj_per_km_steady_kinetic_neutral);
}

struct Writer {
  std::ostream& os;
  void operator()(const std::string& s) const { binary_io::WriteString(os, s); }
  template <class T>
  void operator()(const T& v) const { binary_io::Write(os, v); }
};

struct Reader {
  std::istream& is;
  void operator()(std::string& s) const { s = binary_io::ReadString(is, "evaluation row"); }
  template <class T>
  void operator()(T& v) const { v = binary_io::Read<T>(is, "evaluation row"); }
};

}  // namespace

std::string CaseResultsToBytes(const std::vector<std::pair<std::size_t, CaseResult>>& rows) {
  std::ostringstream os;
  binary_io::Write<std::uint64_t>(os, rows.size());
  for (const auto& [index, row] : rows) {
    binary_io::Write<std::uint64_t>(os, index);
    VisitFields(row, Writer{os});
  }
  return os.str();
}

std::vector<std::pair<std::size_t, CaseResult>> CaseResultsFromBytes(const std::string& bytes) {
  std::istringstream is(bytes);
  const auto n = binary_io::Read<std::uint64_t>(is, "evaluation row count");
  if (n > bytes.size()) throw binary_io::SerializationError("evaluation rows: corrupt count");
  std::vector<std::pair<std::size_t, CaseResult>> rows(static_cast<std::size_t>(n));
  for (auto& [index, row] : rows) {
    index = static_cast<std::size_t>(binary_io::Read<std::uint64_t>(is, "evaluation row index"));
    VisitFields(row, Reader{is});
  }
  if (!binary_io::AtEnd(is)) throw binary_io::SerializationError("evaluation rows: trailing bytes");
  return rows;
}

}  // namespace ecodrive
