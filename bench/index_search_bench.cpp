// Search on a real library index, opened once (issue 22, items 1 and 6):
// every query is one of the index's own clips, excluding itself, searched
// pruned and by brute force in the same run, and reported per content class
// (the clip name's field `--class-field`, underscore-separated: Bandai's
// `dataset-2_{content}_{style}_NNN` gives the content at field 1).
//
//   motionsim_index_search_bench LIB.msidx [--per-class N] [--by angular|position]
//       [--rerank METRIC [--shortlist N]] [--band F] [-k K] [--threads T] [--repeat R]
//       [--gaps] [--vary V [--write-index OUT.msidx]] [--class-field F]
//
// Per class: median and 95th percentile of the pruned query's wall time
// (best of R runs per query), the brute force's median, the speed-up of each
// query (brute / pruned) at its median and minimum, the CPU time of the
// process's threads per pruned query and the CPU speed-up (the comparison
// that survives a loaded machine), DTWs computed and the mean pruned count
// per stage. --pruned-only skips the brute force (for a profiler); --only CLASS queries one
// content class. Every pruned result is compared with the brute force's (clip, distance,
// score); any difference is reported and makes the exit status 1.
//
// --gaps: for each query also the true distance of every candidate and each
// bound of the cascade (detail::clip_mode_bounds, unabandoned), reported as
// the mean ratio bound / distance over the candidates within 2x of the k-th
// distance (the ones a bound must separate from the top k), and how many
// candidates lie within 1.1x, 1.5x and 2x of the k-th distance.
//
// --vary V: the library in memory, each clip followed by V varied copies
// (time-stretched by 0.85 .. 1.15 with nearest-frame resampling, each
// joint's rotation turned by a small constant offset and positions
// shifted by the same rotation; summaries recomputed): a real-like library
// (1 + V) times the index's size, with the index's classes; --write-index
// also writes it as an index file (--per-class 0: only that).

#include <sys/resource.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/metrics/metric.h"
#include "motionsim/search/index_writer.h"
#include "motionsim/search/motion_index.h"
#include "motionsim/search/search.h"
#include "motionsim/search/search_summaries.h"
#include "search/search_engine.h"

namespace {

using namespace motionsim;

struct Args {
  std::string index;
  int per_class = 2;
  DtwCost by = DtwCost::kAngular;
  std::optional<Metric> rerank;
  int shortlist = 0;  // 0: search.h's default
  double band = 0.1;
  int k = 10;
  int threads = 2;
  int repeat = 3;
  bool gaps = false;
  int vary = 0;
  int class_field = -1;
  std::string write_index;
  std::string only_class;    // for profiling one content class
  bool pruned_only = false;  // for profiling: no brute force, no comparison
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "index_search_bench: %s\n", why.c_str());
  std::exit(1);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(s + " needs a value");
      return argv[++i];
    };
    if (s == "--per-class") {
      a.per_class = std::stoi(value());
    } else if (s == "--by") {
      const std::string v = value();
      a.by = v == "position" ? DtwCost::kPosition : DtwCost::kAngular;
    } else if (s == "--rerank") {
      a.rerank = Metric::parse(value());
      if (!a.rerank) usage("unknown metric " + s);
    } else if (s == "--shortlist") {
      a.shortlist = std::stoi(value());
      if (a.shortlist < 1) usage("--shortlist must be at least 1");
    } else if (s == "--band") {
      a.band = std::stod(value());
    } else if (s == "-k") {
      a.k = std::stoi(value());
    } else if (s == "--threads") {
      a.threads = std::stoi(value());
    } else if (s == "--repeat") {
      a.repeat = std::stoi(value());
    } else if (s == "--gaps") {
      a.gaps = true;
    } else if (s == "--vary") {
      a.vary = std::stoi(value());
    } else if (s == "--pruned-only") {
      a.pruned_only = true;
    } else if (s == "--write-index") {
      a.write_index = value();
    } else if (s == "--only") {
      a.only_class = value();
    } else if (s == "--class-field") {
      a.class_field = std::stoi(value());
    } else if (!s.empty() && s[0] != '-' && a.index.empty()) {
      a.index = s;
    } else {
      usage("unknown argument " + s);
    }
  }
  if (a.index.empty()) usage("give an index (.msidx)");
  return a;
}

std::string class_of(std::string_view name, int field) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = name.find('_', start);
    parts.emplace_back(name.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  if (field < 0) field = parts.size() >= 4 ? 1 : 0;
  return field < static_cast<int>(parts.size()) ? parts[field] : parts.back();
}

// A library in memory: owned features and summaries of every clip.
struct OwnedLibrary {
  std::vector<ClipFeatures> clips;
  std::vector<std::vector<NamedArray>> arrays;
  std::vector<ClipView> views;
  std::vector<ClipSummaries> summaries;
  void finish() {
    views.clear();
    for (const ClipFeatures& f : clips) views.push_back(f.view());
    arrays.clear();
    for (const ClipView& v : views) arrays.push_back(search_summaries(v));
    summaries.clear();
    for (const std::vector<NamedArray>& a : arrays) summaries.push_back(clip_summaries(a));
  }
};

ClipFeatures owned(const ClipView& v) {
  ClipFeatures f;
  f.name = v.name;
  f.source_path = v.source_path;
  f.fps = v.fps;
  f.frame_count = v.frame_count;
  f.joint_labels.assign(v.joint_labels.begin(), v.joint_labels.end());
  f.rig_joint_names.assign(v.rig_joint_names.begin(), v.rig_joint_names.end());
  f.euler_orders.assign(v.euler_orders.begin(), v.euler_orders.end());
  f.rotations.assign(v.rotations.begin(), v.rotations.end());
  f.euler_deg.assign(v.euler_deg.begin(), v.euler_deg.end());
  f.positions.assign(v.positions.begin(), v.positions.end());
  return f;
}

// A varied copy: time-stretched by `stretch` (nearest frame), each joint's
// rotation pre-multiplied by a small fixed rotation, positions turned by the
// root joint's offset. Euler angles dropped (not consistent any more).
ClipFeatures varied(const ClipFeatures& src, int copy, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> stretch_of(0.85, 1.15);
  std::normal_distribution<double> angle(0.0, 0.03);  // radians, about 1.7 degrees
  ClipFeatures f = src;
  f.name = src.name + "~v" + std::to_string(copy);
  f.source_path = src.source_path + "~v" + std::to_string(copy);
  f.euler_deg.clear();
  const double stretch = stretch_of(rng);
  const int frames = std::max(2, static_cast<int>(std::lround(src.frame_count * stretch)));
  const int joints = src.joint_count();
  std::vector<Eigen::Quaterniond> offsets;
  for (int q = 0; q < joints; ++q) {
    const Eigen::Vector3d axis(angle(rng), angle(rng), angle(rng));
    const double a = axis.norm();
    offsets.emplace_back(a > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(a, axis / a))
                               : Eigen::Quaterniond::Identity());
  }
  f.frame_count = frames;
  f.rotations.assign(static_cast<std::size_t>(frames) * joints * 4, 0.0);
  f.positions.assign(static_cast<std::size_t>(frames) * joints * 3, 0.0);
  for (int i = 0; i < frames; ++i) {
    const int s = std::min(
        src.frame_count - 1,
        static_cast<int>(std::lround(i * (src.frame_count - 1.0) / std::max(1, frames - 1))));
    for (int q = 0; q < joints; ++q) {
      const double* r = &src.rotations[(static_cast<std::size_t>(s) * joints + q) * 4];
      const Eigen::Quaterniond turned = offsets[q] * Eigen::Quaterniond(r[0], r[1], r[2], r[3]);
      double* out = &f.rotations[(static_cast<std::size_t>(i) * joints + q) * 4];
      out[0] = turned.w();
      out[1] = turned.x();
      out[2] = turned.y();
      out[3] = turned.z();
      const double* p = &src.positions[(static_cast<std::size_t>(s) * joints + q) * 3];
      const Eigen::Vector3d moved = offsets[0] * Eigen::Vector3d(p[0], p[1], p[2]);
      double* po = &f.positions[(static_cast<std::size_t>(i) * joints + q) * 3];
      po[0] = moved.x();
      po[1] = moved.y();
      po[2] = moved.z();
    }
  }
  return f;
}

bool same(const SearchResult& a, const SearchResult& b) {
  if (a.matches.size() != b.matches.size()) return false;
  for (std::size_t r = 0; r < a.matches.size(); ++r) {
    const SearchMatch& x = a.matches[r];
    const SearchMatch& y = b.matches[r];
    if (x.clip != y.clip || x.distance != y.distance || x.score.has_value() != y.score.has_value())
      return false;
    if (x.score && !(*x.score == *y.score || (std::isnan(*x.score) && std::isnan(*y.score))))
      return false;
  }
  return true;
}

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double x = p * (v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(x));
  const std::size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (x - lo) * (v[hi] - v[lo]);
}

// CPU seconds of the whole process (all threads): the comparison that
// survives a loaded machine.
double process_cpu_s() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

struct QueryRecord {
  std::string cls;
  double pruned_s = 0, brute_s = 0, pruned_cpu = 0, brute_cpu = 0;
  SearchStats stats;
  bool identical = true;
  // --gaps
  std::vector<double> ratio_sum;  // per stage, over the near candidates
  int near = 0, within11 = 0, within15 = 0, within2 = 0;
};

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse(argc, argv);
  const MotionIndex index = MotionIndex::open(args.index);
  index.verify();  // checksums paid once, outside the timings

  // The library searched: the index's views (with its stored arrays), or
  // the varied library in memory.
  std::vector<ClipView> views = index.clips_unverified();
  std::optional<SearchLibrary> library;
  OwnedLibrary lib;
  if (args.vary > 0) {
    std::mt19937_64 rng(20261221);
    for (const ClipView& v : views) {
      const ClipFeatures original = owned(v);
      lib.clips.push_back(original);
      for (int c = 1; c <= args.vary; ++c) lib.clips.push_back(varied(original, c, rng));
    }
    lib.finish();
    views = lib.views;
    library.emplace(lib.views, lib.summaries);
    if (!args.write_index.empty()) {
      // The varied library as an index file (for whole-process timings).
      IndexMetadata metadata = index.metadata();
      metadata.extra.clear();
      IndexWriter writer(args.write_index, metadata);
      for (const ClipView& v : views) writer.add(v);
      const std::uint64_t bytes = writer.commit();
      std::printf("wrote %s: %zu clips, %llu bytes\n", args.write_index.c_str(), views.size(),
                  static_cast<unsigned long long>(bytes));
      if (args.per_class == 0) return 0;
    }
  } else {
    library.emplace(index);
  }

  // Queries: per class, `per_class` clips spread evenly over the class's
  // clips (originals only when varied).
  std::map<std::string, std::vector<int>> by_class;
  for (int c = 0; c < static_cast<int>(views.size()); ++c) {
    if (views[c].name.find('~') != std::string_view::npos) continue;
    by_class[class_of(views[c].name, args.class_field)].push_back(c);
  }
  std::vector<std::pair<std::string, int>> queries;
  for (const auto& [cls, members] : by_class) {
    if (!args.only_class.empty() && cls != args.only_class) continue;
    for (int q = 0; q < args.per_class && q < static_cast<int>(members.size()); ++q) {
      queries.emplace_back(cls, members[(2 * q + 1) * members.size() / (2 * args.per_class)]);
    }
  }

  SearchOptions options;
  options.k = args.k;
  options.by = args.by;
  options.band = args.band;
  options.rerank = args.rerank;
  options.shortlist = args.shortlist;
  options.threads = args.threads;
  const std::string rerank = args.rerank ? ", rerank " + args.rerank->name() + " over " +
                                               std::to_string(shortlist_size(options))
                                         : std::string();
  std::printf("library %s: %zu clips%s, %zu queries, k %d, band %.3g, by %s%s, %d threads\n",
              args.index.c_str(), views.size(), args.vary ? " (varied in memory)" : "",
              queries.size(), args.k, args.band,
              args.by == DtwCost::kAngular ? "angular" : "position", rerank.c_str(), args.threads);

  std::vector<QueryRecord> records;
  bool all_identical = true;
  for (const auto& [cls, q] : queries) {
    QueryRecord rec;
    rec.cls = cls;
    options.exclude = {q};
    SearchResult pruned, brute;
    rec.pruned_s = rec.brute_s = rec.pruned_cpu = rec.brute_cpu = 1e300;
    for (int r = 0; r < args.repeat; ++r) {
      options.prune = true;
      double cpu = process_cpu_s();
      pruned = search_library(views[q], *library, options);
      rec.pruned_cpu = std::min(rec.pruned_cpu, process_cpu_s() - cpu);
      rec.pruned_s = std::min(rec.pruned_s, pruned.stats.seconds);
      if (args.pruned_only) continue;
      options.prune = false;
      cpu = process_cpu_s();
      brute = search_library(views[q], *library, options);
      rec.brute_cpu = std::min(rec.brute_cpu, process_cpu_s() - cpu);
      rec.brute_s = std::min(rec.brute_s, brute.stats.seconds);
    }
    rec.stats = pruned.stats;
    rec.identical = args.pruned_only || same(pruned, brute);
    if (!rec.identical) {
      all_identical = false;
      std::printf("DIFFERENT RESULTS for query %s\n", std::string(views[q].name).c_str());
    }
    if (args.gaps) {
      // True distances of every candidate (the brute force's top list does
      // not have them all), then the bounds of the near ones.
      std::vector<double> d(views.size(), std::numeric_limits<double>::infinity());
      for (std::size_t c = 0; c < views.size(); ++c) {
        if (static_cast<int>(c) == q) continue;
        try {
          d[c] = clip_distance(views[c], views[q], args.by, args.band);
        } catch (const Error&) {
        }
      }
      std::vector<double> sorted = d;
      std::sort(sorted.begin(), sorted.end());
      const double kth = sorted[args.k - 1];
      for (std::size_t c = 0; c < views.size(); ++c) {
        if (!std::isfinite(d[c])) continue;
        if (d[c] <= 1.1 * kth) ++rec.within11;
        if (d[c] <= 1.5 * kth) ++rec.within15;
        if (d[c] <= 2.0 * kth) ++rec.within2;
        if (d[c] <= kth || d[c] > 2.0 * kth) continue;
        const std::vector<double> b =
            detail::clip_mode_bounds(views[q], views[c], args.by, args.band, library->summaries(c));
        if (rec.ratio_sum.empty()) rec.ratio_sum.assign(b.size(), 0.0);
        for (std::size_t s = 0; s < b.size(); ++s) rec.ratio_sum[s] += b[s] / d[c];
        ++rec.near;
      }
    }
    records.push_back(rec);
  }

  // Per class and overall.
  std::map<std::string, std::vector<const QueryRecord*>> groups;
  for (const QueryRecord& r : records) {
    groups[r.cls].push_back(&r);
    groups["(all)"].push_back(&r);
  }
  std::printf("\n%-20s %3s %7s %7s %8s %6s %6s %7s %6s %5s  pruned per stage (mean)\n", "class",
              "n", "med_ms", "p95_ms", "brute_ms", "x_med", "x_min", "cpu_ms", "xcpu", "dtw");
  for (const auto& [cls, rs] : groups) {
    std::vector<double> t, b, x, dtw, cpu, xcpu;
    std::vector<double> stage(rs.front()->stats.pruned.size(), 0.0);
    for (const QueryRecord* r : rs) {
      t.push_back(1e3 * r->pruned_s);
      b.push_back(1e3 * r->brute_s);
      x.push_back(r->brute_s / r->pruned_s);
      cpu.push_back(1e3 * r->pruned_cpu);
      xcpu.push_back(r->brute_cpu / std::max(1e-6, r->pruned_cpu));
      dtw.push_back(static_cast<double>(r->stats.dtw_computed));
      for (std::size_t s = 0; s < stage.size(); ++s)
        stage[s] += static_cast<double>(r->stats.pruned[s].count) / rs.size();
    }
    if (args.pruned_only) {  // no brute force: its columns and the speed-ups left blank
      std::printf("%-20s %3zu %7.2f %7.2f %8s %6s %6s %7.2f %6s %5.0f ", cls.c_str(), rs.size(),
                  quantile(t, 0.5), quantile(t, 0.95), "-", "-", "-", quantile(cpu, 0.5), "-",
                  quantile(dtw, 0.5));
    } else {
      std::printf("%-20s %3zu %7.2f %7.2f %8.1f %6.1f %6.1f %7.2f %6.1f %5.0f ", cls.c_str(),
                  rs.size(), quantile(t, 0.5), quantile(t, 0.95), quantile(b, 0.5),
                  quantile(x, 0.5), *std::min_element(x.begin(), x.end()), quantile(cpu, 0.5),
                  quantile(xcpu, 0.5), quantile(dtw, 0.5));
    }
    for (std::size_t s = 0; s < stage.size(); ++s)
      std::printf(" %s %.0f", rs.front()->stats.pruned[s].bound.c_str(), stage[s]);
    std::printf("\n");
  }
  if (args.gaps) {
    std::printf("\n%-22s %6s %6s %6s  mean bound/distance over candidates in (d_k, 2 d_k]\n",
                "class", "<=1.1", "<=1.5", "<=2");
    for (const auto& [cls, rs] : groups) {
      double w11 = 0, w15 = 0, w2 = 0;
      std::vector<double> ratio;
      int near = 0;
      for (const QueryRecord* r : rs) {
        w11 += r->within11 / static_cast<double>(rs.size());
        w15 += r->within15 / static_cast<double>(rs.size());
        w2 += r->within2 / static_cast<double>(rs.size());
        if (ratio.empty()) ratio.assign(r->ratio_sum.size(), 0.0);
        for (std::size_t s = 0; s < r->ratio_sum.size(); ++s) ratio[s] += r->ratio_sum[s];
        near += r->near;
      }
      std::printf("%-22s %6.0f %6.0f %6.0f ", cls.c_str(), w11, w15, w2);
      const char* names[] = {"clip_box",    "segment_box",  "envelope",
                             "joint_cones", "joint_minima", "column_minima"};
      for (std::size_t s = 0; s < ratio.size() && s < 6; ++s)
        std::printf(" %s %.3f", names[s], near ? ratio[s] / near : 0.0);
      std::printf("\n");
    }
  }
  std::printf("\nresults identical to the brute force: %s\n", args.pruned_only
                                                                  ? "not compared (--pruned-only)"
                                                              : all_identical ? "yes"
                                                                              : "NO");
  return all_identical ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "index_search_bench: %s\n", e.what());
  return 2;
}
