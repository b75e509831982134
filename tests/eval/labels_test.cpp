#include "motionsim/eval/labels.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "motionsim/core/error.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

// The error of `f`, which must throw Error.
template <typename F>
Error error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no Error thrown";
  return Error(ErrorKind::kInvalidArgument, "none");
}

TEST(LabelManifest, ParsesHeaderQuotesAndColumns) {
  const std::string text =
      "\xEF\xBB\xBF"
      "file,content,style,content_style\r\n"
      "a_walk_normal_001.bvh,walk,normal,walk_normal\r\n"
      "\n"
      "\"sub/b, with comma.bvh\",\"run \"\"fast\"\"\",elderly,run_elderly\n";
  const LabelManifest content = parse_label_manifest(text, "m.csv", "content");
  ASSERT_EQ(content.rows.size(), 2u);
  EXPECT_EQ(content.rows[0].file, "a_walk_normal_001.bvh");
  EXPECT_EQ(content.rows[0].label, "walk");
  EXPECT_EQ(content.rows[0].line, 2);
  EXPECT_EQ(content.rows[1].file, "sub/b, with comma.bvh");
  EXPECT_EQ(content.rows[1].label, "run \"fast\"");
  EXPECT_EQ(content.rows[1].line, 4);
  const LabelManifest both = parse_label_manifest(text, "m.csv", "content_style");
  EXPECT_EQ(both.rows[1].label, "run_elderly");
}

TEST(LabelManifest, RefusesMalformedManifestsNamingFileAndLine) {
  struct Case {
    std::string text;
    int line;
    std::string words;
  };
  const Case cases[] = {
      {"", 0, "empty"},
      {"\n\n", 0, "empty"},
      {"name,movement\nx.bvh,walk\n", 1, "no 'file' column"},
      {"file,content\nx.bvh,walk\n", 1, "no 'movement' column"},
      {"file,movement,file\nx.bvh,walk,y\n", 1, "appears twice"},
      {"file,movement\n", 0, "lists no file"},
      {"file,movement\nx.bvh\n", 2, "1 fields"},
      {"file,movement\nx.bvh,\n", 2, "empty 'movement' cell"},
      {"file,movement\n,walk\n", 2, "empty 'file' cell"},
      {"file,movement\n\"x.bvh,walk\n", 2, "unterminated"},
      {std::string("file,movement\nx\0.bvh,walk\n", 25), 0, "not text"},
  };
  for (const Case& c : cases) {
    const Error e = error_of([&] { parse_label_manifest(c.text, "dir/labels.csv"); });
    EXPECT_EQ(e.kind(), ErrorKind::kCorruptInput) << c.words;
    EXPECT_EQ(e.path(), "dir/labels.csv") << c.words;
    EXPECT_EQ(e.line(), c.line) << c.words;
    EXPECT_NE(e.message().find(c.words), std::string::npos) << e.message();
  }
  EXPECT_EQ(error_of([] { load_label_manifest("/nonexistent/labels.csv"); }).path(),
            "/nonexistent/labels.csv");
}

TEST(LabelTakes, MatchesPathsRelativeToTheManifestAndBareNames) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir.path() / "takes");
  const std::string a = dir.file("takes/a_01.bvh"), b = dir.file("takes/b_01.bvh");
  const LabelManifest manifest = parse_label_manifest(
      "file,movement\ntakes/a_01.bvh,Walk\nb_01.bvh,Run\n", dir.file("labels.csv"));
  const LabelledTakes labelled = label_takes(manifest, {a, b});
  ASSERT_EQ(labelled.takes.size(), 2u);
  EXPECT_EQ(labelled.takes[0], (std::pair<std::string, std::string>{a, "Walk"}));
  EXPECT_EQ(labelled.takes[1], (std::pair<std::string, std::string>{b, "Run"}));
  EXPECT_TRUE(labelled.warnings.empty());
}

TEST(LabelTakes, MismatchesAreErrorsWithCountsOrWarnings) {
  std::vector<std::string> files;
  for (int i = 0; i < 6; ++i) files.push_back("/data/t" + std::to_string(i) + ".bvh");
  // t0..t1 listed, t1 twice; t2..t5 unlisted; gone1..gone4 listed, not found.
  const LabelManifest manifest = parse_label_manifest(
      "file,movement\nt0.bvh,A\nt1.bvh,A\nt1.bvh,B\ngone1.bvh,A\ngone2.bvh,A\ngone3.bvh,A\n"
      "gone4.bvh,A\n",
      "/m/labels.csv");
  const Error e = error_of([&] { label_takes(manifest, files); });
  EXPECT_EQ(e.kind(), ErrorKind::kCorruptInput);
  EXPECT_EQ(e.path(), "/m/labels.csv");
  const std::string& m = e.message();
  EXPECT_NE(m.find("4 files listed in the labels match no input: gone1.bvh, gone2.bvh, gone3.bvh "
                   "and 1 more"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("4 inputs are not listed in the labels: t2.bvh, t3.bvh, t4.bvh and 1 more"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("1 file is listed twice in the labels: t1.bvh (line 4)"), std::string::npos)
      << m;
  // The field that turns these into warnings, for a front end to name.
  EXPECT_EQ(e.field(), "ignore_unlabelled");

  const LabelledTakes lenient = label_takes(manifest, files, true);
  ASSERT_EQ(lenient.takes.size(), 2u);
  EXPECT_EQ(lenient.takes[1].second, "A");  // the first of duplicate rows wins
  ASSERT_EQ(lenient.warnings.size(), 3u);
  EXPECT_EQ(lenient.warnings[0].kind, "unmatched-label");
  EXPECT_EQ(lenient.warnings[0].names.size(), 4u);
  EXPECT_EQ(lenient.warnings[1].kind, "unlisted-input");
  EXPECT_EQ(lenient.warnings[1].names.size(), 4u);
  EXPECT_EQ(lenient.warnings[2].kind, "duplicate-label");
}

TEST(LabelTakes, AmbiguousBareNameAndNothingLabelled) {
  const LabelManifest manifest = parse_label_manifest("file,movement\nx.bvh,A\n", "l.csv");
  const Error ambiguous = error_of([&] { label_takes(manifest, {"/a/x.bvh", "/b/x.bvh"}); });
  EXPECT_EQ(ambiguous.line(), 2);
  EXPECT_NE(ambiguous.message().find("matches 2 inputs"), std::string::npos);
  const Error none = error_of([&] { label_takes(manifest, {"/a/y.bvh"}, true); });
  EXPECT_NE(none.message().find("no input is labelled"), std::string::npos);
}

}  // namespace
}  // namespace motionsim
