// echorig report: trajectory.svg, the counterpart of the paper's Figs. 10-11.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "echorig/report/report.hpp"

namespace echorig::report {
namespace {

constexpr double kPi = 3.14159265358979323846;

const char* step_colour(int step) {
  switch (step) {
    case 1: return "#1f77b4";  // Step 1: toward the target
    case 2: return "#ff7f0e";  // Step 2: align
    case 3: return "#2ca02c";  // Step 3: follow the wall
    case 4: return "#9467bd";  // Step 4: leave
    default: return "#7f7f7f"; // stopped / unknown
  }
}

const char* step_name(int step) {
  switch (step) {
    case 1: return "Step 1: to target (Eq. 6)";
    case 2: return "Step 2: align (Eq. 7)";
    case 3: return "Step 3: follow wall (Eq. 8)";
    case 4: return "Step 4: leave";
    default: return "stopped / no status";
  }
}

std::string f(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}


// A "nice" tick step (1, 2, 2.5, 5 x 10^n) giving about `target` ticks.
double nice_step(double span, int target) {
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10.0 * mag;
}

struct Frame {
  double x0, y0, x1, y1;  // world bounds, m
  double scale;           // px per m
  double left, top;       // plot origin, px
  double plot_w, plot_h;  // plot size, px
  double width, height;   // image size, px
  double px(double x) const { return left + (x - x0) * scale; }
  double py(double y) const { return top + (y1 - y) * scale; }  // north up
};

// World bounds: everything that is drawn, plus a margin.
Frame make_frame(const Scenario& sc, const std::map<int64_t, TickRow>& rows,
                 const std::vector<Outline>& outlines) {
  // ---- world bounds: everything that is drawn, plus a margin
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  const auto grow = [&](double x, double y, double r = 0.0) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x - r);
    y0 = std::min(y0, y - r);
    x1 = std::max(x1, x + r);
    y1 = std::max(y1, y + r);
  };
  for (const auto& o : outlines) {
    for (const auto& p : o.points) grow(p.x, p.y, sc.controller.d);
  }
  grow(sc.start.x, sc.start.y, 0.1);
  grow(sc.target.center.x, sc.target.center.y, sc.target.radius);
  for (const auto& [tick, r] : rows) {
    if (r.has_state) grow(r.x, r.y, 0.05);
  }
  if (!(x1 > x0)) { x0 = -1; x1 = 1; }
  if (!(y1 > y0)) { y0 = -1; y1 = 1; }
  const double margin = 0.1 * std::max(x1 - x0, y1 - y0);
  x0 -= margin; x1 += margin; y0 -= margin; y1 += margin;

  const double plot_px = 640.0;
  const double scale = plot_px / std::max(x1 - x0, y1 - y0);
  Frame fr{x0, y0, x1, y1, scale, 70.0, 50.0, 0, 0, 0, 0};
  fr.plot_w = (x1 - x0) * scale;
  fr.plot_h = (y1 - y0) * scale;
  fr.width = fr.left + fr.plot_w + 250.0;
  fr.height = fr.top + fr.plot_h + 60.0;
  return fr;

}

void write_header(std::ostream& os, const Frame& fr, const Summary& s) {
  const double width = fr.width, height = fr.height;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << f(width) << "\" height=\""
     << f(height) << "\" viewBox=\"0 0 " << f(width) << ' ' << f(height)
     << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  os << "<title>" << xml_escape(s.scenario) << " [" << xml_escape(s.controller) << "]</title>\n";
  os << "<rect x=\"0\" y=\"0\" width=\"" << f(width) << "\" height=\"" << f(height)
     << "\" fill=\"white\"/>\n";
  os << "<text x=\"" << f(fr.left) << "\" y=\"24\" font-size=\"15\" font-weight=\"bold\">"
     << xml_escape(s.scenario) << " - controller " << xml_escape(s.controller) << " - "
     << (s.success ? "success" : "FAILED") << "</text>\n";

}

void write_axes(std::ostream& os, const Frame& fr) {
  const double x0 = fr.x0, y0 = fr.y0, x1 = fr.x1, y1 = fr.y1;
  const double plot_w = fr.plot_w, plot_h = fr.plot_h;
  // ---- axes, grid and ticks (metres)
  os << "<g class=\"axes\" stroke=\"#000\" fill=\"none\">\n";
  os << "<rect x=\"" << f(fr.left) << "\" y=\"" << f(fr.top) << "\" width=\"" << f(plot_w)
     << "\" height=\"" << f(plot_h) << "\"/>\n";
  os << "</g>\n";
  const double step = nice_step(std::max(x1 - x0, y1 - y0), 12);
  os << "<g class=\"ticks\">\n";
  for (double t = std::ceil(x0 / step) * step; t <= x1 + 1e-9; t += step) {
    const double X = fr.px(t);
    os << "<line x1=\"" << f(X) << "\" y1=\"" << f(fr.top) << "\" x2=\"" << f(X) << "\" y2=\""
       << f(fr.top + plot_h) << "\" stroke=\"#e4e4e4\"/>";
    os << "<line x1=\"" << f(X) << "\" y1=\"" << f(fr.top + plot_h) << "\" x2=\"" << f(X)
       << "\" y2=\"" << f(fr.top + plot_h + 5) << "\" stroke=\"#000\"/>";
    os << "<text x=\"" << f(X) << "\" y=\"" << f(fr.top + plot_h + 18)
       << "\" text-anchor=\"middle\">" << f(std::abs(t) < 1e-9 ? 0.0 : t) << "</text>\n";
  }
  for (double t = std::ceil(y0 / step) * step; t <= y1 + 1e-9; t += step) {
    const double Y = fr.py(t);
    os << "<line x1=\"" << f(fr.left) << "\" y1=\"" << f(Y) << "\" x2=\"" << f(fr.left + plot_w)
       << "\" y2=\"" << f(Y) << "\" stroke=\"#e4e4e4\"/>";
    os << "<line x1=\"" << f(fr.left - 5) << "\" y1=\"" << f(Y) << "\" x2=\"" << f(fr.left)
       << "\" y2=\"" << f(Y) << "\" stroke=\"#000\"/>";
    os << "<text x=\"" << f(fr.left - 8) << "\" y=\"" << f(Y + 4)
       << "\" text-anchor=\"end\">" << f(std::abs(t) < 1e-9 ? 0.0 : t) << "</text>\n";
  }
  os << "<text x=\"" << f(fr.left + plot_w / 2) << "\" y=\"" << f(fr.top + plot_h + 40)
     << "\" text-anchor=\"middle\">x [m] (east)</text>\n";
  os << "<text transform=\"translate(" << f(fr.left - 48) << "," << f(fr.top + plot_h / 2)
     << ") rotate(-90)\" text-anchor=\"middle\">y [m] (north)</text>\n";
  os << "</g>\n";

}

std::string path_d(const Frame& fr, const Outline& o) {
  std::string d;
  for (size_t i = 0; i < o.points.size(); ++i) {
    d += (i ? " L " : "M ") + f(fr.px(o.points[i].x)) + " " + f(fr.py(o.points[i].y));
  }
  if (o.closed) d += " Z";
  return d;
}

void write_obstacles(std::ostream& os, const Frame& fr, const Scenario& sc,
                     const std::vector<Outline>& outlines) {
  const double scale = fr.scale;
  // ---- safety band and obstacles
  const double band_px = 2.0 * sc.controller.d * scale;
  os << "<g class=\"safety-band\" fill=\"none\" stroke=\"#d62728\" stroke-opacity=\"0.18\" "
        "stroke-linejoin=\"round\" stroke-linecap=\"round\" stroke-width=\""
     << f(band_px) << "\">\n";
  for (const auto& o : outlines) os << "<path d=\"" << path_d(fr, o) << "\"/>\n";
  os << "</g>\n";
  os << "<g class=\"obstacles\" fill=\"#9a9a9a\" stroke=\"#333\" stroke-width=\"1.5\">\n";
  for (const auto& o : outlines) {
    os << "<path class=\"obstacle\" d=\"" << path_d(fr, o) << "\"" << (o.closed ? "" : " fill=\"none\"")
       << "/>\n";
  }
  os << "</g>\n";

}

void write_target_and_start(std::ostream& os, const Frame& fr, const Scenario& sc) {
  const double scale = fr.scale;
  // ---- target area and start
  os << "<circle class=\"target\" cx=\"" << f(fr.px(sc.target.center.x)) << "\" cy=\""
     << f(fr.py(sc.target.center.y)) << "\" r=\"" << f(sc.target.radius * scale)
     << "\" fill=\"#2ca02c\" fill-opacity=\"0.08\" stroke=\"#2ca02c\" stroke-dasharray=\"6 4\"/>\n";
  os << "<text x=\"" << f(fr.px(sc.target.center.x) + 6) << "\" y=\""
     << f(fr.py(sc.target.center.y) - 6) << "\" font-weight=\"bold\">T</text>\n";
  {
    const double a = sc.start.heading_deg * kPi / 180.0;
    const double X = fr.px(sc.start.x), Y = fr.py(sc.start.y);
    const double L = 12.0;
    const double hx = std::cos(a), hy = -std::sin(a);  // screen y is down
    os << "<polygon class=\"start\" points=\"" << f(X + L * hx) << "," << f(Y + L * hy) << " "
       << f(X - 0.6 * L * hx - 0.5 * L * hy) << "," << f(Y - 0.6 * L * hy + 0.5 * L * hx) << " "
       << f(X - 0.6 * L * hx + 0.5 * L * hy) << "," << f(Y - 0.6 * L * hy - 0.5 * L * hx)
       << "\" fill=\"#000\"/>\n";
    os << "<text x=\"" << f(X + 10) << "\" y=\"" << f(Y + 16) << "\" font-weight=\"bold\">S</text>\n";
  }

}

// The path, one polyline per run of equal step; marks the steps seen.
void write_path(std::ostream& os, const Frame& fr, const std::map<int64_t, TickRow>& rows,
                bool step_seen[5]) {
  // ---- the path, one polyline per run of equal step
  os << "<g class=\"path\" fill=\"none\" stroke-width=\"2\" stroke-linejoin=\"round\">\n";
  {
    std::string pts;
    int cur = -1;
    std::string last_pt;
    for (const auto& [tick, r] : rows) {
      if (!r.has_state) continue;
      // A tick without a status (e.g. the last one) keeps the previous step.
      const int st = r.has_status && r.step >= 0 && r.step <= 4 ? r.step : (cur >= 0 ? cur : 0);
      const std::string p = f(fr.px(r.x)) + "," + f(fr.py(r.y));
      if (st != cur) {
        if (!pts.empty() && cur >= 0) {
          os << "<polyline class=\"step-" << cur << "\" stroke=\"" << step_colour(cur)
             << "\" points=\"" << pts << "\"/>\n";
        }
        pts = last_pt.empty() ? "" : last_pt + " ";
        cur = st;
        step_seen[st] = true;
      }
      pts += p + " ";
      last_pt = p;
    }
    if (!pts.empty() && cur >= 0) {
      os << "<polyline class=\"step-" << cur << "\" stroke=\"" << step_colour(cur)
         << "\" points=\"" << pts << "\"/>\n";
    }
  }
  os << "</g>\n";

}

void write_marks(std::ostream& os, const Frame& fr, const Summary& s) {
  // ---- H and L
  const auto mark = [&](const std::optional<Point>& p, const char* label, const char* cls) {
    if (!p) return;
    const double X = fr.px(p->x), Y = fr.py(p->y);
    os << "<circle class=\"" << cls << "\" cx=\"" << f(X) << "\" cy=\"" << f(Y)
       << "\" r=\"5\" fill=\"#fff\" stroke=\"#000\" stroke-width=\"2\"/>";
    os << "<text x=\"" << f(X + 8) << "\" y=\"" << f(Y - 8) << "\" font-weight=\"bold\">" << label
       << "</text>\n";
  };
  mark(s.hit_point, "H", "hit-point");
  mark(s.leave_point, "L", "leave-point");

}

void write_legend(std::ostream& os, const Frame& fr, const Scenario& sc, const Summary& s,
                  const bool step_seen[5]) {
  const double plot_w = fr.plot_w;
  // ---- legend
  const double lx = fr.left + plot_w + 20.0;
  double ly = fr.top + 10.0;
  os << "<g class=\"legend\">\n";
  for (int st = 1; st <= 4; ++st) {
    os << "<line x1=\"" << f(lx) << "\" y1=\"" << f(ly) << "\" x2=\"" << f(lx + 24) << "\" y2=\""
       << f(ly) << "\" stroke=\"" << step_colour(st) << "\" stroke-width=\"3\"/>";
    os << "<text x=\"" << f(lx + 30) << "\" y=\"" << f(ly + 4) << "\"" << (step_seen[st] ? "" : " fill=\"#999\"")
       << ">" << step_name(st) << "</text>\n";
    ly += 20.0;
  }
  if (step_seen[0]) {
    os << "<line x1=\"" << f(lx) << "\" y1=\"" << f(ly) << "\" x2=\"" << f(lx + 24) << "\" y2=\""
       << f(ly) << "\" stroke=\"" << step_colour(0) << "\" stroke-width=\"3\"/>";
    os << "<text x=\"" << f(lx + 30) << "\" y=\"" << f(ly + 4) << "\">" << step_name(0)
       << "</text>\n";
    ly += 20.0;
  }
  os << "<rect x=\"" << f(lx) << "\" y=\"" << f(ly - 6) << "\" width=\"24\" height=\"12\" "
        "fill=\"#9a9a9a\" stroke=\"#333\"/><text x=\""
     << f(lx + 30) << "\" y=\"" << f(ly + 4) << "\">obstacle</text>\n";
  ly += 20.0;
  os << "<rect x=\"" << f(lx) << "\" y=\"" << f(ly - 6)
     << "\" width=\"24\" height=\"12\" fill=\"#d62728\" fill-opacity=\"0.18\"/><text x=\""
     << f(lx + 30) << "\" y=\"" << f(ly + 4) << "\">safety band d = " << f(sc.controller.d)
     << " m</text>\n";
  ly += 20.0;
  os << "<circle cx=\"" << f(lx + 12) << "\" cy=\"" << f(ly) << "\" r=\"6\" fill=\"#2ca02c\" "
        "fill-opacity=\"0.08\" stroke=\"#2ca02c\" stroke-dasharray=\"3 2\"/><text x=\""
     << f(lx + 30) << "\" y=\"" << f(ly + 4) << "\">target area T</text>\n";
  ly += 20.0;
  os << "<text x=\"" << f(lx) << "\" y=\"" << f(ly + 4) << "\">S start, H hit, L leave</text>\n";
  ly += 30.0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "path %.2f m, sim %.1f s", s.path_length_m, s.sim_time_s);
  os << "<text x=\"" << f(lx) << "\" y=\"" << f(ly) << "\">" << buf << "</text>\n";
  ly += 16.0;
  if (s.wall_distance.samples > 0) {
    std::snprintf(buf, sizeof buf, "wall dist. mean %.3f m", s.wall_distance.mean);
    os << "<text x=\"" << f(lx) << "\" y=\"" << f(ly) << "\">" << buf << "</text>\n";
    ly += 16.0;
    std::snprintf(buf, sizeof buf, "min %.3f, max %.3f m", s.wall_distance.min,
                  s.wall_distance.max);
    os << "<text x=\"" << f(lx) << "\" y=\"" << f(ly) << "\">" << buf << "</text>\n";
    ly += 16.0;
  }
  std::snprintf(buf, sizeof buf, "collisions %d", s.collisions);
  os << "<text x=\"" << f(lx) << "\" y=\"" << f(ly) << "\">" << buf << "</text>\n";
  os << "</g>\n";
}

}  // namespace

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

void write_trajectory_svg(std::ostream& os, const Scenario& sc,
                          const std::map<int64_t, TickRow>& rows, const Summary& s) {
  std::vector<Outline> outlines;
  for (const auto& o : sc.obstacles) outlines.push_back(obstacle_outline(o));
  const Frame fr = make_frame(sc, rows, outlines);
  write_header(os, fr, s);
  write_axes(os, fr);
  write_obstacles(os, fr, sc, outlines);
  write_target_and_start(os, fr, sc);
  bool step_seen[5] = {false, false, false, false, false};
  write_path(os, fr, rows, step_seen);
  write_marks(os, fr, s);
  write_legend(os, fr, sc, s, step_seen);
  os << "</svg>\n";
}

}  // namespace echorig::report
