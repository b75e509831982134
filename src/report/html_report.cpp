#include "motionsim/report/html_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "motionsim/core/atomic_file.h"
#include "motionsim/core/error.h"
#include "motionsim/report/table1.h"
#include "report/number_format.h"

namespace motionsim {

namespace {

constexpr const char* kColours[2] = {"#1f77b4", "#e6730f"};  // more similar set, other set

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string fixed(double value, int digits = 3) { return detail::format_fixed(value, digits); }

// A short tick label for any magnitude.
std::string tick(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

// Green (best) to red (worst) along a column, as the paper's Table 1.
std::string grade(double value, double best, double worst) {
  if (!std::isfinite(value) || !(best != worst)) return "#ffffff";
  double t = (value - best) / (worst - best);
  t = std::clamp(t, 0.0, 1.0);
  const int r = static_cast<int>(120 + 135 * t), g = static_cast<int>(220 - 100 * t), b = 130 - static_cast<int>(30 * t);
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", std::min(r, 255), std::min(g, 255), std::max(b, 0));
  return buffer;
}

// Overlaid histograms of two score sets, each normalised to its own size so
// sets of different sizes compare.
std::string histogram_svg(const std::vector<double>& first, const std::vector<double>& second,
                          const std::string& first_name, const std::string& second_name, const std::string& title) {
  constexpr int kWidth = 440, kHeight = 190, kLeft = 36, kRight = 10, kTop = 26, kBottom = 34, kBins = 30;
  const int plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto* set : {&first, &second}) {
    for (double v : *set) {
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kWidth << "' height='" << kHeight << "' viewBox='0 0 "
      << kWidth << ' ' << kHeight << "' role='img'>";
  svg << "<text x='" << kLeft << "' y='16' class='t'>" << escape(title) << "</text>";
  if (!std::isfinite(lo)) {
    svg << "<text x='" << kLeft << "' y='" << kHeight / 2 << "'>no scores</text></svg>";
    return svg.str();
  }
  if (hi == lo) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double bin_width = (hi - lo) / kBins;
  std::vector<double> fractions[2] = {std::vector<double>(kBins, 0.0), std::vector<double>(kBins, 0.0)};
  const std::vector<double>* sets[2] = {&first, &second};
  double peak = 0.0;
  for (int s = 0; s < 2; ++s) {
    int finite = 0;
    for (double v : *sets[s]) {
      if (!std::isfinite(v)) continue;
      const int bin = std::min(kBins - 1, static_cast<int>((v - lo) / bin_width));
      fractions[s][bin] += 1.0;
      ++finite;
    }
    for (double& f : fractions[s]) {
      if (finite > 0) f /= finite;
      peak = std::max(peak, f);
    }
  }
  if (peak <= 0.0) peak = 1.0;
  // Axes.
  svg << "<line x1='" << kLeft << "' y1='" << kTop + plot_h << "' x2='" << kLeft + plot_w << "' y2='" << kTop + plot_h
      << "' class='ax'/>";
  svg << "<line x1='" << kLeft << "' y1='" << kTop << "' x2='" << kLeft << "' y2='" << kTop + plot_h << "' class='ax'/>";
  for (int i = 0; i <= 4; ++i) {
    const double x = kLeft + plot_w * i / 4.0;
    svg << "<line x1='" << x << "' y1='" << kTop + plot_h << "' x2='" << x << "' y2='" << kTop + plot_h + 4
        << "' class='ax'/><text x='" << x << "' y='" << kTop + plot_h + 16 << "' text-anchor='middle'>"
        << tick(lo + (hi - lo) * i / 4.0) << "</text>";
  }
  svg << "<text x='" << kLeft - 4 << "' y='" << kTop + 8 << "' text-anchor='end'>" << static_cast<int>(peak * 100 + 0.5)
      << "%</text>";
  svg << "<text x='" << kLeft - 4 << "' y='" << kTop + plot_h << "' text-anchor='end'>0</text>";
  for (int s = 0; s < 2; ++s) {
    for (int b = 0; b < kBins; ++b) {
      if (fractions[s][b] <= 0.0) continue;
      const double h = plot_h * fractions[s][b] / peak;
      svg << "<rect x='" << kLeft + plot_w * b / static_cast<double>(kBins) << "' y='" << kTop + plot_h - h
          << "' width='" << plot_w / static_cast<double>(kBins) << "' height='" << h << "' fill='" << kColours[s]
          << "' fill-opacity='0.55'/>";
    }
  }
  // Legend.
  const std::string names[2] = {first_name, second_name};
  for (int s = 0; s < 2; ++s) {
    const int x = kLeft + 8 + s * 170;
    svg << "<rect x='" << x << "' y='" << kHeight - 12 << "' width='10' height='10' fill='" << kColours[s]
        << "' fill-opacity='0.7'/><text x='" << x + 14 << "' y='" << kHeight - 3 << "'>" << escape(names[s]) << "</text>";
  }
  svg << "</svg>";
  return svg.str();
}

void table1_html(const EvaluationResult& result, std::ostringstream& out) {
  const std::vector<Table1Row> rows = table1_rows(result);
  // Column extremes over metric rows: best and worst for the colour grade.
  double best[4], worst[4];
  for (int c = 0; c < 4; ++c) {
    best[c] = c % 2 == 0 ? INFINITY : -INFINITY;
    worst[c] = -best[c];
  }
  auto value = [](const Table1Row& row, int column) {
    return column % 2 == 0 ? row.overlap[column / 2] : row.map[column / 2];
  };
  for (const Table1Row& row : rows) {
    if (row.is_mean) continue;
    for (int c = 0; c < 4; ++c) {
      const double v = value(row, c).value;
      if (!std::isfinite(v)) continue;
      if (c % 2 == 0) {
        best[c] = std::min(best[c], v);
        worst[c] = std::max(worst[c], v);
      } else {
        best[c] = std::max(best[c], v);
        worst[c] = std::min(worst[c], v);
      }
    }
  }
  out << "<table><thead><tr><th rowspan='2'>Metric</th><th colspan='2'>Alignment (Aligned vs Non-aligned)</th>"
         "<th colspan='2'>Similarity (Similar vs Dissimilar)</th></tr><tr><th>Overlap &darr;</th><th>MAP &uarr;</th>"
         "<th>Overlap &darr;</th><th>MAP &uarr;</th></tr></thead><tbody>";
  for (const Table1Row& row : rows) {
    out << "<tr" << (row.is_mean ? " class='mean'" : "") << "><td>" << escape(row.label) << "</td>";
    for (int c = 0; c < 4; ++c) {
      const StatisticWithCi s = value(row, c);
      const bool is_best = !row.is_mean && s.value == best[c];
      out << "<td style='background:" << grade(s.value, best[c], worst[c]) << "'>" << (is_best ? "<b>" : "")
          << fixed(s.value) << (is_best ? "</b>" : "");
      if (std::isfinite(s.ci.low)) out << "<span class='ci'>[" << fixed(s.ci.low) << ", " << fixed(s.ci.high) << "]</span>";
      out << "</td>";
    }
    out << "</tr>";
  }
  out << "</tbody></table>";
}

void timing_html(const EvaluationResult& result, std::ostringstream& out) {
  if (result.timing.empty()) {
    out << "<p>Timing was not measured in this run.</p>";
    return;
  }
  auto us = [&](const Metric& metric) {
    for (const MetricTiming& t : result.timing) {
      if (t.metric == metric) return fixed(t.mean_us_per_frame, 2);
    }
    return std::string("-");
  };
  out << "<div class='row'><table><caption>Table 2: &micro;s per frame, correlation metrics (paper's value in grey)"
         "</caption><thead><tr><th>Rotation parameter</th><th>Pearson</th><th>Spearman</th><th>Kendall</th></tr>"
         "</thead><tbody>";
  for (Parameterisation p : kAllParameterisations) {
    out << "<tr><td>" << escape(parameterisation_label(p)) << "</td>";
    for (CorrelationMethod m : kAllCorrelationMethods) {
      const Metric metric = Metric::correlation(m, p);
      out << "<td>" << us(metric) << " <span class='ci'>" << fixed(paper_us_per_frame(metric), 0) << "</span></td>";
    }
    out << "</tr>";
  }
  out << "</tbody></table><table><caption>Table 3: &micro;s per frame, distance metrics</caption><thead><tr>"
         "<th>Distance metric</th><th>Time</th></tr></thead><tbody>";
  for (DistanceKind kind : {DistanceKind::kAngular, DistanceKind::kPosition, DistanceKind::kVelocity,
                            DistanceKind::kPointCloud}) {
    const Metric metric = Metric::distance(kind);
    out << "<tr><td>" << escape(metric_label(metric)) << "</td><td>" << us(metric) << " <span class='ci'>"
        << fixed(paper_us_per_frame(metric), 0) << "</span></td></tr>";
  }
  out << "</tbody></table></div><p class='note'>Mean over " << result.timing_frames
      << " frames of take pairs, one thread, a fresh scorer per metric; the paper's values are from an Intel i7 at "
         "about 3.85 GHz.</p>";
}

void normality_html(const EvaluationResult& result, std::ostringstream& out) {
  out << "<table><thead><tr><th>Metric</th>";
  for (PairSet set : kAllPairSets) out << "<th>" << escape(std::string(pair_set_name(set))) << "</th>";
  out << "</tr></thead><tbody>";
  for (const MetricResult& m : result.metrics) {
    out << "<tr><td>" << escape(metric_label(m.metric)) << "</td>";
    for (PairSet set : kAllPairSets) {
      const NormalityOfSet& n = m.normality[static_cast<int>(set)];
      auto mark = [](const NormalityResult& r) {
        return !r.valid ? std::string("&ndash;") : r.passes() ? std::string("pass") : std::string("<b>fail</b>");
      };
      out << "<td>SW " << mark(n.shapiro_wilk) << ", skew " << mark(n.skew) << ", kurt " << mark(n.kurtosis) << "</td>";
    }
    out << "</tr>";
  }
  out << "</tbody></table>";
}

}  // namespace

std::string html_report(const EvaluationResult& result, const std::vector<ViewerPageLink>& viewer_pages) {
  std::ostringstream out;
  out << "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>motionsim evaluation</title><style>"
         "body{font-family:sans-serif;margin:24px;color:#222;max-width:1320px}"
         "h1{font-size:22px}h2{font-size:18px;margin-top:28px;border-bottom:1px solid #ccc}"
         "table{border-collapse:collapse;margin:8px 16px 8px 0;font-size:13px}"
         "th,td{border:1px solid #bbb;padding:3px 7px;text-align:right}th{background:#eee}"
         "td:first-child{text-align:left}tr.mean td{font-style:italic}caption{text-align:left;font-weight:bold;padding:4px}"
         ".ci{color:#666;font-size:11px;margin-left:4px}.note{color:#555;font-size:12px}"
         ".row{display:flex;flex-wrap:wrap;align-items:flex-start}"
         ".plot{border:1px solid #ddd;margin:4px;padding:2px}.plots{display:flex;flex-wrap:wrap}"
         ".metric{margin:6px 0}.metric h3{font-size:14px;margin:6px 0 2px}"
         "svg text{font-family:sans-serif;font-size:11px;fill:#333}svg text.t{font-size:12px;font-weight:bold}"
         "svg .ax{stroke:#555;stroke-width:1}.warn{color:#8a4b00}"
         "</style></head><body>";
  out << "<h1>motionsim evaluation (Randall et al. 2023, Table 1)</h1>";
  out << "<p>" << result.movements.size() << " movements of three takes; pairs: ";
  for (PairSet set : kAllPairSets) {
    out << escape(std::string(pair_set_name(set))) << " " << result.sets.of(set).size()
        << (set == PairSet::kDissimilar ? "" : ", ");
  }
  out << ". UTW mode " << utw_mode_name(result.utw) << "; " << result.joint_count << " joints";
  if (result.bootstrap > 0) {
    out << "; 95% intervals from " << result.bootstrap << " bootstrap resamples of movements (seed " << result.seed << ")";
  }
  out << ".</p>";
  if (!result.warnings.empty()) {
    out << "<ul class='warn'>";
    for (const std::string& w : result.warnings) out << "<li>" << escape(w) << "</li>";
    out << "</ul>";
  }
  out << "<h2>Table 1: overlap and MAP</h2>";
  table1_html(result, out);
  out << "<p class='note'>Overlap (eq. 8, Mann-Whitney U / (n<sub>a</sub> n<sub>b</sub>), folded to [0, 0.5]): lower "
         "is better. MAP (eqs. 9-10): higher is better. Colour from green (best metric) to red (worst) per column; "
         "best in bold; mean rows in italics. Distances are normalised per joint over the two sets compared.</p>";
  out << viewer_pages_html(result, viewer_pages);
  out << "<h2>Tables 2 and 3: time per frame</h2>";
  timing_html(result, out);
  out << "<h2>Score distributions</h2><p class='note'>Each plot shows the share of each set's pairs per score bin "
         "(the two sets a metric must separate). Distances are the normalised scores the tests used.</p>";
  for (const MetricResult& m : result.metrics) {
    out << "<div class='metric'><h3>" << escape(metric_label(m.metric)) << " <span class='ci'>(" << escape(m.metric.name())
        << ")</span></h3><div class='plots'>";
    for (Comparison c : {Comparison::kAlignment, Comparison::kSimilarity}) {
      const auto [first, second] = comparison_sets(c);
      const ComparisonResult& r = m.of(c);
      const std::string title = std::string(comparison_name(c)) + ": overlap " + fixed(r.overlap.value) + ", MAP " +
                                fixed(r.map.value) + (r.expected_direction ? "" : " (reversed)");
      out << "<div class='plot'>"
          << histogram_svg(m.scores[static_cast<int>(first)], m.scores[static_cast<int>(second)],
                           std::string(pair_set_name(first)), std::string(pair_set_name(second)), title)
          << "</div>";
    }
    out << "</div></div>";
  }
  out << "<h2>Normality of the score sets (alpha 0.05)</h2>";
  normality_html(result, out);
  out << "<p class='note'>SW: Shapiro-Wilk (Royston 1995); skew: D'Agostino; kurt: Anscombe-Glynn. A failing test is "
         "why the overlap test is the non-parametric Mann-Whitney U.</p>";
  out << "</body></html>\n";
  return out.str();
}

void write_report_dir(const EvaluationResult& result, const std::string& dir, const std::vector<std::string>& inputs,
                      const std::vector<ViewerPageLink>& viewer_pages) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target = fs::weakly_canonical(fs::absolute(dir), ec);
  for (const std::string& input : inputs) {
    std::error_code input_ec;
    const fs::path in = fs::weakly_canonical(fs::absolute(input), input_ec);
    if (!ec && !input_ec && in == target) throw_usage("--report: refusing to write the report into input " + input);
  }
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw Error(ErrorCode::kOutput, "--report: not a folder", dir);
  }
  fs::create_directories(dir, ec);
  if (ec) throw Error(ErrorCode::kOutput, "cannot create report folder: " + ec.message(), dir);
  const fs::path base(dir);
  std::vector<std::string> all_inputs = inputs;
  for (const Movement& m : result.movements) all_inputs.insert(all_inputs.end(), m.takes.begin(), m.takes.end());
  for (const char* name : {"table1.md", "table1.json", "scores.csv", "report.html"}) {
    refuse_overwriting_inputs((base / name).string(), all_inputs);
  }
  write_file_atomic((base / "table1.md").string(), table1_markdown(result) + "\n" + timing_tables_markdown(result));
  write_file_atomic((base / "table1.json").string(), evaluation_json(result));
  write_file_atomic((base / "scores.csv").string(), scores_csv(result));
  write_file_atomic((base / "report.html").string(), html_report(result, viewer_pages));
}

}  // namespace motionsim
