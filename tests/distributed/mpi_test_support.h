#pragma once
// Helpers of the distributed tests: run the real `ecodrive` binary, alone (also with --jobs N)
// or under a real `mpirun --oversubscribe -n K` (the flags OpenMPI needs as root are set in
// the environment).

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ecodrive::testing_support {

inline const std::string kEcodrive = std::string(ECODRIVE_BINARY_DIR) + "/bin/ecodrive";

/// Single-quoted for /bin/sh.
inline std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// "mpirun --oversubscribe -n K " (builds without MPI have no ECODRIVE_MPIEXEC: no test there
/// asks for ranks).
inline std::string MpiexecPrefix(int ranks) {
#ifdef ECODRIVE_MPIEXEC
  return std::string(ECODRIVE_MPIEXEC) + " --oversubscribe -n " + std::to_string(ranks) + " ";
#else
  (void)ranks;
  throw std::logic_error("this build has no MPI");
#endif
}

/// Runs `PROGRAM ARGS...` (ranks = 0: directly; else under mpirun -n ranks), output to
/// `log`; returns the exit code.
inline int RunProgram(const std::string& program, const std::vector<std::string>& args, int ranks,
                      const std::filesystem::path& log) {
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  ::setenv("OPENBLAS_NUM_THREADS", "1", 1);
  std::string cmd;
  if (ranks > 0) cmd = MpiexecPrefix(ranks);
  cmd += ShellQuote(program);
  for (const auto& a : args) cmd += " " + ShellQuote(a);
  cmd += " > " + ShellQuote(log.string()) + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Runs `ecodrive ARGS...` as RunProgram does.
inline int RunEcodrive(const std::vector<std::string>& args, int ranks, const std::filesystem::path& log) {
  return RunProgram(kEcodrive, args, ranks, log);
}

inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// CSV lines split into cells.
inline std::vector<std::vector<std::string>> CsvCells(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace ecodrive::testing_support
