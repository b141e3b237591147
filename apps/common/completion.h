// Shell completion generated from the command line's own definition (CLI11's App), so it can
// never drift from the options: bash and zsh scripts listing every command and option, the
// choices of options that have them and files where a path goes. The build writes them with
// `raio completion bash|zsh` (`raio-view --completion bash|zsh`) and installs them.
#pragma once
#include <string>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace raio::app {

// Completion hints for an option's value (recorded once, when the option is made).
CLI::Option* complete_choices(CLI::Option* option, std::vector<std::string> choices);
CLI::Option* complete_files(CLI::Option* option);

std::string bash_completion(const CLI::App& app);
std::string zsh_completion(const CLI::App& app);

// `APP completion bash|zsh` when the app has commands, else `APP --completion bash|zsh`.
void add_completion(CLI::App& app);

}  // namespace raio::app
