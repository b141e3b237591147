// The conventions a user of pbrt, Mitsuba or git expects from raio and raio-view (issue 13
// point 3): exit 0 / 1 (an error) / 2 (a usage error, with "did you mean"), -q that hides
// notes but never warnings, --log-level, --version's facts, and completion scripts and man
// pages generated from the options themselves.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "cpu/cpu_intersect.h"
#include "engine/version.h"
#include "support/gltf_writer.h"
#include "support/render_helpers.h"

namespace fs = std::filesystem;
using raio::test::run_command;
using raio::test::run_raio;

namespace {

const std::string kView = RAIO_BINARY_DIR "/apps/raio-view/raio-view";
const fs::path kShare = RAIO_BINARY_DIR "/apps/share";

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

int count_lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

// A usage error: exit 2, one line, the expected words.
void expect_usage_error(const raio::test::CommandResult& r, const std::string& what, const std::string& args) {
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
  EXPECT_EQ(count_lines(r.out), 1) << args << "\n" << r.out;
  EXPECT_TRUE(has(r.out, what)) << args << "\n" << r.out;
}

// What bash offers for the words typed so far (the last one is being completed).
std::string bash_complete(const fs::path& script, const std::string& function, const std::string& words) {
  std::istringstream in(words);
  int n = 0;
  for (std::string w; in >> w;) ++n;
  const bool trailing_space = !words.empty() && words.back() == ' ';
  const int cword = trailing_space ? n : n - 1;
  const std::string cmd = "bash -c 'source " + script.string() + "; COMP_WORDS=(" + words + (trailing_space ? "\"\"" : "") +
                          "); COMP_CWORD=" + std::to_string(cword) + "; " + function + "; echo \"${COMPREPLY[*]}\"'";
  return run_command(cmd).out;
}

}  // namespace

TEST(CliConventions, VersionNamesBuildCpuAndVulkan) {
  for (const std::string program : {"raio", "raio-view"}) {
    auto r = run_command((program == "raio" ? std::string(RAIO_EXE) : kView) + " --version");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    // The first line is what scripts compare: program, version, commit.
    std::smatch m;
    const std::string first = r.out.substr(0, r.out.find('\n'));
    ASSERT_TRUE(std::regex_match(first, m, std::regex(program + " ([0-9.]+) \\(git ([0-9a-f]{12}(-dirty)?|unknown)\\)")))
        << first;
    EXPECT_EQ(m[1].str(), raio::version());
    if (m[2].str() != "unknown") {
      // The revision is a commit of this repository.
      const std::string rev = m[2].str().substr(0, 12);
      EXPECT_EQ(run_command("git -C " RAIO_SOURCE_DIR " cat-file -e " + rev + "^{commit}").exit_code, 0) << rev;
    }
    EXPECT_TRUE(has(r.out, "\nbuild: " + raio::build_type() + ", ")) << r.out;
    EXPECT_TRUE(has(r.out, "\ncpu: x86-64")) << r.out;
    // The widest path the CPU runs (the backend picks it at run time).
    const char* path = raio::cpu::cpu_has_avx512() ? "AVX-512" : raio::cpu::cpu_has_avx2() ? "AVX2" : "SSE2";
    EXPECT_TRUE(has(r.out, std::string("traversal ") + path + " (")) << r.out;
    EXPECT_TRUE(std::regex_search(r.out, std::regex("\nvulkan: loader [0-9]+\\.[0-9]+"))) << r.out;
    // lavapipe is the driver in the test environment: its name and version are printed.
    EXPECT_TRUE(std::regex_search(r.out, std::regex("vulkan device 0: .*, driver .+, Vulkan 1\\.[0-9]+"))) << r.out;
  }
}

TEST(CliConventions, UsageErrorsExitTwoWithSuggestion) {
  const std::string o = " --backend cpu -o /tmp/raio-conventions-never.png";
  struct Case {
    std::string args, what;
  };
  const std::vector<Case> cases = {
      {"rendr paper:f9", "unknown command 'rendr' (did you mean render?)"},
      {"prfile", "(did you mean profile?)"},
      {"render paper:f9 --samples 4" + o, "unknown option --samples (did you mean --spp?)"},
      {"render paper:f9 --spq 4" + o, "(did you mean --spp?)"},
      {"render paper:f9 --nthreads 2" + o, "(did you mean --threads?)"},
      {"render paper:f9 --widht 8" + o, "(did you mean --width?)"},
      {"--verison", "(did you mean --version?)"},
      {"", "a command is required (render, info, profile, completion)"},
      {"render paper:f9 --spp" + o, "--spp"},
      {"render paper:f9 --spp four" + o, "--spp"},
      {"render paper:f9 --width 0" + o, "--width"},
      {"render paper:f9 --ambient -1" + o, "--ambient"},
      {"render paper:f9 --threads 5000" + o, "--threads"},
      {"render paper:f9 --camera -2" + o, "--camera"},
      {"render paper:f9 --intersect watertigth" + o, "(did you mean watertight?)"},
      {"render paper:f9 --accel bhv" + o, "(did you mean bvh?)"},
      {"render paper:f9 -q --log-level debug" + o, "--log-level"},
      {"render paper:f9 --log-level chatty" + o, "--log-level"},
      {"render paper:f9 -o /tmp/raio-conventions.bmpx", "format"},
      {"profile --suite papr", "(did you mean paper?)"},
      {"completion fish", "fish"},
  };
  for (const auto& c : cases) expect_usage_error(run_raio(c.args), c.what, c.args);
  EXPECT_FALSE(fs::exists("/tmp/raio-conventions-never.png"));
  // A word nothing resembles gets no guess.
  auto r = run_raio("render paper:f9 --zzzzzzzz 1" + o);
  expect_usage_error(r, "unknown option --zzzzzzzz; see raio render --help", "--zzzzzzzz");
  EXPECT_FALSE(has(r.out, "did you mean"));
  // The preview follows the same conventions.
  expect_usage_error(run_command(kView + " --sp 3"), "unknown option --sp (did you mean --spp?)", "raio-view --sp");
  expect_usage_error(run_command(kView + " --depth 1000 --frames 1 --screenshot /tmp/raio-conventions-never.png"), "--depth",
                     "raio-view --depth 1000");
}

TEST(CliConventions, OtherErrorsExitOneAndHelpExitsZero) {
  const auto dir = raio::test::temp_dir("conventions-errors");
  auto r = run_raio("render " + (dir / "missing.gltf").string() + " --backend cpu -o " + (dir / "x.png").string());
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(has(r.out, "missing.gltf")) << r.out;
  for (const char* args : {"--help", "render --help", "profile --help", "completion --help"})
    EXPECT_EQ(run_raio(args).exit_code, 0) << args;
  EXPECT_EQ(run_command(kView + " --help").exit_code, 0);
}

TEST(CliConventions, QuietHidesNotesButNotWarnings) {
  const auto dir = raio::test::temp_dir("conventions-log");
  // One good triangle and one zero-area one: the loader warns that it dropped it.
  raio::test::GltfWriter w;
  const int pos = w.add_vec3({{-1, -1, -3}, {1, -1, -3}, {0, 1, -3}, {0, 0, -3}, {1, 1, -3}, {2, 2, -3}});
  w.add_node({{"mesh", w.add_mesh(nlohmann::json::array({raio::test::GltfWriter::primitive(pos)}))}});
  raio::test::write_text(dir / "warn.gltf", w.gltf_text());
  const std::string base = "render " + (dir / "warn.gltf").string() + " --width 8 --height 8 --backend cpu -o " +
                           (dir / "x.png").string();
  const std::string warning = "raio: warning: " + (dir / "warn.gltf").string() + ": dropped 1 zero-area";

  auto normal = run_raio(base);
  ASSERT_EQ(normal.exit_code, 0) << normal.out;
  EXPECT_TRUE(has(normal.out, warning)) << normal.out;
  EXPECT_TRUE(has(normal.out, "raio: note: ")) << normal.out;
  EXPECT_TRUE(has(normal.out, "Mrays/s")) << normal.out;
  EXPECT_FALSE(has(normal.out, "debug:")) << normal.out;

  for (const char* quiet : {" -q", " --quiet", " --log-level warning"}) {
    auto q = run_raio(base + quiet);
    ASSERT_EQ(q.exit_code, 0) << q.out;
    EXPECT_EQ(q.out, warning + " and 0 non-finite triangles\n") << quiet;
  }
  auto e = run_raio(base + " --log-level error");
  ASSERT_EQ(e.exit_code, 0) << e.out;
  EXPECT_EQ(e.out, "");

  auto d = run_raio(base + " --log-level debug");
  ASSERT_EQ(d.exit_code, 0) << d.out;
  EXPECT_TRUE(has(d.out, warning)) << d.out;
  EXPECT_TRUE(has(d.out, "raio: debug: " + (dir / "warn.gltf").string() + ": loaded in ")) << d.out;
  EXPECT_TRUE(has(d.out, "raio: debug: pass intersect")) << d.out;
  EXPECT_TRUE(has(d.out, "Mrays/s")) << d.out;
}

TEST(CliConventions, ThreadsBeyondTheHardwareAreClampedWithANote) {
  const auto dir = raio::test::temp_dir("conventions-threads");
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  auto r = run_raio("render paper:f9 --width 8 --height 8 --backend cpu --threads 1000 -o " + (dir / "x.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "raio: note: --threads 1000: clamped to " + std::to_string(hw))) << r.out;
  EXPECT_TRUE(has(r.out, std::to_string(hw) + " threads)")) << r.out;
}

TEST(CliConventions, CompletionScriptsAndManPages) {
  // Generated by the build into the installed layout.
  const fs::path bash = kShare / "bash-completion/completions/raio";
  const fs::path zsh = kShare / "zsh/site-functions/_raio";
  ASSERT_TRUE(fs::exists(bash));
  ASSERT_TRUE(fs::exists(zsh));
  ASSERT_TRUE(fs::exists(kShare / "bash-completion/completions/raio-view"));
  ASSERT_TRUE(fs::exists(kShare / "zsh/site-functions/_raio-view"));
  // The same text the command prints now.
  std::ifstream f(bash);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(run_raio("completion bash").out, text);
  EXPECT_EQ(run_command("bash -n " + bash.string()).exit_code, 0);
  if (run_command("command -v zsh").exit_code == 0) {
    EXPECT_EQ(run_command("zsh -n " + zsh.string()).exit_code, 0);
  }
  EXPECT_TRUE(has(run_raio("completion zsh").out, "#compdef raio\n"));

  // bash offers what the options define.
  EXPECT_EQ(bash_complete(bash, "_raio", "raio ren"), "render\n");
  EXPECT_EQ(bash_complete(bash, "_raio", "raio "), "render info profile completion\n");
  EXPECT_EQ(bash_complete(bash, "_raio", "raio render --sp"), "--spp\n");
  EXPECT_EQ(bash_complete(bash, "_raio", "raio render --backend "), "auto cpu vulkan all cpu,vulkan\n");
  EXPECT_EQ(bash_complete(bash, "_raio", "raio render --tonemap a"), "agx\n");
  EXPECT_EQ(bash_complete(bash, "_raio", "raio render --log-level "), "error warning info debug\n");
  EXPECT_EQ(bash_complete(bash, "_raio", "raio render --output /nonexistent-dir/"), "\n");  // files: none there
  EXPECT_EQ(bash_complete(bash, "_raio", "raio profile --ch"), "--chart\n");
  EXPECT_EQ(bash_complete(kShare / "bash-completion/completions/raio-view", "_raio_view", "raio-view --scr"),
            "--screenshot\n");

  // help2man's pages: one per command, each listing that command's options.
  if (run_command("command -v help2man").exit_code == 0) {
    const fs::path man = kShare / "man/man1";
    for (const char* page : {"raio.1", "raio-render.1", "raio-profile.1", "raio-info.1", "raio-view.1"})
      EXPECT_TRUE(fs::exists(man / page)) << page;
    std::ifstream m(man / "raio-render.1");
    const std::string page((std::istreambuf_iterator<char>(m)), std::istreambuf_iterator<char>());
    EXPECT_TRUE(has(page, "\\-\\-spp")) << "raio-render.1 lacks --spp";
    EXPECT_TRUE(has(page, "\\-\\-log\\-level")) << "raio-render.1 lacks --log-level";
  }
}
