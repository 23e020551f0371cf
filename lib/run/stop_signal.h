#pragma once
/// @file Graceful stop on SIGINT/SIGTERM/SIGHUP: the handler only sets a flag; the training loop
/// polls it at safe points (between vectorised steps), writes a checkpoint and returns.
///
/// Exit codes of `ecodrive train` (documented in its --help): 0 when every episode is done,
/// 128 + signal (130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP) after a stop that wrote its checkpoint, so
/// scripts can tell "finished" from "interrupted but resumable".

namespace ecodrive {

/// Installs the handlers (idempotent). A second signal while a stop is pending restores
/// the default action, so pressing Ctrl-C twice still kills a stuck process.
void InstallStopHandlers();
/// True once SIGINT, SIGTERM or SIGHUP arrived (or RequestStop was called).
bool StopRequested();
/// The signal that asked for the stop (0 if none or requested programmatically).
int StopSignalNumber();
/// Programmatic stop (tests, embedding); `signal` is reported by StopSignalNumber.
void RequestStop(int signal = 0);
/// Clears the flag (tests; a new training session in the same process).
void ClearStopRequest();

}  // namespace ecodrive
