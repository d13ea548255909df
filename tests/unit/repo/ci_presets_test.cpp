// CI builds every build preset of CMakePresets.json as the preset defines it: each preset
// name appears in a `cmake --build --preset NAME` line, without --target, in .ci/run or a
// script it calls. A preset that nobody builds breaks unseen (the release preset once failed
// at -O3 for weeks); a --target on the CI line would build something other than the preset.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The "name" values of the objects in the "buildPresets" array. The file is plain JSON with
// one key per line (json.dumps, cmake's own style): the array ends at the first "]" line
// of its indentation.
std::vector<std::string> buildPresetNames(const std::string& json) {
  std::vector<std::string> names;
  const std::size_t start = json.find("\"buildPresets\"");
  if (start == std::string::npos) return names;
  const std::size_t end = json.find("\n  ]", start);
  const std::string section = json.substr(start, end - start);
  const std::string key = "\"name\": \"";
  for (std::size_t at = section.find(key); at != std::string::npos;
       at = section.find(key, at + 1)) {
    const std::size_t b = at + key.size();
    names.push_back(section.substr(b, section.find('"', b) - b));
  }
  return names;
}

// The presets built by `cmake --build --preset NAME` lines (no --target) of the CI scripts.
std::set<std::string> builtByCi(std::vector<std::string>* with_target) {
  std::set<std::string> built;
  const fs::path root(SSL_SOURCE_DIR);
  for (const fs::path& f : {root / ".ci/run", root / "scripts/test.sh", root / "scripts/ci-fuzz.sh",
                            root / "scripts/ci-cross.sh"}) {
    std::istringstream lines(readText(f));
    std::string line;
    while (std::getline(lines, line)) {
      const std::string key = "cmake --build --preset ";
      const std::size_t at = line.find(key);
      if (at == std::string::npos || line.find('#') < at) continue;
      std::istringstream words(line.substr(at + key.size()));
      std::string name;
      words >> name;
      if (line.find("--target") != std::string::npos) {
        with_target->push_back(f.filename().string() + ": " + line);
      } else {
        built.insert(name);
      }
    }
  }
  return built;
}

TEST(CiPresets, EveryBuildPresetIsBuiltWholeByCi) {
  const std::vector<std::string> names =
      buildPresetNames(readText(fs::path(SSL_SOURCE_DIR) / "CMakePresets.json"));
  ASSERT_GE(names.size(), 5U) << "CMakePresets.json: no buildPresets found";
  std::vector<std::string> with_target;
  const std::set<std::string> built = builtByCi(&with_target);
  for (const std::string& n : names) {
    EXPECT_TRUE(built.count(n) != 0)
        << "build preset '" << n << "' is not built by .ci/run (cmake --build --preset " << n
        << ", no --target)";
  }
  for (const std::string& l : with_target) {
    ADD_FAILURE() << l << ": CI builds a preset with --target (put the targets in the preset)";
  }
}

TEST(CiPresets, ThePresetParserFindsWhatIsThere) {
  const std::string json = R"({
  "buildPresets": [
    {
      "name": "a",
      "configurePreset": "x"
    },
    {
      "name": "b"
    }
  ],
  "testPresets": [
    {
      "name": "c"
    }
  ]
})";
  EXPECT_EQ(buildPresetNames(json), (std::vector<std::string>{"a", "b"}));
}

}  // namespace
