// The command-line tools' main(): parse, run, and turn every failure into one line on stderr
// and the conventional exit status: 0 done (and --help, --version), 2 a usage error (an
// unknown command or option, with a "did you mean" suggestion; a missing or malformed value; a
// value out of range, raio::UsageError), 1 any other error (a missing file, a failed render).
#pragma once
#include <stdexcept>
#include <string>

namespace CLI {
class App;
}

namespace raio::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;
inline constexpr int kExitUsage = 2;

// Ends a command with a status other than 0, 1, 2 after printing "PROGRAM: message" (not an
// error: an interrupted render that still wrote its image exits 128 + the signal's number).
class ExitStatus : public std::runtime_error {
 public:
  ExitStatus(int code, const std::string& message) : std::runtime_error(message), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

// Parses argv into app (its callbacks run the command) and maps failures as above. Unknown
// commands and options are found before CLI11 parses, so the message names them and the
// nearest valid name: "raio: error: render: unknown option --samples (did you mean --spp?)".
int run_cli(CLI::App& app, int argc, char** argv);

}  // namespace raio::app
