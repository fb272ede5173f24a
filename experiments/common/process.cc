#include "common/process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <system_error>

#include "vfa/atomic_file.h"

extern char** environ;

namespace vfa::experiments {

int RunLogged(const std::vector<std::string>& argv, const std::string& log_path) {
  if (argv.empty()) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = argv[0].find('/') == std::string::npos
                          ? posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ)
                          : posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool RenderPngWithGnuplot(const std::string& script, const std::string& png_path,
                          std::string* message) {
  const std::string script_path = png_path + ".gp";
  const std::string log_path = png_path + ".gnuplot.log";
  const std::string temporary = png_path + ".tmp";
  WriteFileAtomically(script_path, script);
  const int status = RunLogged({"gnuplot", script_path}, log_path);
  std::error_code ignored;
  if (status != 0 || !std::filesystem::exists(temporary) ||
      std::filesystem::file_size(temporary, ignored) == 0) {
    std::filesystem::remove(temporary, ignored);
    std::string detail;
    std::ifstream log(log_path);
    for (std::string line; std::getline(log, line);) {
      if (!line.empty()) detail = line;
    }
    if (message != nullptr) {
      *message = status == -1 ? "gnuplot not found on PATH (Debian package gnuplot-nox)"
                              : "gnuplot failed on " + script_path + ": " + detail;
    }
    return false;
  }
  std::filesystem::rename(temporary, png_path);
  std::filesystem::remove(log_path, ignored);
  if (message != nullptr) message->clear();
  return true;
}

}  // namespace vfa::experiments
