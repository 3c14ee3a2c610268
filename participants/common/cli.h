#ifndef EVOLOOP_PARTICIPANTS_COMMON_CLI_H_
#define EVOLOOP_PARTICIPANTS_COMMON_CLI_H_

#include <functional>
#include <string>

namespace CLI {
class App;
}

namespace evoloop {

// Adds --log-level to an application; SetUpLogging applies it.
void AddLoggingFlags(CLI::App& app, std::string& level);

// One logging set-up for every executable: spdlog to stderr, "[time] [program] [level] text".
// Throws std::invalid_argument for an unknown level name.
void SetUpLogging(const std::string& program, const std::string& level);

// Parses the command line and runs body. A bad command line gives one error line and exit
// code 2; an exception from body gives one error line and exit code 1; --help exits 0.
int RunMain(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

}  // namespace evoloop

#endif  // EVOLOOP_PARTICIPANTS_COMMON_CLI_H_
