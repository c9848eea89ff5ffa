#pragma once
// Running the freeway executable (FREEWAY_BINARY) from the command-line tests.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace freeway::testing {

struct Result {
  int code = -1;
  std::string out;  // stdout and stderr, in order
};

/// `freeway ARGS` through the shell, with its exit code and everything it printed.
inline Result run(const std::string& args) {
  Result r;
  const std::string cmd = std::string(FREEWAY_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace freeway::testing
