// The retrieval benchmark's documents: JSON, the table people read, and the
// HTML page (`motionsim index evaluate --json | --report DIR`).

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "motionsim/core/atomic_file.h"
#include "motionsim/jobs/number_text.h"
#include "motionsim/jobs/retrieval_job.h"
#include "motionsim/jobs/text_table.h"
#include "motionsim/view/html_text.h"

namespace motionsim {
namespace {

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json value_json(const RetrievalValue& v) {
  return {{"value", number(v.value)}, {"low", number(v.ci.low)}, {"high", number(v.ci.high)}};
}

std::string fixed3(double v) { return std::isfinite(v) ? format_fixed_decimals(v, 3) : "-"; }

// "0.930 [0.901, 0.957]", or the value alone without bootstrap.
std::string with_interval(const RetrievalValue& v) {
  std::string out = fixed3(v.value);
  if (std::isfinite(v.ci.low)) out += " [" + fixed3(v.ci.low) + ", " + fixed3(v.ci.high) + "]";
  return out;
}

std::string heading(const RetrievalResult& r) {
  std::ostringstream out;
  out << "Retrieval by label '" << r.label_column << "' (" << r.labels << ") on " << r.index << ": "
      << r.labelled << " labelled clips of " << r.clips << ", " << r.queries
      << (r.sampled ? " sampled" : "") << " queries, " << r.classes << " classes; top-" << r.k
      << ", rerank shortlist " << r.shortlist << ", band "
      << (r.band ? format_number(*r.band) : std::string("none"));
  return out.str();
}

std::string interval_note(const RetrievalResult& r) {
  return r.bootstrap > 0 ? "[95% interval over " + std::to_string(r.bootstrap) +
                               " resamples of the classes, seed " + std::to_string(r.seed) + "]"
                         : "(no bootstrap)";
}

}  // namespace

std::string retrieval_json(const RetrievalResult& r, int indent) {
  nlohmann::json out;
  out["index"] = r.index;
  out["labels"] = r.labels;
  out["label_column"] = r.label_column;
  out["k"] = r.k;
  out["shortlist"] = r.shortlist;
  out["band"] = r.band ? nlohmann::json(*r.band) : nlohmann::json(nullptr);
  out["clips"] = r.clips;
  out["labelled"] = r.labelled;
  out["queries"] = r.queries;
  out["sampled"] = r.sampled;
  out["classes"] = r.classes;
  out["query_clips"] = r.query_clips;
  out["bootstrap"] = r.bootstrap;
  out["seed"] = r.seed;
  out["map_definition"] =
      "AP@k over the top-k list, normalised by min(relevant clips, min(k, clips - 1)); "
      "means over queries";
  nlohmann::json rankings = nlohmann::json::array();
  for (const RankingRetrieval& ranking : r.rankings) {
    nlohmann::json classes = nlohmann::json::array();
    for (const ClassRetrieval& c : ranking.classes) {
      classes.push_back({{"label", c.label},
                         {"clips", c.clips},
                         {"queries", c.queries},
                         {"precision", c.precision},
                         {"recall", c.recall},
                         {"map", c.map}});
    }
    rankings.push_back({{"name", ranking.name},
                        {"precision", value_json(ranking.precision)},
                        {"recall", value_json(ranking.recall)},
                        {"map", value_json(ranking.map)},
                        {"classes", classes}});
  }
  out["rankings"] = rankings;
  out["warnings"] = warning_lines(r.warnings);
  nlohmann::json details = nlohmann::json::array();
  for (const EvaluationWarning& w : r.warnings)
    details.push_back({{"kind", w.kind}, {"count", w.names.size()}, {"names", w.names}});
  out["warning_details"] = details;
  out["seconds"] = r.seconds;
  return out.dump(indent);
}

std::string retrieval_text(const RetrievalResult& r) {
  std::ostringstream out;
  out << heading(r) << "\n\n";
  const std::string k = std::to_string(r.k);
  const std::size_t width = r.bootstrap > 0 ? 24 : 10;
  out << pad("ranking", 30) << pad("P@" + k, width) << pad("R@" + k, width) << "MAP@" << k << '\n';
  for (const RankingRetrieval& ranking : r.rankings) {
    out << pad(ranking.name, 30) << pad(with_interval(ranking.precision), width)
        << pad(with_interval(ranking.recall), width) << with_interval(ranking.map) << '\n';
  }
  out << interval_note(r) << "\n\n";
  // MAP by class for the distance rankings and the best rerank.
  std::size_t best = 2;
  for (std::size_t i = 2; i < r.rankings.size(); ++i)
    if (r.rankings[i].map.value > r.rankings[best].map.value) best = i;
  std::vector<std::size_t> shown = {0, 1};
  if (best < r.rankings.size()) shown.push_back(best);
  out << "MAP@" << k << " by class\n" << pad("class", 32) << pad("clips", 7) << pad("queries", 9);
  for (std::size_t i : shown) out << pad(r.rankings[i].name, 28);
  out << '\n';
  for (std::size_t c = 0; c < r.rankings.front().classes.size(); ++c) {
    const ClassRetrieval& row = r.rankings.front().classes[c];
    out << pad(row.label, 32) << pad(std::to_string(row.clips), 7)
        << pad(std::to_string(row.queries), 9);
    for (std::size_t i : shown) out << pad(fixed3(r.rankings[i].classes[c].map), 28);
    out << '\n';
  }
  out << "(every ranking by class: in the JSON document and the HTML report)\n";
  return out.str();
}

std::string retrieval_html(const RetrievalResult& r) {
  const std::string k = std::to_string(r.k);
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
         "<title>motionsim retrieval benchmark</title><style>"
         "body{font-family:system-ui,sans-serif;margin:2em;max-width:70em;color:#222}"
         "table{border-collapse:collapse;margin:0.5em 0}"
         "td,th{padding:0.2em 0.7em;border-bottom:1px solid #ddd;text-align:right}"
         "td:first-child,th:first-child{text-align:left}"
         ".ci{color:#777;font-size:0.85em}details{margin:0.3em 0}"
         "</style></head><body>\n<h1>Retrieval benchmark by label</h1>\n<p>"
      << html_escape(heading(r)) << ".</p>\n<p>Precision@" << k << ", recall@" << k << " and MAP@"
      << k << " (AP over the top-" << k
      << " list, normalised by min(relevant clips, list length)), means over queries; "
      << html_escape(interval_note(r)) << ". docs/search.md, \"Retrieval benchmark\".</p>\n";
  auto cell = [&](const RetrievalValue& v) {
    out << "<td>" << fixed3(v.value);
    if (std::isfinite(v.ci.low))
      out << " <span class='ci'>[" << fixed3(v.ci.low) << ", " << fixed3(v.ci.high) << "]</span>";
    out << "</td>";
  };
  out << "<h2>Every ranking</h2>\n<table><tr><th>ranking</th><th>P@" << k << "</th><th>R@" << k
      << "</th><th>MAP@" << k << "</th></tr>\n";
  for (const RankingRetrieval& ranking : r.rankings) {
    out << "<tr><td>" << html_escape(ranking.name) << "</td>";
    cell(ranking.precision);
    cell(ranking.recall);
    cell(ranking.map);
    out << "</tr>\n";
  }
  out << "</table>\n<h2>By class</h2>\n";
  for (const RankingRetrieval& ranking : r.rankings) {
    out << "<details><summary>" << html_escape(ranking.name) << ": MAP@" << k << ' '
        << fixed3(ranking.map.value) << "</summary>\n<table><tr><th>class</th><th>clips</th>"
        << "<th>queries</th><th>P@" << k << "</th><th>R@" << k << "</th><th>MAP@" << k
        << "</th></tr>\n";
    for (const ClassRetrieval& c : ranking.classes) {
      out << "<tr><td>" << html_escape(c.label) << "</td><td>" << c.clips << "</td><td>"
          << c.queries << "</td><td>" << fixed3(c.precision) << "</td><td>" << fixed3(c.recall)
          << "</td><td>" << fixed3(c.map) << "</td></tr>\n";
    }
    out << "</table></details>\n";
  }
  if (!r.warnings.empty()) {
    out << "<h2>Warnings</h2>\n<ul>\n";
    for (const std::string& line : warning_lines(r.warnings))
      out << "<li>" << html_escape(line) << "</li>\n";
    out << "</ul>\n";
  }
  out << "</body></html>\n";
  return out.str();
}

void write_retrieval_report(const RetrievalResult& result, const std::string& dir) {
  ensure_output_folder(dir, "not a folder", "the report folder");
  const std::filesystem::path base(dir);
  const std::vector<std::string> inputs = {result.index, result.labels};
  for (const char* name : {"retrieval.json", "retrieval.txt", "report.html"})
    refuse_overwriting_inputs((base / name).string(), inputs);
  write_file_atomic((base / "retrieval.json").string(), retrieval_json(result) + "\n");
  write_file_atomic((base / "retrieval.txt").string(), retrieval_text(result));
  write_file_atomic((base / "report.html").string(), retrieval_html(result));
}

}  // namespace motionsim
