#include "motionsim/report/html_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "motionsim/core/atomic_file.h"
#include "motionsim/core/error.h"
#include "motionsim/report/table1.h"
#include "report/axis_ticks.h"
#include "report/claims_parts.h"
#include "report/number_format.h"

namespace motionsim {

namespace {

constexpr const char* kColours[2] = {"#1f77b4", "#e6730f"};  // more similar set, other set

std::string fixed(double value, int digits = 3) { return detail::format_fixed(value, digits); }

// Green (best) to red (worst) along a column, as the paper's Table 1.
std::string grade(double value, double best, double worst) {
  if (!std::isfinite(value) || !(best != worst)) return "#ffffff";
  double t = (value - best) / (worst - best);
  t = std::clamp(t, 0.0, 1.0);
  const int r = static_cast<int>(120 + 135 * t), g = static_cast<int>(220 - 100 * t),
            b = 130 - static_cast<int>(30 * t);
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", std::min(r, 255), std::min(g, 255),
                std::max(b, 0));
  return buffer;
}

// Overlaid histograms of two score sets, each normalised to its own size so
// sets of different sizes compare. Both axes have round ticks (1-2-5 steps)
// enclosing the data; the bins split each x tick interval evenly.
std::string histogram_svg(const std::vector<double>& first, const std::vector<double>& second,
                          const std::string& first_name, const std::string& second_name,
                          const std::string& title) {
  // The right margin leaves room for half of the last x label, the left one
  // for the y labels ("100%"), so no label is clipped.
  constexpr int kWidth = 440, kHeight = 190, kLeft = 40, kRight = 22, kTop = 26, kBottom = 34,
                kMinBins = 24;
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
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kWidth << "' height='" << kHeight
      << "' viewBox='0 0 " << kWidth << ' ' << kHeight << "' role='img'>";
  svg << "<text x='6' y='16' class='t'>" << html_escape(title) << "</text>";
  if (!std::isfinite(lo)) {
    svg << "<text x='" << kLeft << "' y='" << kHeight / 2 << "'>no scores</text></svg>";
    return svg.str();
  }
  const detail::AxisTicks x_ticks = detail::nice_ticks(lo, hi, 5);
  const int intervals = static_cast<int>(x_ticks.values.size()) - 1;
  const int bins = intervals * detail::bins_per_interval(intervals, kMinBins);
  const double x_lo = x_ticks.low(), x_span = x_ticks.high() - x_ticks.low();
  const double bin_width = x_span / bins;
  std::vector<double> fractions[2] = {std::vector<double>(bins, 0.0),
                                      std::vector<double>(bins, 0.0)};
  const std::vector<double>* sets[2] = {&first, &second};
  double peak = 0.0;
  for (int s = 0; s < 2; ++s) {
    int finite = 0;
    for (double v : *sets[s]) {
      if (!std::isfinite(v)) continue;
      const int bin = std::clamp(static_cast<int>(std::floor((v - x_lo) / bin_width)), 0, bins - 1);
      fractions[s][bin] += 1.0;
      ++finite;
    }
    for (double& f : fractions[s]) {
      if (finite > 0) f /= finite;
      peak = std::max(peak, f);
    }
  }
  // The y axis in percent of each set's pairs, up to a round value at or above the tallest bin.
  const detail::AxisTicks y_ticks = detail::nice_ticks(0.0, std::max(peak, 0.01) * 100.0, 4);
  const double y_top = y_ticks.high() / 100.0;
  auto x_of = [&](double v) { return kLeft + plot_w * (v - x_lo) / x_span; };
  auto y_of = [&](double fraction) { return kTop + plot_h - plot_h * fraction / y_top; };
  // Axes and ticks.
  svg << "<line x1='" << kLeft << "' y1='" << kTop + plot_h << "' x2='" << kLeft + plot_w
      << "' y2='" << kTop + plot_h << "' class='ax'/>";
  svg << "<line x1='" << kLeft << "' y1='" << kTop << "' x2='" << kLeft << "' y2='" << kTop + plot_h
      << "' class='ax'/>";
  for (double v : x_ticks.values) {
    const double x = x_of(v);
    svg << "<line x1='" << x << "' y1='" << kTop + plot_h << "' x2='" << x << "' y2='"
        << kTop + plot_h + 4 << "' class='ax'/><text x='" << x << "' y='" << kTop + plot_h + 16
        << "' text-anchor='middle'>" << detail::tick_label(v, x_ticks.decimals) << "</text>";
  }
  for (double v : y_ticks.values) {
    const double y = y_of(v / 100.0);
    svg << "<line x1='" << kLeft - 4 << "' y1='" << y << "' x2='" << kLeft << "' y2='" << y
        << "' class='ax'/>";
    if (v > 0.0)
      svg << "<line x1='" << kLeft << "' y1='" << y << "' x2='" << kLeft + plot_w << "' y2='" << y
          << "' class='grid'/>";
    svg << "<text x='" << kLeft - 6 << "' y='" << y + 4 << "' text-anchor='end'>"
        << detail::tick_label(v, y_ticks.decimals) << "%</text>";
  }
  for (int s = 0; s < 2; ++s) {
    for (int b = 0; b < bins; ++b) {
      if (fractions[s][b] <= 0.0) continue;
      const double top = y_of(fractions[s][b]);
      svg << "<rect x='" << x_of(x_lo + b * bin_width) << "' y='" << top << "' width='"
          << plot_w / static_cast<double>(bins) << "' height='" << kTop + plot_h - top << "' fill='"
          << kColours[s] << "' fill-opacity='0.55'/>";
    }
  }
  // Legend.
  const std::string names[2] = {first_name, second_name};
  for (int s = 0; s < 2; ++s) {
    const int x = kLeft + 8 + s * 170;
    svg << "<rect x='" << x << "' y='" << kHeight - 12 << "' width='10' height='10' fill='"
        << kColours[s] << "' fill-opacity='0.7'/><text x='" << x + 14 << "' y='" << kHeight - 3
        << "'>" << html_escape(names[s]) << "</text>";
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
  out << "<table><thead><tr><th rowspan='2'>Metric</th><th colspan='2'>Alignment (Aligned vs "
         "Non-aligned)</th>"
         "<th colspan='2'>Similarity (Similar vs Dissimilar)</th></tr><tr><th>Overlap "
         "&darr;</th><th>MAP &uarr;</th>"
         "<th>Overlap &darr;</th><th>MAP &uarr;</th></tr></thead><tbody>";
  for (const Table1Row& row : rows) {
    out << "<tr" << (row.is_mean ? " class='mean'" : "") << "><td>" << html_escape(row.label)
        << "</td>";
    for (int c = 0; c < 4; ++c) {
      const StatisticWithCi s = value(row, c);
      const bool is_best = !row.is_mean && s.value == best[c];
      out << "<td style='background:" << grade(s.value, best[c], worst[c]) << "'>"
          << (is_best ? "<b>" : "") << fixed(s.value) << (is_best ? "</b>" : "");
      if (std::isfinite(s.ci.low))
        out << "<span class='ci'>[" << fixed(s.ci.low) << ", " << fixed(s.ci.high) << "]</span>";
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
  out << "<div class='row'><table><caption>Table 2: &micro;s per frame, correlation metrics "
         "(paper's value in grey)"
         "</caption><thead><tr><th>Rotation "
         "parameter</th><th>Pearson</th><th>Spearman</th><th>Kendall</th></tr>"
         "</thead><tbody>";
  for (Parameterisation p : kAllParameterisations) {
    out << "<tr><td>" << html_escape(parameterisation_label(p)) << "</td>";
    for (CorrelationMethod m : kAllCorrelationMethods) {
      const Metric metric = Metric::correlation(m, p);
      out << "<td>" << us(metric) << " <span class='ci'>" << fixed(paper_us_per_frame(metric), 0)
          << "</span></td>";
    }
    out << "</tr>";
  }
  out << "</tbody></table><table><caption>Table 3: &micro;s per frame, distance "
         "metrics</caption><thead><tr>"
         "<th>Distance metric</th><th>Time</th></tr></thead><tbody>";
  for (DistanceKind kind : {DistanceKind::kAngular, DistanceKind::kPosition,
                            DistanceKind::kVelocity, DistanceKind::kPointCloud}) {
    const Metric metric = Metric::distance(kind);
    out << "<tr><td>" << html_escape(metric_label(metric)) << "</td><td>" << us(metric)
        << " <span class='ci'>" << fixed(paper_us_per_frame(metric), 0) << "</span></td></tr>";
  }
  out << "</tbody></table></div><p class='note'>Mean over " << result.timing_frames
      << " frames of take pairs, one thread, a fresh scorer per metric; the paper's values are "
         "from an Intel i7 at "
         "about 3.85 GHz.</p>";
}

void normality_html(const EvaluationResult& result, std::ostringstream& out) {
  out << "<table><thead><tr><th>Metric</th>";
  for (PairSet set : kAllPairSets)
    out << "<th>" << html_escape(std::string(pair_set_name(set))) << "</th>";
  out << "</tr></thead><tbody>";
  for (const MetricResult& m : result.metrics) {
    out << "<tr><td>" << html_escape(metric_label(m.metric)) << "</td>";
    for (PairSet set : kAllPairSets) {
      const NormalityOfSet& n = m.normality[static_cast<int>(set)];
      auto mark = [](const NormalityResult& r) {
        return !r.valid     ? std::string("&ndash;")
               : r.passes() ? std::string("pass")
                            : std::string("<b>fail</b>");
      };
      out << "<td>SW " << mark(n.shapiro_wilk) << ", skew " << mark(n.skew) << ", kurt "
          << mark(n.kurtosis) << "</td>";
    }
    out << "</tr>";
  }
  out << "</tbody></table>";
}

// Whether two runs gave every metric exactly the same scores.
bool same_scores(const MetricResult& a, const MetricResult& b) { return a.scores == b.scores; }

const MetricResult* find_metric(const EvaluationResult& run, const Metric& metric) {
  for (const MetricResult& m : run.metrics) {
    if (m.metric == metric) return &m;
  }
  return nullptr;
}

// Per metric, the histograms of the two comparisons; with several UTW modes,
// one pair per mode where the modes' scores differ and one shared pair where
// they do not.
void distributions_html(std::span<const EvaluationResult> runs, std::ostringstream& out) {
  for (const MetricResult& m : runs.front().metrics) {
    std::vector<const EvaluationResult*> shown = {&runs.front()};
    bool all_same = true;
    for (std::size_t r = 1; r < runs.size(); ++r) {
      const MetricResult* other = find_metric(runs[r], m.metric);
      if (!other) continue;
      if (!same_scores(m, *other)) {
        all_same = false;
        shown.push_back(&runs[r]);
      }
    }
    out << "<div class='metric'><h3>" << html_escape(metric_label(m.metric))
        << " <span class='ci'>(" << html_escape(m.metric.name());
    if (runs.size() > 1)
      out << (all_same ? "; the same under every UTW mode" : "; differs between UTW modes");
    out << ")</span></h3><div class='plots'>";
    for (const EvaluationResult* run : shown) {
      const MetricResult& rm = *find_metric(*run, m.metric);
      for (Comparison c : {Comparison::kAlignment, Comparison::kSimilarity}) {
        const auto [first, second] = comparison_sets(c);
        const ComparisonResult& r = rm.of(c);
        const std::string mode =
            runs.size() > 1 && !all_same ? std::string(utw_mode_name(run->utw)) + ", " : "";
        const std::string title = mode + std::string(comparison_name(c)) + ": overlap " +
                                  fixed(r.overlap.value) + ", MAP " + fixed(r.map.value) +
                                  (r.expected_direction ? "" : " (reversed)");
        out << "<div class='plot'>"
            << histogram_svg(rm.scores[static_cast<int>(first)],
                             rm.scores[static_cast<int>(second)], std::string(pair_set_name(first)),
                             std::string(pair_set_name(second)), title)
            << "</div>";
      }
    }
    out << "</div></div>";
  }
}

std::string mode_heading(std::span<const EvaluationResult> runs, const EvaluationResult& run) {
  return runs.size() > 1 ? "<h3>UTW " + std::string(utw_mode_name(run.utw)) + "</h3>"
                         : std::string();
}

constexpr const char* kStyle =
    "body{font-family:sans-serif;margin:24px;color:#222;max-width:1320px}"
    "h1{font-size:22px}h2{font-size:18px;margin-top:28px;border-bottom:1px solid "
    "#ccc}h3{font-size:15px}"
    "table{border-collapse:collapse;margin:8px 16px 8px 0;font-size:13px}"
    "th,td{border:1px solid #bbb;padding:3px 7px;text-align:right}th{background:#eee}thead "
    "th:first-child{text-align:left}"
    "td:first-child{text-align:left}tr.mean "
    "td{font-style:italic}caption{text-align:left;font-weight:bold;padding:4px}"
    ".ci{color:#666;font-size:11px;margin-left:4px;white-space:nowrap}.note{color:#555;font-size:"
    "12px;max-width:1000px}"
    ".row{display:flex;flex-wrap:wrap;align-items:flex-start}"
    ".plot{border:1px solid #ddd;margin:4px;padding:2px}.plots{display:flex;flex-wrap:wrap}"
    ".plot svg{display:block;max-width:100%;height:auto}"
    ".metric{margin:6px 0}.metric h3{font-size:14px;margin:6px 0 2px}"
    "svg text{font-family:sans-serif;font-size:11px;fill:#333}svg "
    "text.t{font-size:12px;font-weight:bold}"
    "svg .ax{stroke:#555;stroke-width:1}svg .grid{stroke:#ddd;stroke-width:1}.warn{color:#8a4b00}"
    // Claims: verdict colours, the comparison rows' cells by column verdict.
    "table.claims tr.claim td{background:#f4f4f4;font-weight:bold}table.claims "
    "td.counts{font-weight:normal;"
    "font-size:12px;color:#444}.v{font-weight:bold;white-space:nowrap;text-align:left}.v-holds{"
    "color:#1a7a1a}"
    ".v-rev{color:#b3261e}.v-ns{color:#6b6b6b}.c-holds{background:#dcf2d6}.c-rev{background:#"
    "f8d7d3}"
    "table.claims td .ci{display:block;margin-left:0}table.claims td.counts .ci{display:inline}"
    // Narrow windows: the wide tables scroll instead of squeezing the page.
    ".wide{overflow-x:auto;max-width:100%}"
    ".tall{max-height:24em;overflow-y:auto}"
    "details.library{margin:.5em 0}details.library summary{cursor:pointer}"
    // Print: A4-friendly, colours kept, tables and plots not split across pages.
    "@media print{@page{size:A4;margin:12mm}body{margin:0;max-width:none;font-size:11px}"
    "h2{break-after:avoid;margin-top:16px}h3{break-after:avoid}table{font-size:9.5px;margin:4px 0}"
    "th,td{padding:1px 4px}.ci{font-size:8.5px}.wide{overflow:visible}table.claims{font-size:8.5px}"
    "table.claims .ci{font-size:7.5px}table.claims.detail "
    "td:first-child{min-width:30mm}table.claims td.counts{font-size:8px}"
    "tr,.metric,.plot,.row{break-inside:avoid}thead{display:table-header-group}"
    "*{-webkit-print-color-adjust:exact;print-color-adjust:exact}"
    ".plot{margin:2px;padding:1px}.plot svg{width:86mm}}";

}  // namespace

namespace {

// The takes behind the pairs, one row per movement, folded: a library of 70
// movements keeps the page's top readable, and the box scrolls.
void library_html(const EvaluationResult& result, std::ostringstream& out) {
  std::vector<int> triplets(result.movements.size(), 0);
  for (const TakeTriplet& triplet : result.triplets) ++triplets[triplet.movement];
  std::size_t skipped = 0;
  for (const Movement& m : result.movements) skipped += m.skipped.size();
  for (const Movement& m : result.skipped_movements) skipped += m.skipped.size();
  out << "<details class='library'><summary>Takes: " << result.take_paths.size() << " used in "
      << result.triplets.size() << " triplets of " << result.movements.size() << " movements, "
      << skipped << " skipped</summary><div class='wide tall'><table><thead><tr><th>Movement</th>"
      << "<th>Takes used</th><th>Triplets</th><th>Skipped</th></tr></thead><tbody>";
  const auto row = [&](const Movement& m, int count) {
    out << "<tr><td>" << html_escape(m.name) << "</td><td>" << m.takes.size() << "</td><td>"
        << count << "</td><td>";
    if (!m.skipped.empty()) {
      out << m.skipped.size() << " (" << html_escape(m.skipped.front().reason) << ")";
    }
    out << "</td></tr>";
  };
  for (std::size_t m = 0; m < result.movements.size(); ++m) row(result.movements[m], triplets[m]);
  for (const Movement& m : result.skipped_movements) row(m, 0);
  out << "</tbody></table></div></details>";
}

}  // namespace

std::string html_report(const EvaluationResult& result,
                        const std::vector<ViewerPageLink>& viewer_pages) {
  return html_report(std::span(&result, 1), viewer_pages);
}

std::string html_report(std::span<const EvaluationResult> runs,
                        const std::vector<ViewerPageLink>& viewer_pages) {
  const EvaluationResult& result = runs.front();
  std::ostringstream out;
  out << "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
         "<meta name='viewport' content='width=device-width, initial-scale=1'><title>motionsim "
         "evaluation</title><style>"
      << kStyle << "</style></head><body>";
  out << "<h1>motionsim evaluation (Randall et al. 2023, Table 1)</h1>";
  out << "<p>" << result.movements.size() << " movements, " << result.take_paths.size()
      << " takes in " << result.triplets.size() << " triplets; pairs: ";
  for (PairSet set : kAllPairSets) {
    out << html_escape(std::string(pair_set_name(set))) << " " << result.sets.of(set).size()
        << (set == PairSet::kDissimilar ? "" : ", ");
  }
  if (runs.size() == 1) {
    out << ". UTW mode " << utw_mode_name(result.utw);
  } else {
    out << ". UTW modes";
    for (std::size_t r = 0; r < runs.size(); ++r) {
      out << (r == 0 ? " " : r + 1 == runs.size() ? " and " : ", ") << utw_mode_name(runs[r].utw);
    }
    out << " (Table 1 for each, the claims side by side)";
  }
  out << "; " << result.joint_count << " joints";
  if (result.bootstrap > 0) {
    out << "; 95% intervals from " << result.bootstrap << " bootstrap resamples of movements (seed "
        << result.seed << ")";
  }
  out << ".</p>";
  if (!result.warnings.empty()) {
    out << "<ul class='warn'>";
    for (const std::string& w : result.warnings) out << "<li>" << html_escape(w) << "</li>";
    out << "</ul>";
  }
  library_html(result, out);
  out << "<h2>Table 1: overlap and MAP</h2>";
  for (const EvaluationResult& run : runs) {
    out << mode_heading(runs, run) << "<div class='wide'>";
    table1_html(run, out);
    out << "</div>";
  }
  out << "<p class='note'>Overlap (eq. 8, Mann-Whitney U / (n<sub>a</sub> n<sub>b</sub>), folded "
         "to [0, 0.5]): lower "
         "is better. MAP (eqs. 9-10): higher is better. Colour from green (best metric) to red "
         "(worst) per column; "
         "best in bold; mean rows in italics. Distances are normalised per joint over the two sets "
         "compared.</p>";
  out << "<h2 id='claims'>The paper's claims, tested</h2><div class='wide'>"
      << detail::claims_html(runs) << "</div>";
  out << viewer_pages_html(result, viewer_pages);
  out << "<h2>Tables 2 and 3: time per frame</h2>";
  if (runs.size() > 1 && !result.timing.empty()) {
    out << "<p class='note'>Measured in the UTW " << utw_mode_name(result.utw) << " run.</p>";
  }
  timing_html(result, out);
  out << "<h2>Score distributions</h2><p class='note'>Each plot shows the share of each set's "
         "pairs per score bin "
         "(the two sets a metric must separate). Distances are the normalised scores the tests "
         "used.</p>";
  distributions_html(runs, out);
  out << "<h2>Normality of the score sets (alpha 0.05)</h2>";
  for (const EvaluationResult& run : runs) {
    out << mode_heading(runs, run);
    normality_html(run, out);
  }
  out << "<p class='note'>SW: Shapiro-Wilk (Royston 1995); skew: D'Agostino; kurt: Anscombe-Glynn. "
         "A failing test is "
         "why the overlap test is the non-parametric Mann-Whitney U.</p>";
  out << "</body></html>\n";
  return out.str();
}

void write_report_dir(const EvaluationResult& result, const std::string& dir,
                      const std::vector<std::string>& inputs,
                      const std::vector<ViewerPageLink>& viewer_pages) {
  write_report_dir(std::span(&result, 1), dir, inputs, viewer_pages);
}

void write_report_dir(std::span<const EvaluationResult> runs, const std::string& dir,
                      const std::vector<std::string>& inputs,
                      const std::vector<ViewerPageLink>& viewer_pages) {
  namespace fs = std::filesystem;
  const EvaluationResult& result = runs.front();
  std::error_code ec;
  const fs::path target = fs::weakly_canonical(fs::absolute(dir), ec);
  for (const std::string& input : inputs) {
    std::error_code input_ec;
    const fs::path in = fs::weakly_canonical(fs::absolute(input), input_ec);
    if (!ec && !input_ec && in == target)
      throw_invalid_argument("refusing to write the report into input " + input);
  }
  ensure_output_folder(dir, "the report folder is not a folder", "report folder");
  const fs::path base(dir);
  std::vector<std::string> all_inputs = inputs;
  all_inputs.insert(all_inputs.end(), result.take_paths.begin(), result.take_paths.end());
  // One scores file, or one per UTW mode when there are several.
  std::vector<std::pair<std::string, const EvaluationResult*>> score_files;
  if (runs.size() == 1) {
    score_files.emplace_back("scores.csv", &result);
  } else {
    for (const EvaluationResult& run : runs)
      score_files.emplace_back("scores-" + std::string(utw_mode_name(run.utw)) + ".csv", &run);
  }
  std::vector<std::string> names = {"table1.md", "table1.json", "report.html"};
  for (const auto& [name, run] : score_files) names.push_back(name);
  for (const std::string& name : names)
    refuse_overwriting_inputs((base / name).string(), all_inputs);
  write_file_atomic((base / "table1.md").string(), evaluation_markdown(runs));
  write_file_atomic((base / "table1.json").string(), evaluation_json(runs));
  for (const auto& [name, run] : score_files)
    write_file_atomic((base / name).string(), scores_csv(*run));
  write_file_atomic((base / "report.html").string(), html_report(runs, viewer_pages));
}

}  // namespace motionsim
