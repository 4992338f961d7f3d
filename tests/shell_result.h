// Running a command as a user would, for the command-line tests: its exit status and everything
// it printed (stdout and stderr together).
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace tofguard::test {

struct Result {
  int status = -1;     // the exit status, -1 if it did not exit normally
  std::string output;  // stdout and stderr
};

inline Result Shell(const std::string& command) {
  Result r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer;
  size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

#ifdef TOFGUARD_BINARY
// The tofguard binary under test with `args`.
inline Result Tofguard(const std::string& args) {
  return Shell(std::string(TOFGUARD_BINARY) + " " + args);
}

// The same for a command that draws through OpenGL (snapshot, monitor). Mesa's driver leaves
// blocks referenced only from its own globals, which eglTerminate unloads, so LeakSanitizer
// would report them at exit; leak checking is off for this one process (CMakeLists.txt does the
// same for the monitor tests). Without a sanitizer the variable is ignored.
inline Result TofguardDrawing(const std::string& args) {
  return Shell("ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 " + std::string(TOFGUARD_BINARY) +
               " " + args);
}
#endif

}  // namespace tofguard::test
