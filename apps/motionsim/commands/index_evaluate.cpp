// `motionsim index evaluate LIBRARY.msidx --labels FILE.csv [--label-column NAME]
//  [--ignore-unlabelled] [-k 10] [--shortlist N] [--queries N] [--seed S] [--band B]
//  [--bootstrap N] [--threads N] [--json] [--report DIR]`: the retrieval
// benchmark by label (jobs/retrieval_job.h, docs/search.md "Retrieval
// benchmark"). The flags become a RetrievalRequest; the library runs it and
// writes its table, JSON and page.

#include <iostream>
#include <memory>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/jobs/retrieval_job.h"
#include "motionsim/search/search.h"
#include "progress.h"

namespace motionsim::cli {
namespace {

struct EvaluateIndexOptions {
  RetrievalRequest request;
  std::string report_dir;
  bool json = false;
};

void run_index_evaluate(const EvaluateIndexOptions& options) {
  refuse_problems("index evaluate", options.request.validate());
  std::unique_ptr<ProgressBar> bar;
  RetrievalProgress progress;
  progress.begin = [&](std::size_t total) {
    bar = std::make_unique<ProgressBar>("queries", static_cast<long>(total));
  };
  progress.advance = [&](std::size_t steps) { bar->advance(static_cast<long>(steps)); };
  const RetrievalResult result = run_retrieval(options.request, &progress);
  bar.reset();
  for (const std::string& line : warning_lines(result.warnings))
    std::cerr << "motionsim: warning: " << line << '\n';
  std::cout << (options.json ? retrieval_json(result) + "\n" : retrieval_text(result));
  if (!options.report_dir.empty()) {
    write_retrieval_report(result, options.report_dir);
    std::cerr << "motionsim: wrote " << options.report_dir
              << "/{retrieval.json,retrieval.txt,report.html}\n";
  }
}

}  // namespace

void add_index_evaluate_command(CLI::App& index) {
  auto options = std::make_shared<EvaluateIndexOptions>();
  RetrievalRequest& request = options->request;
  CLI::App* command = index.add_subcommand(
      "evaluate",
      "Retrieval benchmark by label: every labelled clip as a query against the rest, "
      "precision@k, recall@k and MAP per ranking (angular, position, rerank by each "
      "correlation metric), per class and overall, with bootstrap intervals over classes");
  command->add_option("library", request.index, "The library index (.msidx)")->required();
  command
      ->add_option("--labels", request.labels,
                   "CSV manifest with a header row, a 'file' column (path relative to the "
                   "manifest, or a file name) and a label column")
      ->required();
  command->add_option("--label-column", request.label_column, "The manifest's label column")
      ->capture_default_str();
  command->add_flag("--ignore-unlabelled", request.ignore_unlabelled,
                    "Manifest mismatches as warnings: unlisted clips are neither queries nor "
                    "candidates");
  command->add_option("-k", request.k, "List length of every ranking")->capture_default_str();
  command->add_option("--shortlist", request.shortlist,
                      "Angular shortlist reranked by each metric, at least k (default " +
                          shortlist_default_text() + ")");
  command->add_option("--queries", request.queries,
                      "A seeded, class-stratified sample of this many queries (default: all)");
  command->add_option("--seed", request.seed, "Seed of the sample and the bootstrap")
      ->capture_default_str();
  command->add_option("--band", request.band,
                      "Sakoe-Chiba band of every DTW, a fraction of the longer clip");
  command
      ->add_option("--bootstrap", request.bootstrap, "Resamples of the classes (0: no intervals)")
      ->capture_default_str();
  command
      ->add_option("--threads", request.threads,
                   "Threads (0: all cores); results do not depend on it")
      ->capture_default_str();
  command->add_flag("--json", options->json, "Print JSON (full precision) instead of a table");
  command->add_option("--report", options->report_dir,
                      "Write retrieval.json, retrieval.txt and report.html into this folder");
  command->callback([options] { run_index_evaluate(*options); });
}

}  // namespace motionsim::cli
