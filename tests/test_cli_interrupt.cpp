// Time limits and interruption from the command line (issue 13 point 6): --time-limit ends
// after the last whole sample pass that fits and writes the image with the samples reached in
// its metadata; the first SIGINT or SIGTERM does the same and exits 128 + the signal; a second
// one ends the process at once. Never a half-written file or a temporary left behind.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include "support/render_helpers.h"

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// raio with default signal dispositions (a shell's background job would ignore SIGINT), its
// stdout and stderr in `log`.
pid_t spawn_raio(const std::vector<std::string>& args, const fs::path& log) {
  fs::remove(log);  // a previous run's log would say the render had started
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(fd, 1);
  ::dup2(fd, 2);
  std::vector<char*> argv;
  std::string exe = RAIO_EXE;
  argv.push_back(exe.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(exe.c_str(), argv.data());
  ::_exit(127);
}

// Waits until the render is under way (--log-level debug says when its handler is in place).
bool wait_for_render(const fs::path& log) {
  for (int i = 0; i < 1200; ++i) {
    if (read_text(log).find("raio: debug: rendering: Ctrl-C") != std::string::npos) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

int wait_status(pid_t pid) {
  int status = 0;
  for (int i = 0; i < 1200; ++i) {  // 60 s at most: a render that ignores the signal fails here
    if (::waitpid(pid, &status, WNOHANG) == pid) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  ADD_FAILURE() << "raio did not end after the signal";
  return status;
}

struct Meta {
  int spp = -1, requested = -1;
  std::string stopped;
  float seconds = -1.0f;
  int width = 0, height = 0;
};
Meta read_meta(const fs::path& p) {
  Meta m;
  auto in = OIIO::ImageInput::open(p.string());
  EXPECT_TRUE(in) << p;
  if (!in) return m;
  const OIIO::ImageSpec& s = in->spec();
  m.spp = s.get_int_attribute("raio:spp", -1);
  m.requested = s.get_int_attribute("raio:sppRequested", -1);
  m.stopped = s.get_string_attribute("raio:stopped");
  m.seconds = s.get_float_attribute("renderTimeSeconds", -1.0f);
  m.width = s.width;
  m.height = s.height;
  // The pixels read back whole: the file is complete.
  std::vector<float> px(std::size_t(s.width) * std::size_t(s.height) * std::size_t(s.nchannels));
  EXPECT_TRUE(in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::FLOAT, px.data())) << in->geterror();
  return m;
}

const std::vector<std::string> kLong = {"render", "paper:f9", "--width", "48", "--height", "40", "--spp", "1048576",
                                        "--backend", "cpu", "--threads", "1", "--log-level", "debug"};

}  // namespace

TEST(CliInterrupt, FirstSignalWritesTheSamplesReached) {
  for (const int sig : {SIGINT, SIGTERM}) {
    const auto dir = raio::test::temp_dir("interrupt-" + std::to_string(sig));
    std::vector<std::string> args = kLong;
    args.insert(args.end(), {"-o", (dir / "x.exr").string(), "--stats", (dir / "x.json").string()});
    const pid_t pid = spawn_raio(args, fs::path(dir.string() + ".log"));
    ASSERT_TRUE(wait_for_render(fs::path(dir.string() + ".log")));
    ::kill(pid, sig);
    const int status = wait_status(pid);
    const std::string log = read_text(fs::path(dir.string() + ".log"));
    ASSERT_TRUE(WIFEXITED(status)) << log;
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig) << log;
    EXPECT_NE(log.find("interrupted: finishing the sample pass in flight"), std::string::npos) << log;
    EXPECT_EQ(listing(dir), (std::vector<std::string>{"x.exr", "x.json"}));
    const Meta m = read_meta(dir / "x.exr");
    EXPECT_EQ(m.width, 48);
    EXPECT_EQ(m.requested, 1048576);
    EXPECT_GE(m.spp, 1);
    EXPECT_LT(m.spp, 1048576);
    EXPECT_EQ(m.stopped, "interrupted");
    EXPECT_NE(log.find("interrupted: wrote " + std::to_string(m.spp) + " of 1048576 samples per pixel"), std::string::npos)
        << log;
    const auto j = nlohmann::json::parse(read_text(dir / "x.json"));
    EXPECT_EQ(j["spp_reached"], m.spp);
    EXPECT_EQ(j["stopped"], "interrupted");
    EXPECT_EQ(j["rays"]["primary"], std::uint64_t(m.spp) * 48 * 40);
  }
}

TEST(CliInterrupt, SecondSignalQuitsAtOnceLeavingNothing) {
  const auto dir = raio::test::temp_dir("interrupt-twice");
  const fs::path log = dir.string() + ".log";
  // Passes of about half a second (a megapixel on one thread), so the second signal lands
  // while the first pass is still in flight.
  const std::vector<std::string> args = {"render", "paper:f9", "--width", "1024", "--height", "1024", "--spp", "4096",
                                         "--backend", "cpu", "--threads", "1", "--log-level", "debug", "-o", (dir / "x.exr").string(),
                                         "--stats", (dir / "x.json").string()};
  const pid_t pid = spawn_raio(args, log);
  ASSERT_TRUE(wait_for_render(log));
  ::kill(pid, SIGINT);
  // A signal sent while the same one is still pending would merge with it: the second goes
  // once the first handler has spoken.
  for (int i = 0; i < 400 && read_text(log).find("interrupted: finishing") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGINT);
  const int status = wait_status(pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << read_text(log);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_TRUE(listing(dir).empty()) << "no image, no stats, no temporary";
}

TEST(CliInterrupt, TimeLimitHonouredWithinOneSamplePass) {
  const auto dir = raio::test::temp_dir("time-limit");
  for (const char* backend : {"cpu", "vulkan"}) {
    const fs::path out = dir / (std::string(backend) + ".exr");
    const auto t0 = std::chrono::steady_clock::now();
    // Vulkan's first pass also builds its pipelines (seconds on lavapipe under load): more room.
    const double limit = std::string(backend) == "vulkan" ? 4.0 : 1.0;
    auto r = raio::test::run_raio("render paper:f9 --width 48 --height 40 --spp 1048576 --time-limit " +
                                  std::to_string(limit) + " --backend " +
                                  std::string(backend) + (std::string(backend) == "vulkan" ? " --validation" : "") +
                                  " -o " + out.string());
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const Meta m = read_meta(out);
    EXPECT_EQ(m.stopped, "time limit");
    ASSERT_GT(m.spp, 1) << r.out;
    EXPECT_LT(m.spp, 1048576);
    EXPECT_NE(r.out.find("stopped after " + std::to_string(m.spp) + " of 1048576"), std::string::npos) << r.out;
    // Within one sample pass of the limit, give or take 0.5 s: the machine running the tests
    // is shared (a call of 0.1 s was seen to take 1.4 s at a load average of 11 on 2 cores).
    const double pass = m.seconds / m.spp;
    EXPECT_LE(m.seconds, limit + pass + 0.5) << backend << ": " << m.spp << " passes of " << pass * 1e3 << " ms";
    EXPECT_GE(m.seconds, limit - 2.0 * pass - 0.5) << backend << ": " << m.spp << " passes of " << pass * 1e3 << " ms";
    EXPECT_LT(wall, 30.0);
  }
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"cpu.exr", "vulkan.exr"}));
}
