// `motionsim search QUERY --index LIBRARY.msidx`: the library clips (or, with
// --subsequence, segments of them) nearest to a query under DTW; optionally
// reranked by a correlation metric (the paper's two-stage ranking).
// Definitions: docs/search.md. Exit codes: 0 ok, 1 bad flags, 2 unreadable
// query or index, 3 the query lacks the index's joints or (subsequence) is
// longer than every clip.

#include "motionsim/search/search.h"

#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/error.h"
#include "motionsim/io/load.h"
#include "motionsim/search/motion_index.h"

namespace motionsim::cli {
namespace {

struct SearchCommandOptions {
  std::string query;
  std::string index;
  int k = 10;
  std::string by = "angular";
  std::optional<double> band;
  std::string rerank;
  std::optional<int> shortlist;
  bool subsequence = false;
  bool exclude_self = false;
  bool include_self = false;
  int threads = 0;
  bool brute_force = false;
  bool json = false;
};

// Every flag checked before a file is read.
SearchOptions library_options(const SearchCommandOptions& cli) {
  SearchOptions options;
  options.mode = cli.subsequence ? SearchMode::kSubsequence : SearchMode::kClip;
  if (cli.k < 1) throw_usage("-k must be at least 1, got " + std::to_string(cli.k));
  options.k = cli.k;
  const std::optional<DtwCost> by = parse_dtw_cost(cli.by);
  if (!by) throw_usage("unknown --by '" + cli.by + "' (expected angular or position)");
  options.by = *by;
  if (cli.band && !(*cli.band > 0.0)) {
    throw_usage("--band must be a positive fraction of the longer clip, got " +
                std::to_string(*cli.band));
  }
  options.band = cli.band;
  if (!cli.rerank.empty()) {
    const std::optional<Metric> metric = Metric::parse(cli.rerank);
    if (!metric || !metric->is_correlation()) {
      throw_usage(
          "--rerank needs a correlation metric name (pearson-euler ... kendall-logmap), got '" +
          cli.rerank + "'");
    }
    options.rerank = *metric;
  }
  if (cli.shortlist) {
    if (*cli.shortlist < 1)
      throw_usage("--shortlist must be at least 1, got " + std::to_string(*cli.shortlist));
    if (!options.rerank) throw_usage("--shortlist needs --rerank");
    options.shortlist = *cli.shortlist;
  }
  if (cli.exclude_self && cli.include_self)
    throw_usage("--exclude-self and --include-self contradict each other");
  if (cli.threads < 0)
    throw_usage("--threads must be 0 (all cores) or more, got " + std::to_string(cli.threads));
  options.threads = cli.threads;
  options.prune = !cli.brute_force;
  if (options.mode == SearchMode::kSubsequence && options.band) {
    throw_usage("--band applies to clip mode only, not to --subsequence");
  }
  if (options.mode == SearchMode::kSubsequence && options.rerank) {
    throw_usage("--rerank applies to clip mode only, not to --subsequence");
  }
  return options;
}

std::string pad(const std::string& text, std::size_t width) {
  return text.size() >= width ? text : text + std::string(width - text.size(), ' ');
}

std::string fixed(double value, int decimals) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << value;
  return out.str();
}

void print_table(const SearchCommandOptions& cli, const SearchOptions& options,
                 const MotionIndex& index, const SearchResult& result,
                 std::optional<std::size_t> self) {
  std::cout << "query: " << cli.query << "\nindex: " << cli.index << " (" << index.clip_count()
            << " clips)\n";
  std::cout << "mode: " << search_mode_name(options.mode) << "  by: " << dtw_cost_name(options.by);
  if (options.band) std::cout << "  band: " << format_number(*options.band);
  if (options.rerank) {
    std::cout << "  rerank: " << options.rerank->name() << " over the best "
              << (options.shortlist > 0 ? options.shortlist : 5 * options.k);
  }
  if (self) std::cout << "  (the query itself, clip " << *self + 1 << ", excluded)";
  std::cout << "\n\n";
  const bool scored = options.rerank.has_value();
  std::cout << pad("rank", 6) << pad("clip", 28) << pad("distance", 12)
            << (scored ? pad("score", 12) : "") << pad("frames", 18) << pad("seconds", 20)
            << "path\n";
  int rank = 0;
  for (const SearchMatch& m : result.matches) {
    const ClipView clip = index.clip_unverified(static_cast<std::size_t>(m.clip));
    std::cout << pad(std::to_string(++rank), 6) << pad(std::string(clip.name), 28)
              << pad(format_number(m.distance), 12)
              << (scored ? pad(format_number(*m.score), 12) : "")
              << pad(std::to_string(m.start_frame) + "-" + std::to_string(m.end_frame), 18)
              << pad(fixed(m.start_frame / clip.fps, 3) + "-" + fixed(m.end_frame / clip.fps, 3),
                     20)
              << clip.source_path << "\n";
  }
  if (result.matches.empty()) std::cout << "(no matches)\n";
  const SearchStats& s = result.stats;
  std::cout << "\n" << s.candidates << " candidates, " << s.dtw_computed << " fully computed";
  std::int64_t pruned = 0;
  for (const PrunedCount& p : s.pruned) pruned += p.count;
  std::cout << ", " << pruned << " pruned (";
  for (std::size_t i = 0; i < s.pruned.size(); ++i) {
    std::cout << (i ? ", " : "") << s.pruned[i].bound << " " << s.pruned[i].count;
  }
  std::cout << ")";
  if (s.skipped) std::cout << ", " << s.skipped << " skipped (no path inside the band)";
  std::cout << "; " << format_number(s.seconds) << " s\n";
}

void print_json_result(const SearchCommandOptions& cli, const SearchOptions& options,
                       const MotionIndex& index, const SearchResult& result,
                       std::optional<std::size_t> self) {
  nlohmann::json out;
  out["query"] = cli.query;
  out["index"] = cli.index;
  out["mode"] = std::string(search_mode_name(options.mode));
  out["by"] = std::string(dtw_cost_name(options.by));
  out["k"] = options.k;
  out["band"] = options.band ? nlohmann::json(*options.band) : nlohmann::json(nullptr);
  out["rerank"] = options.rerank ? nlohmann::json(options.rerank->name()) : nlohmann::json(nullptr);
  if (options.rerank) out["shortlist"] = options.shortlist > 0 ? options.shortlist : 5 * options.k;
  out["excluded"] =
      self ? nlohmann::json(index.clip_unverified(*self).name) : nlohmann::json(nullptr);
  nlohmann::json results = nlohmann::json::array();
  int rank = 0;
  for (const SearchMatch& m : result.matches) {
    const ClipView clip = index.clip_unverified(static_cast<std::size_t>(m.clip));
    nlohmann::json r;
    r["rank"] = ++rank;
    r["clip"] = std::string(clip.name);
    r["path"] = std::string(clip.source_path);
    r["distance"] = m.distance;
    r["score"] = m.score ? nlohmann::json(*m.score) : nlohmann::json(nullptr);
    r["start_frame"] = m.start_frame;
    r["end_frame"] = m.end_frame;
    r["start_s"] = m.start_frame / clip.fps;
    r["end_s"] = m.end_frame / clip.fps;
    r["index_clip"] = m.clip;
    results.push_back(r);
  }
  out["results"] = results;
  nlohmann::json stats;
  stats["candidates"] = result.stats.candidates;
  nlohmann::json pruned = nlohmann::json::object();
  for (const PrunedCount& p : result.stats.pruned) pruned[p.bound] = p.count;
  stats["pruned"] = pruned;
  stats["dtw_computed"] = result.stats.dtw_computed;
  stats["seconds"] = result.stats.seconds;
  stats["skipped"] = result.stats.skipped;
  if (options.mode == SearchMode::kSubsequence) {
    stats["cells"] = result.stats.cells;
    stats["cells_pruned"] = result.stats.cells_pruned;
  }
  out["stats"] = stats;
  print_json(out);
}

void run_search(const SearchCommandOptions& cli) {
  SearchOptions options = library_options(cli);
  const MotionIndex index = MotionIndex::open(cli.index);
  const IndexMetadata& metadata = index.metadata();
  const Motion motion = load_motion(cli.query);
  // The query's joints as the index's selection resolves them on its rig.
  const ClipFeatures query =
      extract_clip_features(motion, cli.query, metadata.selection(), metadata.joint_map);
  if (query.joint_count() != index.joint_count() || query.joint_labels != metadata.joint_labels) {
    throw_incompatible(cli.query + ": its joints (" + std::to_string(query.joint_count()) +
                       ") are not the index's (" + std::to_string(index.joint_count()) +
                       ", selection '" + metadata.joint_selection + "')");
  }
  std::optional<std::size_t> self;
  if (!cli.include_self) self = index.find_source(cli.query);
  if (self) options.exclude.push_back(static_cast<int>(*self));

  const SearchResult result = search_library(query.view(), SearchLibrary(index), options);
  if (cli.json) {
    print_json_result(cli, options, index, result, self);
  } else {
    print_table(cli, options, index, result, self);
  }
}

}  // namespace

void add_search_command(CLI::App& app) {
  auto options = std::make_shared<SearchCommandOptions>();
  CLI::App* command = app.add_subcommand("search",
                                         "Find the library clips (or segments, --subsequence) "
                                         "nearest to a query under DTW (docs/search.md)");
  command->add_option("QUERY", options->query, "Query clip (BVH or FBX)")->required();
  command
      ->add_option("--index", options->index,
                   "Library index (.msidx, from `motionsim index build`)")
      ->required();
  command->add_option("-k", options->k, "Number of results")->capture_default_str();
  command->add_option("--by", options->by, "DTW cost and distance: angular or position")
      ->capture_default_str();
  command->add_option("--band", options->band,
                      "Sakoe-Chiba band, a fraction of the longer clip (clip mode)");
  command->add_option("--rerank", options->rerank,
                      "Order the distance stage's shortlist by this correlation metric (e.g. "
                      "kendall-displacement)");
  command->add_option("--shortlist", options->shortlist,
                      "Shortlist size for --rerank (default 5 x k)");
  command->add_flag("--subsequence", options->subsequence,
                    "Find segments of library clips matching the whole query (subsequence DTW)");
  command->add_flag("--exclude-self", options->exclude_self,
                    "Leave out the query's own clip when it is in the index (the default)");
  command->add_flag("--include-self", options->include_self,
                    "Keep the query's own clip among the candidates");
  command
      ->add_option("--threads", options->threads,
                   "Threads (0: all cores); results do not depend on it")
      ->capture_default_str();
  command->add_flag(
      "--brute-force", options->brute_force,
      "Compute every candidate fully, without lower bounds (for checking; same results)");
  command->add_flag("--json", options->json, "Print JSON (full precision) instead of a table");
  command->callback([options] { run_search(*options); });
}

}  // namespace motionsim::cli
