// What the command-line tools print besides their results, by level: errors, warnings
// (always shown unless --log-level error: -q never hides them), notes and progress (info, the
// default), debug. One process runs one command, so the level is process-wide.
#pragma once
#include <string>

namespace CLI {
class App;
}

namespace raio::app {

enum class LogLevel { error = 0, warning = 1, info = 2, debug = 3 };

void set_log_level(LogLevel level);
LogLevel log_level();
bool log_enabled(LogLevel level);
// The program name in front of every line ("raio", "raio-view").
void set_log_program(std::string name);
const std::string& log_program();

// "PROGRAM: warning: TEXT" (warning), "PROGRAM: note: TEXT" (info), "PROGRAM: debug: TEXT",
// each on stderr when its level is enabled.
void log_warning(const std::string& text);
void log_note(const std::string& text);
void log_debug(const std::string& text);
// An info line without a tag ("raio: backend cpu (...)").
void log_info(const std::string& text);

// -q,--quiet (= --log-level warning) and --log-level error|warning|info|debug on cmd.
void add_log_options(CLI::App& cmd);

}  // namespace raio::app
