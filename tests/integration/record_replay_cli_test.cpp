// auv-homing --record then --replay, as a user runs them: the replay's telemetry is the run's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Ran {
  int status = -1;
  std::string out;
};

Ran run(const std::string& args, const std::string& log) {
  const std::string cmd = std::string(SSL_AUV_HOMING) + " " + args + " > " + log + " 2>&1";
  Ran r;
  r.status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  r.out = s.str();
  return r;
}

// The telemetry columns the service computes (time, state, estimates, commands...): all
// but the simulator's truth, which a replay does not have.
std::vector<std::string> serviceColumns(const std::string& csv) {
  std::ifstream in(csv);
  std::vector<std::string> rows;
  std::string header;
  std::getline(in, header);
  std::size_t keep = 0;
  {
    std::stringstream h(header);
    for (std::string c; std::getline(h, c, ',');) {
      if (c.rfind("true_", 0) == 0) break;
      ++keep;
    }
  }
  for (std::string line; std::getline(in, line);) {
    std::stringstream l(line);
    std::string out;
    std::string c;
    for (std::size_t i = 0; i < keep && std::getline(l, c, ','); ++i) out += c + ",";
    rows.push_back(out);
  }
  return rows;
}

TEST(RecordReplayCli, ReplayAsFastAsPossibleGivesTheRecordedTelemetry) {
  const fs::path dir =
      fs::path(SSL_BINARY_DIR) / "tests" / "record_replay_cli" / std::to_string(::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string rec = (dir / "rec").string();
  const std::string world = SSL_SOURCE_DIR "/tests/integration/worlds/facing.yaml";
  const Ran a = run("--lockstep --duration 3 --world " + world + " --quiet --telemetry " +
                        (dir / "recorded.csv").string() + " --record " + rec,
                    (dir / "record.log").string());
  ASSERT_EQ(a.status, 0) << a.out;
  EXPECT_NE(a.out.find("recorded 60 frames (png)"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("0 dropped (recorder behind)"), std::string::npos) << a.out;

  // The configuration and the world come from the recording's manifest.
  const Ran b = run("--replay " + rec + " --as-fast-as-possible --quiet --telemetry " +
                        (dir / "replayed.csv").string(),
                    (dir / "replay.log").string());
  ASSERT_EQ(b.status, 0) << b.out;
  EXPECT_NE(b.out.find("replay: 60 frames delivered (0 unreadable, 0 dropped, 0 manifest lines "
                       "refused)"),
            std::string::npos)
      << b.out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      b.out, m, std::regex("sent ([0-9]+) CAN frames: ([0-9]+) as recorded, 0 differ, 0 beyond")))
      << b.out;
  EXPECT_EQ(m[1], m[2]);
  EXPECT_GT(std::stoi(m[1]), 100);
  EXPECT_EQ(b.out.find("warning"), std::string::npos) << b.out;

  const std::vector<std::string> recorded = serviceColumns((dir / "recorded.csv").string());
  const std::vector<std::string> replayed = serviceColumns((dir / "replayed.csv").string());
  ASSERT_GT(recorded.size(), 50U);
  ASSERT_EQ(recorded.size(), replayed.size());
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    ASSERT_EQ(recorded[i], replayed[i]) << "telemetry row " << i + 1;
  }

  // Paced (the service's threads on the wall clock), one second of it: it runs, it is fed.
  // No timing is asserted.
  const Ran c = run("--replay " + rec + " --duration 1 --quiet --telemetry none",
                    (dir / "paced.log").string());
  ASSERT_EQ(c.status, 0) << c.out;
  EXPECT_TRUE(std::regex_search(c.out, std::regex("replay: [1-9][0-9]* frames delivered")))
      << c.out;

  // Not a recording: a clear error, exit status 1.
  const Ran d = run("--replay " + dir.string(), (dir / "bad.log").string());
  EXPECT_NE(d.status, 0);
  EXPECT_NE(d.out.find(dir.string() + "/manifest.txt: cannot open"), std::string::npos) << d.out;
  // Recording into a folder that holds a recording is refused.
  const Ran e = run("--lockstep --duration 0.1 --quiet --telemetry none --record " + rec,
                    (dir / "again.log").string());
  EXPECT_NE(e.status, 0);
  EXPECT_NE(e.out.find("a recording is already there"), std::string::npos) << e.out;
}

}  // namespace
