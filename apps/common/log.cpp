#include "log.h"

#include <cstdio>

#include <CLI/CLI.hpp>

#include "completion.h"

namespace raio::app {
namespace {
LogLevel g_level = LogLevel::info;
std::string g_program = "raio";

void emit(LogLevel level, const char* tag, const std::string& text) {
  if (!log_enabled(level)) return;
  std::fprintf(stderr, "%s: %s%s\n", g_program.c_str(), tag, text.c_str());
}
}  // namespace

void set_log_level(LogLevel level) { g_level = level; }
LogLevel log_level() { return g_level; }
bool log_enabled(LogLevel level) { return int(level) <= int(g_level); }
void set_log_program(std::string name) { g_program = std::move(name); }
const std::string& log_program() { return g_program; }

void log_warning(const std::string& text) { emit(LogLevel::warning, "warning: ", text); }
void log_note(const std::string& text) { emit(LogLevel::info, "note: ", text); }
void log_debug(const std::string& text) { emit(LogLevel::debug, "debug: ", text); }
void log_info(const std::string& text) { emit(LogLevel::info, "", text); }

void add_log_options(CLI::App& cmd) {
  auto* quiet = cmd.add_flag_callback(
      "-q,--quiet", [] { set_log_level(LogLevel::warning); },
      "No progress, notes or summary; warnings and errors still show (= --log-level warning)");
  const std::vector<std::pair<std::string, LogLevel>> levels = {
      {"error", LogLevel::error}, {"warning", LogLevel::warning}, {"info", LogLevel::info}, {"debug", LogLevel::debug}};
  auto* level = cmd.add_option_function<std::string>(
         "--log-level",
         [levels](const std::string& v) {
           for (const auto& [name, level] : levels)
             if (v == name) set_log_level(level);
         },
         "What to print on stderr: error, warning, info (default: notes and progress) or debug")
      ->check(CLI::IsMember({"error", "warning", "info", "debug"}))
      ->excludes(quiet);
  complete_choices(level, {"error", "warning", "info", "debug"});
}

}  // namespace raio::app
