#pragma once
// Running a helper program (the matplotlib plot scripts) without a shell: the program and its
// arguments go to posix_spawn as a vector, so no character of a user's string (an output
// folder named "x'; rm -rf ~; '") is ever interpreted. Its output goes to /dev/null; the
// caller gets the exit status and decides what to say.
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <string>
#include <vector>

extern char** environ;

namespace blastgran {

/// Result of a spawned program: `started` is false when it could not be run at all (missing
/// executable); `exit_code` is its status when it exited normally, -1 when a signal ended it.
struct ProgramResult {
  bool started = false;
  int exit_code = -1;
  bool ok() const { return started && exit_code == 0; }
};

/// Runs `argv[0]` (an absolute path: no PATH search) with the arguments `argv[1..]`, stdout and
/// stderr discarded, and waits for it.
inline ProgramResult run_program(const std::vector<std::string>& argv) {
  ProgramResult result;
  if (argv.empty()) return result;
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));  // posix_spawn's signature
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", 01 /* O_WRONLY */, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", 01 /* O_WRONLY */, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return result;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return result;
  // glibc's posix_spawn reports an exec failure as exit status 127 of the child.
  result.started = !(WIFEXITED(status) && WEXITSTATUS(status) == 127);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace blastgran
