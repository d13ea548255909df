// SVG writer for the printed target; all coordinates in mm from the sheet's top-left corner.
#include "ssl_target/target_svg.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace ssl::app {
namespace {

constexpr double kFont_mm = 3.5;
constexpr double kLinePitch_mm = 5.0;
constexpr double kBarHeight_mm = 6.0;  // ticks and the bar itself
constexpr double kLeft_mm = 10.0;

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Millimetres to 0.1 um, without trailing zeros ("297", "70.7107").
std::string mm(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(4) << v;
  std::string t = s.str();
  t.erase(t.find_last_not_of('0') + 1);
  if (t.back() == '.') t.pop_back();
  return t == "-0" ? "0" : t;
}

std::string oneDecimal(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << v;
  return s.str();
}

}  // namespace

Status writeTargetSvg(const TargetGeometry& target, std::ostream& out) {
  if (auto err = validateTarget(target)) return Error{"invalid target: " + *err};
  const double w_mm = target.sheet.width_m * 1000.0;
  const double h_mm = target.sheet.height_m * 1000.0;
  const Eigen::Vector2d corner_m =
      target.sheet.centre_m - 0.5 * Eigen::Vector2d(target.sheet.width_m, target.sheet.height_m);
  const auto toSheet = [&](const Eigen::Vector2d& p_m) -> Eigen::Vector2d {
    return (p_m - corner_m) * 1000.0;
  };

  // The legend: geometry lines below the scale bar and its label.
  std::vector<std::string> lines;
  static_assert(kScaleBar_mm == 100.0, "the label below names the bar's length");
  lines.emplace_back("100 mm \u2014 check with a ruler");
  std::ostringstream head;
  head << "target " << target.name << ", p = " << target.p << ", sheet " << oneDecimal(w_mm)
       << " x " << oneDecimal(h_mm) << " mm";
  lines.push_back(head.str());
  for (std::size_t i = 0; i < target.patterns.size(); ++i) {
    const Pattern& pat = target.patterns[i];
    lines.push_back("pattern " + std::to_string(i) + ": " + toString(pat.role) + ", R " +
                    oneDecimal(pat.radius_m * 1000.0) + " mm, centre (" +
                    oneDecimal(pat.centre_m.x() * 1000.0) + ", " +
                    oneDecimal(pat.centre_m.y() * 1000.0) + ") mm in the target frame");
  }
  const double legend_h_mm = kBarHeight_mm + static_cast<double>(lines.size()) * kLinePitch_mm;

  // The free margins above and below the patterns (less the white they need).
  double top_mm = h_mm;
  double bottom_mm = 0.0;
  for (const Pattern& pat : target.patterns) {
    const double cy = toSheet(pat.centre_m).y();
    top_mm = std::min(top_mm, cy - pat.radius_m * 1000.0);
    bottom_mm = std::max(bottom_mm, cy + pat.radius_m * 1000.0);
  }
  const double room_below = h_mm - kPageMargin_mm - (bottom_mm + kLegendClearance_mm);
  const double room_above = top_mm - kLegendClearance_mm - kPageMargin_mm;
  if (w_mm < kLeft_mm + kScaleBar_mm + kPageMargin_mm ||
      std::max(room_below, room_above) < legend_h_mm) {
    std::ostringstream err;
    err << "no room for the scale bar and legend (" << oneDecimal(legend_h_mm) << " x "
        << oneDecimal(kLeft_mm + kScaleBar_mm) << " mm needed; free margin above the patterns "
        << oneDecimal(room_above) << " mm, below " << oneDecimal(room_below) << " mm, sheet width "
        << oneDecimal(w_mm) << " mm)";
    return Error{err.str()};
  }
  const double legend_y_mm = room_below >= legend_h_mm ? bottom_mm + kLegendClearance_mm
                                                       : top_mm - kLegendClearance_mm - legend_h_mm;

  std::ostringstream svg;
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << mm(w_mm)
      << "mm\" height=\"" << mm(h_mm) << "mm\" viewBox=\"0 0 " << mm(w_mm) << ' ' << mm(h_mm)
      << "\">\n"
      << "<title>" << xmlEscape(target.name) << "</title>\n"
      << "<rect x=\"0\" y=\"0\" width=\"" << mm(w_mm) << "\" height=\"" << mm(h_mm)
      << "\" fill=\"white\"/>\n";

  // Discs from the outside in: s_p is ink on (sqrt(p) R, R], paper on (p R, sqrt(p) R], ...
  const double q = std::sqrt(target.p);
  for (std::size_t i = 0; i < target.patterns.size(); ++i) {
    const Pattern& pat = target.patterns[i];
    const Eigen::Vector2d c = toSheet(pat.centre_m);
    svg << "<g id=\"pattern-" << i << "\" class=\"" << toString(pat.role) << "\">\n";
    const double outer_mm = pat.radius_m * 1000.0;
    // An integer counter and pow (not r *= q) so every radius is exact, not accumulated.
    for (int k = 0;; ++k) {
      const double r = outer_mm * std::pow(q, k);
      if (r < kMinRadius_mm) break;
      svg << "<circle cx=\"" << mm(c.x()) << "\" cy=\"" << mm(c.y()) << "\" r=\"" << mm(r)
          << "\" fill=\"" << (k % 2 == 0 ? "black" : "white") << "\"/>\n";
    }
    svg << "</g>\n";
  }

  // Scale bar: a bar with a tick every 10 mm (longer every 50 mm), then the text lines.
  const double bar_y = legend_y_mm + kBarHeight_mm;
  svg << "<g id=\"scale-bar\" stroke=\"black\" stroke-width=\"0.3\">\n"
      << "<line x1=\"" << mm(kLeft_mm) << "\" y1=\"" << mm(bar_y) << "\" x2=\""
      << mm(kLeft_mm + kScaleBar_mm) << "\" y2=\"" << mm(bar_y) << "\"/>\n";
  for (int t = 0; t * 10.0 <= kScaleBar_mm + 1e-9; ++t) {
    const double x = kLeft_mm + t * 10.0;
    const double len = t % 5 == 0 ? 5.0 : 3.0;
    svg << "<line class=\"tick\" x1=\"" << mm(x) << "\" y1=\"" << mm(bar_y - len) << "\" x2=\""
        << mm(x) << "\" y2=\"" << mm(bar_y) << "\"/>\n";
  }
  svg << "</g>\n"
      << "<g font-family=\"sans-serif\" font-size=\"" << mm(kFont_mm) << "\" fill=\"black\">\n";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    svg << "<text x=\"" << mm(kLeft_mm) << "\" y=\""
        << mm(bar_y + static_cast<double>(i + 1) * kLinePitch_mm) << "\">" << xmlEscape(lines[i])
        << "</text>\n";
  }
  svg << "</g>\n</svg>\n";
  out << svg.str();
  if (!out) return Error{"write error"};
  return {};
}

}  // namespace ssl::app
