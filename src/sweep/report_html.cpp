// report.html (report_html.hpp).
#include "echorig/sweep/report_html.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <sstream>

#include "echorig/report/report.hpp"
#include "echorig/sweep/stats.hpp"

namespace echorig::sweep {
namespace {

std::string esc(const std::string& s) { return report::xml_escape(s); }

std::string fx(double v, int prec = 3) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

std::string pct(int64_t k, int64_t n) { return n ? fx(100.0 * static_cast<double>(k) / static_cast<double>(n), 1) + " %" : "-"; }

// One category on a plot's x axis and the rows in it.
struct Bucket {
  std::string label;
  Group g;
};

// The rows grouped by the values of `key`: one bucket per value for a
// discrete key, 8 equal-width bins for a continuous one.
std::vector<Bucket> buckets(const Table& t, const std::string& key) {
  std::vector<Bucket> out;
  const std::vector<std::string> values = distinct_values(t, key);
  if (values.size() <= kMaxDiscreteValues) {
    for (const auto& v : values) out.push_back({v, group_of(t, key, v)});
    return out;
  }
  double lo = 1e300, hi = -1e300, v = 0;
  for (size_t r = 0; r < t.rows.size(); ++r)
    if (cell_number(t.cell(r, key), v)) lo = std::min(lo, v), hi = std::max(hi, v);
  const int nb = 8;
  const double w = hi > lo ? (hi - lo) / nb : 1.0;
  for (int b = 0; b < nb; ++b) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g..%.3g", lo + b * w, lo + (b + 1) * w);
    out.push_back({buf, Group{}});
  }
  for (size_t r = 0; r < t.rows.size(); ++r) {
    if (!cell_number(t.cell(r, key), v)) continue;
    const int b = std::min(nb - 1, static_cast<int>((v - lo) / w));
    out[static_cast<size_t>(b)].g.add(t, r);
  }
  return out;
}

struct PlotPoint {
  double y = 0, lo = 0, hi = 0;
  bool has = false;
};

// A category plot: points with error bars over labelled x positions.
void plot_svg(std::ostream& os, const std::string& title, const std::string& ylabel,
              const std::vector<std::string>& labels, const std::vector<PlotPoint>& pts,
              double ymax) {
  const double W = 460, H = 260, L = 60, R = 15, T = 30, B = 60;
  const double pw = W - L - R, ph = H - T - B;
  const size_t n = std::max<size_t>(1, labels.size());
  auto X = [&](size_t i) { return L + pw * (static_cast<double>(i) + 0.5) / static_cast<double>(n); };
  auto Y = [&](double v) { return T + ph * (1.0 - std::clamp(v / ymax, 0.0, 1.0)); };
  os << "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\""
     << H << "\" viewBox=\"0 0 " << W << ' ' << H << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
     << "<rect width=\"" << W << "\" height=\"" << H << "\" fill=\"white\"/>\n"
     << "<text x=\"" << L << "\" y=\"18\" font-size=\"13\" font-weight=\"bold\">" << esc(title) << "</text>\n";
  for (int k = 0; k <= 4; ++k) {
    const double v = ymax * k / 4.0;
    os << "<line x1=\"" << L << "\" x2=\"" << L + pw << "\" y1=\"" << fx(Y(v), 1) << "\" y2=\""
       << fx(Y(v), 1) << "\" stroke=\"#ddd\"/><text x=\"" << L - 5 << "\" y=\"" << fx(Y(v) + 4, 1)
       << "\" text-anchor=\"end\">" << fx(v, 2) << "</text>\n";
  }
  os << "<text transform=\"translate(14," << T + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
     << esc(ylabel) << "</text>\n";
  for (size_t i = 0; i < labels.size(); ++i) {
    os << "<text x=\"" << fx(X(i), 1) << "\" y=\"" << T + ph + 14 << "\" text-anchor=\"end\" transform=\"rotate(-30 "
       << fx(X(i), 1) << ' ' << T + ph + 14 << ")\">" << esc(labels[i]) << "</text>\n";
    const PlotPoint& p = pts[i];
    if (!p.has) continue;
    os << "<line x1=\"" << fx(X(i), 1) << "\" x2=\"" << fx(X(i), 1) << "\" y1=\"" << fx(Y(p.lo), 1)
       << "\" y2=\"" << fx(Y(p.hi), 1) << "\" stroke=\"#4477aa\" stroke-width=\"2\"/>"
       << "<circle cx=\"" << fx(X(i), 1) << "\" cy=\"" << fx(Y(p.y), 1)
       << "\" r=\"4\" fill=\"#4477aa\"/>\n";
  }
  os << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << pw << "\" height=\"" << ph
     << "\" fill=\"none\" stroke=\"#333\"/>\n</svg>\n";
}

void plots_for(std::ostream& os, const Table& t, const std::string& key) {
  const std::vector<Bucket> bs = buckets(t, key);
  std::vector<std::string> labels;
  std::vector<PlotPoint> rate, wall;
  double wmax = 0.05;
  for (const Bucket& b : bs) {
    labels.push_back(b.label);
    const Interval w = wilson95(b.g.successes, b.g.cases);
    rate.push_back({b.g.cases ? static_cast<double>(b.g.successes) / static_cast<double>(b.g.cases) : 0.0,
                    w.lo, w.hi, b.g.cases > 0});
    const double mean = b.g.wall_cases ? b.g.wall_mean_sum / static_cast<double>(b.g.wall_cases) : 0.0;
    wall.push_back({mean, b.g.wall_min, mean, b.g.wall_cases > 0});
    if (b.g.wall_cases) wmax = std::max(wmax, mean * 1.25);
  }
  os << "<div class=\"plots\"><h3>" << esc(key) << "</h3>\n";
  plot_svg(os, "success rate vs " + key, "success rate (95 % CI)", labels, rate, 1.0);
  plot_svg(os, "wall distance vs " + key, "mean wall distance (bar to min), m", labels, wall, wmax);
  os << "</div>\n";
}

void group_row(std::ostream& os, const std::string& label, const Group& g) {
  const Interval w = wilson95(g.successes, g.cases);
  os << "<tr><td>" << esc(label) << "</td><td>" << g.cases << "</td><td>" << g.successes
     << "</td><td>" << pct(g.successes, g.cases) << "</td><td>" << fx(100 * w.lo, 1) << " - "
     << fx(100 * w.hi, 1) << " %</td><td>" << g.with_collisions << "</td><td>"
     << (g.wall_cases ? fx(g.wall_mean_sum / static_cast<double>(g.wall_cases)) : "-") << "</td><td>"
     << (g.wall_cases ? fx(g.wall_min) : "-") << "</td></tr>\n";
}

void success_tables(std::ostream& os, const Manifest& m, const Table& t) {
  const char* head =
      "<table><tr><th>%s</th><th>cases</th><th>successes</th><th>success rate</th>"
      "<th>Wilson 95 %%</th><th>with collisions</th><th>mean wall distance (m)</th>"
      "<th>min wall distance (m)</th></tr>\n";
  char buf[512];
  std::snprintf(buf, sizeof buf, head, "family");
  os << "<h2>Success</h2>\n<table id=\"success\">" << (buf + 7);
  group_row(os, "all", group_of(t, "", ""));
  for (const auto& f : distinct_values(t, "family")) group_row(os, f, group_of(t, "family", f));
  os << "</table>\n";
  for (const std::string& key : m.varied) {
    if (distinct_values(t, key).size() > kMaxDiscreteValues) continue;
    std::snprintf(buf, sizeof buf, head, esc(key).c_str());
    os << "<h3>by " << esc(key) << "</h3>\n" << buf;
    for (const auto& v : distinct_values(t, key)) group_row(os, v, group_of(t, key, v));
    os << "</table>\n";
  }
}

std::string read_svg(const std::string& path) {
  std::ifstream in(path);
  if (!in) return "";
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  const size_t at = s.find("<svg");
  return at == std::string::npos ? "" : s.substr(at);
}

void gallery(std::ostream& os, const std::string& dir, const Table& t) {
  std::vector<size_t> fails;
  for (size_t r = 0; r < t.rows.size(); ++r)
    if (t.cell(r, "success") != "1") fails.push_back(r);
  os << "<h2>Failing runs (" << fails.size() << ")</h2>\n";
  if (fails.empty()) {
    os << "<p>None.</p>\n";
    return;
  }
  os << "<p>Each is a standalone scenario in <code>failures/</code>; the command reproduces "
        "the run (trajectory byte for byte).</p>\n<div class=\"gallery\">\n";
  for (size_t i = 0; i < fails.size() && i < kGalleryMax; ++i) {
    const std::string name = t.cell(fails[i], "case");
    const std::string yaml = "failures/" + name + ".yaml";
    os << "<figure id=\"" << esc(name) << "\">" << read_svg(dir + "/failures/" + name + ".svg")
       << "<figcaption><b>" << esc(name) << "</b> (" << esc(t.cell(fails[i], "family")) << ", "
       << esc(t.cell(fails[i], "finish_reason")) << ", collisions "
       << esc(t.cell(fails[i], "collisions")) << ")<br><a href=\"" << esc(yaml)
       << "\"><code>echorig run " << esc(yaml) << " --out out/" << esc(name)
       << "</code></a></figcaption></figure>\n";
  }
  os << "</div>\n<table><tr><th>case</th><th>family</th><th>seed</th><th>finish</th>"
        "<th>collisions</th><th>reproduce</th></tr>\n";
  for (size_t r : fails) {
    const std::string name = t.cell(r, "case");
    os << "<tr><td>" << esc(name) << "</td><td>" << esc(t.cell(r, "family")) << "</td><td>"
       << esc(t.cell(r, "seed")) << "</td><td>" << esc(t.cell(r, "finish_reason")) << "</td><td>"
       << esc(t.cell(r, "collisions")) << "</td><td><code>echorig run failures/" << esc(name)
       << ".yaml</code></td></tr>\n";
  }
  os << "</table>\n";
}

}  // namespace

void write_report_html(std::ostream& os, const std::string& dir, const Manifest& m,
                       const Table& t) {
  os << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>echorig sweep "
     << esc(m.sweep) << "</title>\n<style>\nbody{font-family:sans-serif;margin:2em;max-width:1400px}"
        "\ntable{border-collapse:collapse;margin:0.5em 0 1.5em}\ntd,th{border:1px solid #bbb;"
        "padding:3px 8px;text-align:right}\nth{background:#eee}\ntd:first-child{text-align:left}"
        "\n.plots svg{margin:0 1em 1em 0}\n.gallery{display:flex;flex-wrap:wrap}\n.gallery "
        "figure{width:440px;margin:0 1em 1em 0}\n.gallery svg{width:100%;height:auto;border:1px "
        "solid #ccc}\n</style></head><body>\n";
  const Group all = group_of(t, "", "");
  const Interval w = wilson95(all.successes, all.cases);
  os << "<h1>echorig sweep: " << esc(m.sweep) << "</h1>\n<p>" << t.rows.size() << " of " << m.cases
     << " cases" << (m.complete ? "" : " (<b>incomplete</b>: the sweep was stopped or is a shard)")
     << "; " << all.successes << " succeeded (" << pct(all.successes, all.cases)
     << ", Wilson 95 % interval " << fx(100 * w.lo, 1) << " - " << fx(100 * w.hi, 1)
     << " %). Spec <code>" << esc(m.spec_path) << "</code>, digest <code>" << esc(m.digest)
     << "</code>. Success: the target area reached with no collision"
     << " (and the spec's criteria, if any).</p>\n";
  success_tables(os, m, t);
  os << "<h2>Plots</h2>\n";
  std::vector<std::string> keys = m.varied;
  keys.insert(keys.begin(), "family");
  for (const std::string& k : keys) plots_for(os, t, k);
  gallery(os, dir, t);
  os << "</body></html>\n";
}

}  // namespace echorig::sweep
