// ssl-target: writes the target to print (SVG at true scale) and its raster (PGM/PNG).
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cli/option_scanner.hpp"
#include "config/target_yaml.hpp"
#include "io/image_io.hpp"
#include "render/target_renderer.hpp"
#include "ssl_target/target_svg.hpp"
#include "target/target.hpp"

#ifndef SSL_VERSION
#define SSL_VERSION "unknown"
#endif

namespace {

constexpr int kExitUsage = 2;
constexpr int kExitFailure = 1;

constexpr const char* kUsage =
    "Usage: ssl-target [--target FILE.yaml | --layout a3|a1] [--svg OUT.svg] [--pgm OUT.pgm]\n"
    "                  [--png OUT.png] [--px-per-mm N] [--help] [--version]\n"
    "\n"
    "Writes the self-similar landmark target for printing.\n"
    "  --target FILE.yaml  target geometry (see data/targets/*.yaml)\n"
    "  --layout a3|a1      built-in geometry: a3 (default) or a1 (long range)\n"
    "  --svg OUT.svg       true-scale SVG (print at 100%, check the 100 mm scale bar)\n"
    "  --pgm OUT.pgm       raster of the sheet, paper 255 ink 0\n"
    "  --png OUT.png       same raster as PNG\n"
    "  --px-per-mm N       raster resolution (default 2)\n"
    "  --help              this text\n"
    "  --version           print the version\n";

struct Options {
  std::optional<std::string> target_file;
  std::optional<std::string> layout;
  std::optional<std::string> svg;
  std::optional<std::string> pgm;
  std::optional<std::string> png;
  double px_per_mm = 2.0;
  bool help = false;
  bool version = false;
};

// Returns the options or prints the problem and returns nothing.
std::optional<Options> parseArgs(const std::vector<std::string_view>& args) {
  static constexpr std::array<ssl::cli::OptionSpec, 9> kOptions{{{"--help"},
                                                                 {"-h"},
                                                                 {"--version"},
                                                                 {"--target", true},
                                                                 {"--layout", true},
                                                                 {"--svg", true},
                                                                 {"--pgm", true},
                                                                 {"--png", true},
                                                                 {"--px-per-mm", true}}};
  Options opt;
  auto on_option = [&](std::string_view a, const std::string& value) -> std::optional<std::string> {
    if (a == "--help" || a == "-h") opt.help = true;
    if (a == "--version") opt.version = true;
    if (a == "--target") return ssl::cli::setOnce(&opt.target_file, a, value);
    if (a == "--layout") return ssl::cli::setOnce(&opt.layout, a, value);
    if (a == "--svg") return ssl::cli::setOnce(&opt.svg, a, value);
    if (a == "--pgm") return ssl::cli::setOnce(&opt.pgm, a, value);
    if (a == "--png") return ssl::cli::setOnce(&opt.png, a, value);
    if (a == "--px-per-mm") {
      const std::optional<double> v = ssl::cli::parseNumber(value);
      if (!v || *v <= 0.0) return "--px-per-mm: expected a positive number, got '" + value + "'";
      opt.px_per_mm = *v;
    }
    return std::nullopt;
  };
  const ssl::Result<std::vector<std::string>> rest =
      ssl::cli::scanOptions(args, kOptions, on_option);
  if (!rest) {
    std::cerr << "ssl-target: " << rest.error().message << "\n" << kUsage;
    return std::nullopt;
  }
  if (!rest->empty()) {
    std::cerr << "ssl-target: unexpected argument '" << rest->front() << "'\n" << kUsage;
    return std::nullopt;
  }
  if (opt.target_file && opt.layout) {
    std::cerr << "ssl-target: give either --target or --layout, not both\n";
    return std::nullopt;
  }
  if (opt.layout && *opt.layout != "a3" && *opt.layout != "a1") {
    std::cerr << "ssl-target: --layout: expected a3 or a1, got '" << *opt.layout << "'\n";
    return std::nullopt;
  }
  return opt;
}

int run(const Options& opt) {
  ssl::TargetGeometry target = ssl::TargetGeometry::defaultA3();
  if (opt.target_file) {
    ssl::Result<ssl::TargetGeometry> loaded = ssl::config::loadTargetYaml(*opt.target_file);
    if (!loaded) {
      std::cerr << "ssl-target: " << loaded.error().message << '\n';
      return kExitFailure;
    }
    target = std::move(loaded).value();
  } else if (opt.layout && *opt.layout == "a1") {
    target = ssl::TargetGeometry::longRangeA1();
  }

  if (opt.svg) {
    std::ofstream out(*opt.svg, std::ios::binary | std::ios::trunc);
    if (!out) {
      std::cerr << "ssl-target: " << *opt.svg << ": cannot create (" << std::strerror(errno)
                << ")\n";
      return kExitFailure;
    }
    const ssl::Status st = ssl::app::writeTargetSvg(target, out);
    out.close();
    if (!st.ok() || !out) {
      std::cerr << "ssl-target: " << *opt.svg << ": "
                << (st.ok() ? std::string("write error") : st.error().message) << '\n';
      return kExitFailure;
    }
  }
  if (opt.pgm || opt.png) {
    const ssl::Image<std::uint8_t> sheet = ssl::render::renderSheet(target, opt.px_per_mm);
    if (sheet.empty()) {
      std::cerr << "ssl-target: --px-per-mm " << opt.px_per_mm << ": raster of "
                << target.sheet.width_m * 1000.0 * opt.px_per_mm << " x "
                << target.sheet.height_m * 1000.0 * opt.px_per_mm << " px is empty or larger than "
                << ssl::io::kMaxImagePixels << " pixels\n";
      return kExitFailure;
    }
    for (const auto& [path, write] :
         {std::pair{opt.pgm, &ssl::io::writePgm}, std::pair{opt.png, &ssl::io::writePng}}) {
      if (!path) continue;
      const ssl::Status st = write(*path, sheet.view());
      if (!st.ok()) {
        std::cerr << "ssl-target: " << st.error().message << '\n';
        return kExitFailure;
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string_view> args(argv + 1, argv + argc);
  const std::optional<Options> opt = parseArgs(args);
  if (!opt) return kExitUsage;
  if (opt->help) {
    std::cout << kUsage;
    return 0;
  }
  if (opt->version) {
    std::cout << "ssl-target " << SSL_VERSION << '\n';
    return 0;
  }
  if (!opt->svg && !opt->pgm && !opt->png) {
    std::cerr << "ssl-target: nothing to do: give --svg, --pgm and/or --png\n" << kUsage;
    return kExitUsage;
  }
  return run(*opt);
}
