// The command-line tools' main(): parse, run, and turn every failure into one line on stderr
// and the conventional exit status: 0 done (and --help, --version), 2 a usage error (an
// unknown command or option, with a "did you mean" suggestion; a missing or malformed value; a
// value out of range, raio::UsageError), 1 any other error (a missing file, a failed render).
#pragma once

namespace CLI {
class App;
}

namespace raio::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;
inline constexpr int kExitUsage = 2;

// Parses argv into app (its callbacks run the command) and maps failures as above. Unknown
// commands and options are found before CLI11 parses, so the message names them and the
// nearest valid name: "raio: error: render: unknown option --samples (did you mean --spp?)".
int run_cli(CLI::App& app, int argc, char** argv);

}  // namespace raio::app
