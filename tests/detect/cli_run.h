// Test helper: run the camruler program with arguments, capturing its exit code and output.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace camruler::detect {

struct CliRun {
  int code = -1;
  std::string output;  // stdout and stderr
};

inline CliRun run_camruler(const std::string& args) {
  CliRun r;
  FILE* pipe = popen((std::string(CAMRULER_BINARY) + " " + args + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) r.output += buffer;
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace camruler::detect
