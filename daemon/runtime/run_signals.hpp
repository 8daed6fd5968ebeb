// Signals of a running daemon: SIGTERM and SIGINT stop it, SIGHUP reloads its config. They are
// blocked in every thread and read from one signalfd by the supervisor, so no handler ever runs
// on a real-time thread.
#pragma once

#include <signal.h>

#include <memory>
#include <string>

#include "config/orientd_config.hpp"
#include "daemon/sources/sim_sources.hpp"

namespace orientd {

sigset_t run_signals();
// Blocks them in the calling thread (and every thread it starts later); Runtime::run reads them
// from a signalfd. Call it first thing in a command that runs the daemon.
bool block_stop_signals();
const char* signal_name(int sig);

// Simulates the run on a start-up thread while this one watches the signals (blocked, read from
// sig_fd) and tells systemd that start-up is progressing: the world of a 2 h run takes tens of
// seconds here and minutes on a slow or emulated machine. Returns null, with the signal's name in
// `stop`, when SIGTERM or SIGINT came first; the generation then ends within a few ms.
std::unique_ptr<SimWorld> generate_world_until_signal(const OrientdConfig& cfg, int sig_fd, std::string& stop);

}  // namespace orientd
