// `motionsim search QUERY... --index LIBRARY.msidx`: the library clips (or,
// with --subsequence, segments of them) nearest to each query under DTW;
// optionally reranked by a correlation metric (the paper's two-stage
// ranking). The index is opened once for every query (files, folders of
// them, or --queries-from-index: every clip of the index against the rest).
// Definitions: docs/search.md. Exit codes: 0 ok, 1 bad flags, 2 unreadable
// query or index, 3 a query lacks the index's joints or (subsequence) is
// longer than every clip.

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/error.h"
#include "motionsim/jobs/search_job.h"

namespace motionsim::cli {
namespace {

struct SearchCommandOptions {
  SearchJob job;
  std::string rerank;
  bool exclude_self = false;
  bool include_self = false;
  bool json = false;
};

void run_search_command(SearchCommandOptions& cli) {
  if (cli.exclude_self && cli.include_self)
    throw_invalid_argument("--exclude-self and --include-self contradict each other");
  SearchJob& job = cli.job;
  job.request.exclude_self = !cli.include_self;
  if (!cli.rerank.empty()) job.request.rerank = cli.rerank;
  refuse_problems("search", job.validate());
  // One query file: the document as it always was; several queries (or a
  // folder, or the index's own clips): one document per line.
  const bool lines = job.queries_from_index || job.queries.size() != 1 ||
                     std::filesystem::is_directory(job.queries.front());
  bool first = true;
  run_search(job, [&](const SearchReport& report) {
    if (cli.json) {
      std::cout << search_report_json(report, lines ? -1 : 2) << '\n';
    } else {
      std::cout << (first ? "" : "\n") << search_report_text(report);
    }
    std::cout.flush();
    first = false;
  });
}

}  // namespace

void add_search_command(CLI::App& app) {
  auto options = std::make_shared<SearchCommandOptions>();
  SearchJob& job = options->job;
  SearchRequest& request = job.request;
  CLI::App* command = app.add_subcommand(
      "search",
      "Find the library clips (or segments, --subsequence) nearest to each query under DTW "
      "(docs/search.md); the index is opened once for all queries");
  command->add_option("QUERY", job.queries,
                      "Query clips (BVH or FBX), or folders of them; with --json, one document "
                      "per line when there are several");
  command->add_flag("--queries-from-index", job.queries_from_index,
                    "Every clip of the index as a query against the rest (a k-NN graph of the "
                    "library; one JSON document per line)");
  command->add_option("--index", job.index, "Library index (.msidx, from `motionsim index build`)")
      ->required();
  command->add_option("-k", request.k, "Number of results")->capture_default_str();
  command->add_option("--by", request.by, "DTW cost and distance: angular or position")
      ->capture_default_str();
  command->add_option("--band", request.band,
                      "Sakoe-Chiba band, a fraction of the longer clip (clip mode)");
  command->add_option("--rerank", options->rerank,
                      "Order the distance stage's shortlist by this correlation metric (e.g. "
                      "kendall-displacement)");
  command->add_option(
      "--shortlist", request.shortlist,
      "Shortlist size for --rerank, at least k (default " + shortlist_default_text() + ")");
  command->add_flag("--subsequence", request.subsequence,
                    "Find segments of library clips matching the whole query (subsequence DTW)");
  command->add_flag("--exclude-self", options->exclude_self,
                    "Leave out the query's own clip when it is in the index (the default)");
  command->add_flag("--include-self", options->include_self,
                    "Keep the query's own clip among the candidates");
  command
      ->add_option("--threads", request.threads,
                   "Threads (0: all cores); results do not depend on it")
      ->capture_default_str();
  command->add_flag(
      "--brute-force", request.brute_force,
      "Compute every candidate fully, without lower bounds (for checking; same results)");
  command->add_flag("--json", options->json, "Print JSON (full precision) instead of a table");
  command->callback([options] { run_search_command(*options); });
}

}  // namespace motionsim::cli
