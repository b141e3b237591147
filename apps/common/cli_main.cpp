#include "cli_main.h"

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "engine/error.h"
#include "log.h"
#include "suggest.h"

namespace raio::app {
namespace {

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

bool is_number(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end && *end == '\0' && end != s.c_str();
}

std::vector<std::string> option_names(const CLI::App& cmd) {
  std::vector<std::string> names;
  for (const CLI::Option* o : cmd.get_options()) {
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
    for (const auto& s : o->get_snames()) names.push_back("-" + s);
  }
  return names;
}

std::vector<std::string> long_names(const CLI::App& cmd) {
  std::vector<std::string> names;
  for (const CLI::Option* o : cmd.get_options())
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
  return names;
}

struct Located {
  CLI::App* cmd = nullptr;  // the subcommand the arguments are for (or the app itself)
  std::string label;        // "raio render" for messages
};

// The usage errors CLI11 would report less helpfully: an unknown command, an unknown option.
// Throws UsageError with the suggestion; returns where the arguments go otherwise.
Located prescan(CLI::App& app, int argc, char** argv) {
  Located at{&app, app.get_name()};
  int i = 1;
  const auto subs = app.get_subcommands([](CLI::App*) { return true; });
  if (!subs.empty()) {
    std::vector<std::string> names;
    for (CLI::App* s : subs) names.push_back(s->get_name());
    // Options of the app itself (--help, --version) may come before the command.
    while (i < argc && argv[i][0] == '-') {
      const std::string a = argv[i];
      if (a == "--") break;
      const std::string name = a.substr(0, a.find('='));
      bool known = false;
      for (const auto& n : option_names(app)) known = known || n == name;
      if (!known) throw UsageError("", "unknown option " + name + did_you_mean(name, long_names(app)) + "; see " +
                                           app.get_name() + " --help");
      ++i;
    }
    if (i >= argc) return at;  // CLI11 reports the missing command (or prints help)
    const std::string word = argv[i];
    CLI::App* sub = nullptr;
    for (CLI::App* s : subs)
      if (s->check_name(word)) sub = s;
    if (!sub) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw UsageError("", "unknown command '" + word + "'" + did_you_mean(word, names) + "; commands: " + list);
    }
    at = {sub, app.get_name() + " " + sub->get_name()};
    ++i;
  }
  const std::vector<std::string> names = option_names(*at.cmd);
  for (; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") break;
    // Positional, "-", or a value opening with a minus sign: a negative number or a list such as
    // --crop -1,0,4,4 (which the option then refuses, naming itself). No option name starts with a digit.
    if (a.size() < 2 || a[0] != '-' || is_number(a) || std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.')
      continue;
    std::string name;
    if (a[1] == '-') {
      name = a.substr(0, a.find('='));
    } else {
      name = a.substr(0, 2);  // -q, -ofile
    }
    bool known = false;
    for (const auto& n : names) known = known || n == name;
    if (!known)
      throw UsageError(at.cmd == &app ? "" : at.cmd->get_name(),
                       "unknown option " + name + did_you_mean(name, long_names(*at.cmd)) + "; see " + at.label +
                           " --help");
  }
  return at;
}

int fail(int code, const std::string& text) {
  std::fprintf(stderr, "%s: error: %s\n", log_program().c_str(), one_line(text).c_str());
  return code;
}

}  // namespace

int run_cli(CLI::App& app, int argc, char** argv) {
  set_log_program(app.get_name());
  Located at{&app, app.get_name()};
  try {
    at = prescan(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::RequiredError& e) {
    // CLI11's words for a missing command, which prescan leaves to it.
    if (std::string(e.what()).find("subcommand") != std::string::npos) {
      std::string list;
      for (CLI::App* s : app.get_subcommands([](CLI::App*) { return true; }))
        list += (list.empty() ? "" : ", ") + s->get_name();
      return fail(kExitUsage, "a command is required (" + list + "); see " + app.get_name() + " --help");
    }
    return fail(kExitUsage, std::string(e.what()) + "; see " + at.label + " --help");
  } catch (const CLI::ParseError& e) {
    return fail(kExitUsage, std::string(e.what()) + "; see " + at.label + " --help");
  } catch (const ExitStatus& e) {
    std::fprintf(stderr, "%s: %s\n", log_program().c_str(), one_line(e.what()).c_str());
    return e.code();
  } catch (const UsageError& e) {
    return fail(kExitUsage, e.what());
  } catch (const Error& e) {
    return fail(kExitError, e.what());
  } catch (const std::bad_alloc&) {
    return fail(kExitError, "out of memory");
  } catch (const std::exception& e) {
    return fail(kExitError, e.what());
  }
  return kExitOk;
}

}  // namespace raio::app
