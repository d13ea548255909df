// The #include lines of every .hpp/.cpp under a folder, for the purity tests (hal/, sim/,
// core/ may include only what their layer allows). A line scan, not a preprocessor: the
// project writes one include per line and no include behind a macro. (std::regex trips a
// GCC 12 warning under ASan, hence the hand-written parse.)
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ssl::testing {

struct IncludeLine {
  std::string where;   // "path:line", for the failure message
  std::string name;    // what is between the brackets or quotes
  bool angle = false;  // <name> rather than "name"
};

struct IncludeScan {
  int files = 0;  // .hpp/.cpp files read (a test checks it, so that a moved folder fails)
  std::vector<IncludeLine> includes;
};

inline IncludeScan scanIncludes(const std::filesystem::path& root) {
  IncludeScan scan;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".hpp" && ext != ".cpp") continue;
    ++scan.files;
    std::ifstream in(entry.path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      const std::size_t hash = line.find_first_not_of(" \t");
      if (hash == std::string::npos || line.compare(hash, 8, "#include") != 0) continue;
      const std::size_t open = line.find_first_of("<\"", hash + 8);
      if (open == std::string::npos) continue;
      const std::size_t close = line.find(line[open] == '<' ? '>' : '"', open + 1);
      if (close == std::string::npos) continue;
      scan.includes.push_back({entry.path().string() + ":" + std::to_string(n),
                               line.substr(open + 1, close - open - 1), line[open] == '<'});
    }
  }
  return scan;
}

}  // namespace ssl::testing
