// The search job's report: made from the engine's result, written as
// `motionsim search --json`'s document and as its table.

#include <nlohmann/json.hpp>
#include <sstream>

#include "motionsim/jobs/number_text.h"
#include "motionsim/jobs/search_job.h"
#include "motionsim/jobs/text_table.h"

namespace motionsim {
SearchReport make_search_report(std::string query, std::string index, std::size_t clip_count,
                                const SearchOptions& options, std::optional<std::size_t> excluded,
                                const SearchResult& result,
                                const std::function<ClipLabel(std::size_t)>& label) {
  SearchReport report;
  report.query = std::move(query);
  report.index = std::move(index);
  report.clip_count = clip_count;
  report.options = options;
  report.excluded = excluded;
  if (excluded) report.excluded_name = label(*excluded).name;
  report.stats = result.stats;
  int rank = 0;
  for (const SearchMatch& m : result.matches) {
    const ClipLabel clip = label(static_cast<std::size_t>(m.clip));
    report.results.push_back({++rank, m.clip, clip.name, clip.path, m.start_frame, m.end_frame,
                              m.start_frame / clip.fps, m.end_frame / clip.fps, m.distance,
                              m.score});
  }
  return report;
}

namespace {

nlohmann::json hit_json(const SearchHit& hit) {
  return {{"rank", hit.rank},
          {"clip", hit.clip},
          {"path", hit.path},
          {"distance", hit.distance},
          {"score", hit.score ? nlohmann::json(*hit.score) : nlohmann::json(nullptr)},
          {"start_frame", hit.start_frame},
          {"end_frame", hit.end_frame},
          {"start_s", hit.start_s},
          {"end_s", hit.end_s},
          {"index_clip", hit.index_clip}};
}

}  // namespace

std::string search_hit_json(const SearchHit& hit) { return hit_json(hit).dump(); }

std::string search_report_json(const SearchReport& report, int indent) {
  const SearchOptions& options = report.options;
  nlohmann::json out;
  out["query"] = report.query;
  out["index"] = report.index;
  out["mode"] = std::string(search_mode_name(options.mode));
  out["by"] = std::string(dtw_cost_name(options.by));
  out["k"] = options.k;
  out["band"] = options.band ? nlohmann::json(*options.band) : nlohmann::json(nullptr);
  out["rerank"] = options.rerank ? nlohmann::json(options.rerank->name()) : nlohmann::json(nullptr);
  if (options.rerank) out["shortlist"] = shortlist_size(options);
  out["excluded"] =
      report.excluded ? nlohmann::json(report.excluded_name) : nlohmann::json(nullptr);
  nlohmann::json results = nlohmann::json::array();
  for (const SearchHit& hit : report.results) results.push_back(hit_json(hit));
  out["results"] = results;
  const SearchStats& s = report.stats;
  nlohmann::json stats;
  stats["candidates"] = s.candidates;
  nlohmann::json pruned = nlohmann::json::object();
  for (const PrunedCount& p : s.pruned) pruned[p.bound] = p.count;
  stats["pruned"] = pruned;
  stats["dtw_computed"] = s.dtw_computed;
  stats["seconds"] = s.seconds;
  stats["skipped"] = s.skipped;
  if (options.mode == SearchMode::kSubsequence) {
    stats["cells"] = s.cells;
    stats["cells_pruned"] = s.cells_pruned;
  }
  out["stats"] = stats;
  return out.dump(indent);
}

std::string search_report_text(const SearchReport& report) {
  const SearchOptions& options = report.options;
  std::ostringstream out;
  out << "query: " << report.query << "\nindex: " << report.index << " (" << report.clip_count
      << " clips)\n";
  out << "mode: " << search_mode_name(options.mode) << "  by: " << dtw_cost_name(options.by);
  if (options.band) out << "  band: " << format_number(*options.band);
  if (options.rerank)
    out << "  rerank: " << options.rerank->name() << " over the best " << shortlist_size(options);
  if (report.excluded) out << "  (the query itself, clip " << *report.excluded + 1 << ", excluded)";
  out << "\n\n";
  const bool scored = options.rerank.has_value();
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"rank", "clip", "distance"});
  if (scored) rows.back().push_back("score");
  rows.back().insert(rows.back().end(), {"frames", "seconds", "path"});
  for (const SearchHit& hit : report.results) {
    std::vector<std::string> row = {std::to_string(hit.rank), hit.clip,
                                    format_number(hit.distance)};
    if (scored) row.push_back(hit.score ? format_number(*hit.score) : "-");
    row.push_back(std::to_string(hit.start_frame) + "-" + std::to_string(hit.end_frame));
    row.push_back(format_fixed_decimals(hit.start_s, 3) + "-" +
                  format_fixed_decimals(hit.end_s, 3));
    row.push_back(hit.path);
    rows.push_back(std::move(row));
  }
  out << text_table(rows);
  if (report.results.empty()) out << "(no matches)\n";
  const SearchStats& s = report.stats;
  out << "\n" << s.candidates << " candidates, " << s.dtw_computed << " fully computed";
  std::int64_t pruned = 0;
  for (const PrunedCount& p : s.pruned) pruned += p.count;
  out << ", " << pruned << " pruned (";
  for (std::size_t i = 0; i < s.pruned.size(); ++i)
    out << (i ? ", " : "") << s.pruned[i].bound << " " << s.pruned[i].count;
  out << ")";
  if (s.skipped) out << ", " << s.skipped << " skipped (no path inside the band)";
  out << "; " << format_number(s.seconds) << " s\n";
  return out.str();
}

}  // namespace motionsim
