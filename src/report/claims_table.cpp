#include "motionsim/report/claims_table.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "motionsim/report/table1.h"
#include "report/claims_parts.h"
#include "report/number_format.h"

namespace motionsim {

namespace {

// "+0.012", "-0.004"; "0.000" only for exactly 0, so that a bound that
// rounds to zero still shows on which side of 0 it lies ("+0.000").
std::string signed_fixed(double value, int digits = 3) {
  if (!std::isfinite(value)) return "n/a";
  if (value == 0.0) return detail::format_fixed(0.0, digits);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%+.*f", digits, value);
  return buffer;
}

std::string interval_text(const ConfidenceInterval& ci) {
  if (!std::isfinite(ci.low) || !std::isfinite(ci.high)) return {};
  return "[" + signed_fixed(ci.low) + ", " + signed_fixed(ci.high) + "]";
}

std::string difference_text(const PairedDifference& d) {
  const std::string ci = interval_text(d.ci);
  return ci.empty() ? signed_fixed(d.value) : signed_fixed(d.value) + " " + ci;
}

std::string counts_text(const ClaimResult& claim) {
  return std::to_string(claim.holds) + " of " + std::to_string(claim.comparisons.size()) +
         " hold, " + std::to_string(claim.not_separated) + " not separated, " +
         std::to_string(claim.reversed) + " reversed";
}

std::string comparison_text(const ClaimComparison& c) {
  return claim_side_label(c.a) + " vs " + claim_side_label(c.b);
}

std::string settings_text(const EvaluationResult& result) {
  std::string text =
      "UTW " + std::string(utw_mode_name(result.utw)) + "; paired bootstrap over movements";
  if (result.bootstrap > 0) {
    text +=
        ", " + std::to_string(result.bootstrap) + " resamples, seed " + std::to_string(result.seed);
  } else {
    text += " off (0 resamples): no intervals, no verdicts";
  }
  return text;
}

constexpr const char* kRule =
    "Overlap diff = overlap(B) - overlap(A) and MAP diff = MAP(A) - MAP(B), so a positive value "
    "favours A (the "
    "claim) in both columns (+0.000: positive but below 0.0005; 0.000: exactly 0); [low, high]: "
    "95% percentile "
    "interval of the per-resample differences, A and B on the same resamples. A comparison holds "
    "when both intervals lie above 0, is reversed when both lie below 0, and is "
    "not separated otherwise; a claim holds when all its comparisons hold and is reversed when any "
    "is reversed.";

const ClaimResult* find_claim(std::span<const ClaimResult> claims, const std::string& key) {
  for (const ClaimResult& c : claims) {
    if (c.claim.key == key) return &c;
  }
  return nullptr;
}

const ComparisonTest* find_comparison(const ClaimResult* claim, const ClaimComparison& comparison) {
  if (!claim) return nullptr;
  for (const ComparisonTest& t : claim->comparisons) {
    if (t.comparison.a.key == comparison.a.key && t.comparison.b.key == comparison.b.key) return &t;
  }
  return nullptr;
}

std::string verdict_class(Verdict v) {
  switch (v) {
    case Verdict::kHolds:
      return "holds";
    case Verdict::kReversed:
      return "rev";
    case Verdict::kNotSeparated:
      return "ns";
    case Verdict::kUntested:
      return "untested";
  }
  return "";
}

std::string difference_html(const PairedDifference& d) {
  std::string out = "<td class='c-" + verdict_class(d.verdict) + "'>" + signed_fixed(d.value);
  const std::string ci = interval_text(d.ci);
  if (!ci.empty()) out += "<span class='ci'>" + ci + "</span>";
  return out + "</td>";
}

std::string verdict_html(Verdict v, const std::string& tag = "td") {
  return "<" + tag + " class='v v-" + verdict_class(v) + "'>" + std::string(verdict_name(v)) +
         "</" + tag + ">";
}

}  // namespace

std::string claim_side_label(const ClaimSide& side) {
  if (side.is_mean()) return side.label;
  return side.metrics.empty() ? side.key : metric_label(side.metrics.front());
}

std::string claims_markdown(const EvaluationResult& result) {
  const std::vector<ClaimResult> claims = test_claims(result);
  std::ostringstream out;
  out << "Claims tested (" << settings_text(result) << ")\n\n";
  if (claims.empty()) {
    out << "No claim can be tested with the metrics evaluated.\n";
    return out.str();
  }
  out << "| Claim; comparison A vs B | Overlap diff [95%] | MAP diff [95%] | Verdict "
         "|\n|---|---|---|---|\n";
  int number = 0;
  for (const ClaimResult& claim : claims) {
    out << "| **" << ++number << ". " << claim.claim.statement << "** | | | **"
        << verdict_name(claim.verdict) << "** (" << counts_text(claim) << ") |\n";
    for (const ComparisonTest& t : claim.comparisons) {
      out << "| " << comparison_text(t.comparison) << " | " << difference_text(t.overlap) << " | "
          << difference_text(t.map) << " | " << verdict_name(t.verdict) << " |\n";
    }
  }
  out << '\n' << kRule << '\n';
  return out.str();
}

std::string claims_summary_markdown(std::span<const EvaluationResult> runs) {
  if (runs.empty()) return {};
  std::vector<std::vector<ClaimResult>> tested;
  for (const EvaluationResult& run : runs) tested.push_back(test_claims(run));
  std::ostringstream out;
  out << "Claims by UTW mode\n\n| Claim | Task";
  for (const EvaluationResult& run : runs) out << " | UTW " << utw_mode_name(run.utw);
  out << " |\n|---|---";
  for (std::size_t r = 0; r < runs.size(); ++r) out << "|---";
  out << "|\n";
  int number = 0;
  for (const ClaimResult& claim : tested.front()) {
    out << "| " << ++number << ". " << claim.claim.statement << " | "
        << comparison_name(claim.claim.task);
    for (const auto& run_claims : tested) {
      const ClaimResult* c = find_claim(run_claims, claim.claim.key);
      if (!c) {
        out << " | -";
        continue;
      }
      out << " | " << verdict_name(c->verdict) << " (" << c->holds << "/" << c->comparisons.size()
          << " hold, " << c->reversed << " reversed)";
    }
    out << " |\n";
  }
  return out.str();
}

namespace detail {

nlohmann::json claims_json(std::span<const ClaimResult> claims) {
  auto number = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  auto difference = [&](const PairedDifference& d) {
    return nlohmann::json{{"value", number(d.value)},
                          {"ci", {number(d.ci.low), number(d.ci.high)}},
                          {"verdict", std::string(verdict_name(d.verdict))}};
  };
  auto side = [](const ClaimSide& s) {
    nlohmann::json metrics = nlohmann::json::array();
    for (const Metric& m : s.metrics) metrics.push_back(m.name());
    return nlohmann::json{{"key", s.key}, {"label", claim_side_label(s)}, {"metrics", metrics}};
  };
  nlohmann::json out = nlohmann::json::array();
  for (const ClaimResult& claim : claims) {
    nlohmann::json comparisons = nlohmann::json::array();
    for (const ComparisonTest& t : claim.comparisons) {
      comparisons.push_back({{"a", side(t.comparison.a)},
                             {"b", side(t.comparison.b)},
                             {"overlap_diff", difference(t.overlap)},
                             {"map_diff", difference(t.map)},
                             {"verdict", std::string(verdict_name(t.verdict))}});
    }
    out.push_back({{"key", claim.claim.key},
                   {"statement", claim.claim.statement},
                   {"task", std::string(comparison_name(claim.claim.task))},
                   {"verdict", std::string(verdict_name(claim.verdict))},
                   {"holds", claim.holds},
                   {"not_separated", claim.not_separated},
                   {"reversed", claim.reversed},
                   {"comparisons", comparisons}});
  }
  return out;
}

std::string claims_html(std::span<const EvaluationResult> runs) {
  std::ostringstream out;
  if (runs.empty()) return {};
  std::vector<std::vector<ClaimResult>> tested;
  for (const EvaluationResult& run : runs) tested.push_back(test_claims(run));
  if (tested.front().empty()) return "<p>No claim can be tested with the metrics evaluated.</p>";
  const int modes = static_cast<int>(runs.size());

  // Summary: one row per claim, one verdict per UTW mode.
  out << "<table class='claims'><thead><tr><th>Claim</th><th>Task</th>";
  for (const EvaluationResult& run : runs) out << "<th>UTW " << utw_mode_name(run.utw) << "</th>";
  out << "</tr></thead><tbody>";
  int number = 0;
  for (const ClaimResult& claim : tested.front()) {
    out << "<tr><td><a href='#claim-" << claim.claim.key << "'>" << ++number << ". "
        << html_escape(claim.claim.statement) << "</a></td><td>"
        << comparison_name(claim.claim.task) << "</td>";
    for (const auto& run_claims : tested) {
      const ClaimResult* c = find_claim(run_claims, claim.claim.key);
      if (!c) {
        out << "<td>&ndash;</td>";
        continue;
      }
      out << "<td class='v v-" << verdict_class(c->verdict) << "'>" << verdict_name(c->verdict)
          << "<span class='ci'>" << c->holds << "/" << c->comparisons.size() << " hold";
      if (c->reversed > 0) out << ", " << c->reversed << " reversed";
      out << "</span></td>";
    }
    out << "</tr>";
  }
  out << "</tbody></table>";

  // Detail: every comparison, the modes side by side.
  out << "<table class='claims detail'><thead><tr><th rowspan='2'>Comparison (A vs B)</th>";
  for (const EvaluationResult& run : runs)
    out << "<th colspan='3'>UTW " << utw_mode_name(run.utw) << "</th>";
  out << "</tr><tr>";
  for (int r = 0; r < modes; ++r)
    out << "<th>&Delta; overlap</th><th>&Delta; MAP</th><th>Verdict</th>";
  out << "</tr></thead><tbody>";
  number = 0;
  for (const ClaimResult& claim : tested.front()) {
    out << "<tr class='claim' id='claim-" << claim.claim.key << "'><td>" << ++number << ". "
        << html_escape(claim.claim.statement) << " <span class='ci'>("
        << comparison_name(claim.claim.task) << ")</span></td>";
    for (const auto& run_claims : tested) {
      const ClaimResult* c = find_claim(run_claims, claim.claim.key);
      if (!c) {
        out << "<td colspan='3'>&ndash;</td>";
        continue;
      }
      out << "<td colspan='2' class='counts'>" << counts_text(*c) << "</td>"
          << verdict_html(c->verdict);
    }
    out << "</tr>";
    for (const ComparisonTest& t : claim.comparisons) {
      out << "<tr><td>" << html_escape(comparison_text(t.comparison)) << "</td>";
      for (const auto& run_claims : tested) {
        const ComparisonTest* other =
            find_comparison(find_claim(run_claims, claim.claim.key), t.comparison);
        if (!other) {
          out << "<td colspan='3'>&ndash;</td>";
          continue;
        }
        out << difference_html(other->overlap) << difference_html(other->map)
            << verdict_html(other->verdict);
      }
      out << "</tr>";
    }
  }
  out << "</tbody></table>";
  out << "<p class='note'>&Delta; overlap = overlap(B) &minus; overlap(A) and &Delta; MAP = MAP(A) "
         "&minus; MAP(B): "
         "positive favours A, the claim, in both columns (+0.000: positive but below 0.0005; "
         "0.000: exactly 0). Brackets: 95% percentile interval of the per-resample "
         "differences, A and B evaluated on the same bootstrap resamples of movements (those of "
         "Table 1). A "
         "comparison <b>holds</b> when both intervals lie above 0 (green cells), is "
         "<b>reversed</b> when both lie "
         "below 0 (red), and is <b>not separated</b> otherwise; a claim holds when all its "
         "comparisons hold and is "
         "reversed when any is reversed. Each interval is a marginal 95% interval: no correction "
         "for the number of "
         "comparisons.</p>";
  return out.str();
}

}  // namespace detail

}  // namespace motionsim
