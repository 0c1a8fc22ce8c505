#pragma once
// SIGINT, SIGTERM and SIGHUP in the driver: the handler only records the signal; the step loop
// (run, resume) or the packer's progress callback (pack, and a run's set-up) notices it and stops
// cleanly. The first delivery resets the handler (SA_RESETHAND), so a second ^C ends the
// program at once.
#include <blastgran/core/error.hpp>
#include <blastgran/pack/radius_expansion.hpp>

#include <fmt/core.h>

#include <csignal>
#include <cstdio>
#include <string>

namespace blastgran::driver {

inline volatile std::sig_atomic_t stop_signal = 0;

extern "C" inline void on_stop_signal(int signal) {
  stop_signal = signal;
}

inline void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART | SA_RESETHAND;  // an interrupted write or fsync resumes
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal, &action, nullptr);
}

inline const char* signal_name(int signal) {
  return signal == SIGINT    ? "SIGINT"
         : signal == SIGTERM ? "SIGTERM"
         : signal == SIGHUP  ? "SIGHUP"
                             : "a signal";
}

/// The packer's progress callback: a line rewritten in place on a terminal, and Interrupted
/// (exit 128 + signal) when a stop signal has come, with `what` ("pack", "run") and `outcome`
/// ("nothing written") in its one-line message.
inline pack::PackProgressCallback packing_progress(const std::string& what, const std::string& label,
                                                   bool tty, const std::string& outcome) {
  return [what, label, tty, outcome](const pack::PackProgress& p) {
    if (const int signal = stop_signal) {
      if (tty) fmt::print(stderr, "\r\033[K");
      throw Interrupted(
          signal, fmt::format("{}: interrupted by {} at relaxation step {} (phi {:.4f} of {}, "
                              "{:.1f} s); {}",
                              what, signal_name(signal), p.steps, p.phi, p.phi_target, p.wall_s, outcome));
    }
    if (!tty) return;
    fmt::print(stderr, "\r\033[K{}: packing phi {:.4f} of {}, {} grains, step {}, {:.0f} s", label, p.phi,
               p.phi_target, p.grains, p.steps, p.wall_s);
    std::fflush(stderr);
  };
}

}  // namespace blastgran::driver
