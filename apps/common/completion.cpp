#include "completion.h"

#include <cstdio>
#include <map>
#include <sstream>

#include <CLI/CLI.hpp>

#include "engine/error.h"

namespace raio::app {
namespace {

struct Hint {
  std::vector<std::string> choices;
  bool files = false;
};
std::map<const CLI::Option*, Hint>& hints() {
  static std::map<const CLI::Option*, Hint> h;
  return h;
}

std::vector<const CLI::App*> commands_of(const CLI::App& app) {
  std::vector<const CLI::App*> out;
  for (const CLI::App* s : const_cast<CLI::App&>(app).get_subcommands([](CLI::App*) { return true; })) out.push_back(s);
  return out;
}

bool takes_value(const CLI::Option* o) { return o->get_type_size_max() > 0; }

std::string join(const std::vector<std::string>& v, const char* sep = " ") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

std::vector<std::string> names_of(const CLI::Option* o) {
  std::vector<std::string> n;
  for (const auto& s : o->get_snames()) n.push_back("-" + s);
  for (const auto& l : o->get_lnames()) n.push_back("--" + l);
  return n;
}

// The bash case body for one command's words.
void bash_command(std::ostringstream& out, const CLI::App& cmd, const std::string& indent) {
  std::vector<std::string> all, files, plain;
  std::map<std::string, std::vector<std::string>> choices;
  bool positional = false;
  for (const CLI::Option* o : cmd.get_options()) {
    if (o->get_positional() && !o->nonpositional()) {
      positional = true;
      continue;
    }
    const auto n = names_of(o);
    all.insert(all.end(), n.begin(), n.end());
    if (!takes_value(o)) continue;
    const auto h = hints().find(o);
    const std::string pattern = join(n, "|");
    if (h != hints().end() && !h->second.choices.empty())
      choices[pattern] = h->second.choices;
    else if (h != hints().end() && h->second.files)
      files.push_back(pattern);
    else
      plain.push_back(pattern);
  }
  out << indent << "case \"$prev\" in\n";
  for (const auto& [pattern, c] : choices)
    out << indent << "  " << pattern << ") COMPREPLY=($(compgen -W \"" << join(c) << "\" -- \"$cur\")); return ;;\n";
  if (!files.empty()) out << indent << "  " << join(files, "|") << ") COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n";
  if (!plain.empty()) out << indent << "  " << join(plain, "|") << ") return ;;\n";
  out << indent << "esac\n";
  out << indent << "if [[ $cur == -* ]]; then\n";
  out << indent << "  COMPREPLY=($(compgen -W \"" << join(all) << "\" -- \"$cur\"))\n";
  out << indent << "else\n";
  out << indent << "  " << (positional ? "COMPREPLY=($(compgen -f -- \"$cur\"))" : "COMPREPLY=()") << "\n";
  out << indent << "fi\n";
}

// zsh's _arguments specs: "--opt[description]:value:action"; brackets and colons in the
// description would end it early.
std::string zsh_text(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '[') c = '(';
    if (c == ']') c = ')';
    if (c == '\'') {
      out += "'\\''";
      continue;
    }
    if (c == ':') {
      out += "\\:";
      continue;
    }
    out += c;
  }
  return out;
}

void zsh_command(std::ostringstream& out, const CLI::App& cmd, const std::string& indent) {
  out << indent << "_arguments -s \\\n";
  for (const CLI::Option* o : cmd.get_options()) {
    if (o->get_positional() && !o->nonpositional()) {
      out << indent << "  '*:" << zsh_text(o->get_name()) << ":_files' \\\n";
      continue;
    }
    const auto n = names_of(o);
    std::string action;
    if (takes_value(o)) {
      const auto h = hints().find(o);
      if (h != hints().end() && !h->second.choices.empty())
        action = ":value:(" + join(h->second.choices) + ")";
      else if (h != hints().end() && h->second.files)
        action = ":file:_files";
      else
        action = ":value: ";
    }
    const std::string desc = "[" + zsh_text(o->get_description()) + "]";
    if (n.size() == 1) {
      out << indent << "  '" << n[0] << desc << action << "' \\\n";
    } else {
      out << indent << "  '(" << join(n) << ")'{" << join(n, ",") << "}'" << desc << action << "' \\\n";
    }
  }
  out << indent << "  && return 0\n";
}

}  // namespace

CLI::Option* complete_choices(CLI::Option* option, std::vector<std::string> choices) {
  hints()[option].choices = std::move(choices);
  return option;
}

CLI::Option* complete_files(CLI::Option* option) {
  hints()[option].files = true;
  return option;
}

std::string bash_completion(const CLI::App& app) {
  const std::string name = app.get_name();
  std::string fn = "_" + name;
  for (char& c : fn)
    if (c == '-') c = '_';
  std::ostringstream out;
  out << "# bash completion for " << name << ", written by `" << name
      << (commands_of(app).empty() ? " --completion bash`" : " completion bash`") << " from its options\n";
  out << fn << "() {\n";
  out << "  local cur=\"${COMP_WORDS[COMP_CWORD]}\" prev=\"${COMP_WORDS[COMP_CWORD-1]}\" cmd=\"\" i\n";
  const auto cmds = commands_of(app);
  if (cmds.empty()) {
    bash_command(out, app, "  ");
  } else {
    std::vector<std::string> names;
    for (const CLI::App* c : cmds) names.push_back(c->get_name());
    out << "  for ((i = 1; i < COMP_CWORD; i++)); do\n";
    out << "    case \"${COMP_WORDS[i]}\" in " << join(names, "|") << ") cmd=${COMP_WORDS[i]}; break ;; esac\n";
    out << "  done\n";
    out << "  case \"$cmd\" in\n";
    out << "    \"\")\n";
    std::vector<std::string> top;
    for (const CLI::Option* o : app.get_options())
      for (const auto& n : names_of(o)) top.push_back(n);
    out << "      if [[ $cur == -* ]]; then COMPREPLY=($(compgen -W \"" << join(top) << "\" -- \"$cur\"))\n";
    out << "      else COMPREPLY=($(compgen -W \"" << join(names) << "\" -- \"$cur\")); fi\n";
    out << "      ;;\n";
    for (const CLI::App* c : cmds) {
      out << "    " << c->get_name() << ")\n";
      bash_command(out, *c, "      ");
      out << "      ;;\n";
    }
    out << "  esac\n";
  }
  out << "}\n";
  out << "complete -o filenames -F " << fn << " " << name << "\n";
  return out.str();
}

std::string zsh_completion(const CLI::App& app) {
  const std::string name = app.get_name();
  std::string fn = "_" + name;
  for (char& c : fn)
    if (c == '-') c = '_';
  std::ostringstream out;
  out << "#compdef " << name << "\n";
  out << "# zsh completion for " << name << ", written by `" << name
      << (commands_of(app).empty() ? " --completion zsh`" : " completion zsh`") << " from its options\n";
  out << fn << "() {\n";
  const auto cmds = commands_of(app);
  if (cmds.empty()) {
    zsh_command(out, app, "  ");
  } else {
    out << "  local curcontext=\"$curcontext\" state line\n";
    out << "  local -a commands\n";
    out << "  commands=(\n";
    for (const CLI::App* c : cmds) out << "    '" << c->get_name() << ":" << zsh_text(c->get_description()) << "'\n";
    out << "  )\n";
    out << "  _arguments -C '(- *)--help[Print help]' '(- *)--version[Print the version]' '1: :->command' '*:: :->args' && return 0\n";
    out << "  case $state in\n";
    out << "    command) _describe -t commands 'command' commands ;;\n";
    out << "    args)\n";
    out << "      case $line[1] in\n";
    for (const CLI::App* c : cmds) {
      out << "        " << c->get_name() << ")\n";
      zsh_command(out, *c, "          ");
      out << "          ;;\n";
    }
    out << "      esac\n";
    out << "      ;;\n";
    out << "  esac\n";
  }
  out << "}\n";
  out << fn << " \"$@\"\n";
  return out.str();
}

void add_completion(CLI::App& app) {
  auto shell = std::make_shared<std::string>();
  auto print = [&app, shell] {
    const std::string text = *shell == "bash" ? bash_completion(app) : zsh_completion(app);
    std::fwrite(text.data(), 1, text.size(), stdout);
  };
  if (app.get_subcommands([](CLI::App*) { return true; }).empty()) {
    // No commands: an option that prints and ends the program before anything else runs.
    app.add_option_function<std::string>(
           "--completion",
           [&app, shell](const std::string& v) {
             *shell = v;
             const std::string text = v == "bash" ? bash_completion(app) : zsh_completion(app);
             std::fwrite(text.data(), 1, text.size(), stdout);
             throw CLI::Success();
           },
           "Print a shell completion script (bash or zsh) and exit")
        ->check(CLI::IsMember({"bash", "zsh"}));
    return;
  }
  CLI::App* cmd = app.add_subcommand("completion", "Print a shell completion script: bash or zsh");
  complete_choices(cmd->add_option("shell", *shell, "bash or zsh")->required()->check(CLI::IsMember({"bash", "zsh"})),
                   {"bash", "zsh"});
  cmd->callback(print);
}

}  // namespace raio::app
