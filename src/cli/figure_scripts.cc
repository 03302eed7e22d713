#include "cli/figure_scripts.h"

#include <spawn.h>
#include <sys/wait.h>

#include <stdexcept>

extern char** environ;

namespace curious::experiments {

int run_figure_script(const std::string& script, const std::vector<std::string>& args,
                      const std::string& python) {
  std::vector<std::string> words = {python, std::string(CURIOUS_SOURCE_DIR) + "/scripts/" + script};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  // No shell in between: run directories with spaces or quotes reach the script as given.
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    throw std::runtime_error("cannot run " + python + " (is python3-matplotlib installed?)");
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace curious::experiments
