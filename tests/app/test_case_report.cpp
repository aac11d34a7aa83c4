// The table and report of `casmf reproduce` / `casmf verify` (app/case_report.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "case_report.hpp"

namespace casmf::cli {
namespace {

CaseRow row(const std::string& name, double err, double tol, bool pass, double secs = 1.0) {
  CaseRow r;
  r.name = name;
  r.error = err;
  r.tolerance = tol;
  r.pass = pass;
  r.seconds = secs;
  return r;
}

// An RFC 4180 reader, independent of the writer: fields, quoted fields with doubled quotes,
// CRLF or LF line ends.
std::vector<std::vector<std::string>> parse_csv(const std::string& s) {
  std::vector<std::vector<std::string>> out(1, std::vector<std::string>(1));
  bool quoted = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quoted) {
      if (c == '"' && i + 1 < s.size() && s[i + 1] == '"')
        out.back().back() += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        out.back().back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.back().emplace_back();
    } else if (c == '\r' && i + 1 < s.size() && s[i + 1] == '\n') {
    } else if (c == '\n') {
      out.emplace_back(1);
    } else {
      out.back().back() += c;
    }
  }
  if (out.back().size() == 1 && out.back()[0].empty()) out.pop_back();
  return out;
}

TEST(CaseReport, ClassifyChecksInformationAndFailures) {
  EXPECT_EQ(classify(row("a", 1e-3, 1e-2, true)), RowStatus::pass);
  EXPECT_EQ(classify(row("a", 2e-2, 1e-2, false)), RowStatus::fail);
  // a NaN error never passes a check, whatever the case said
  EXPECT_EQ(classify(row("a", NAN, 1e-2, true)), RowStatus::fail);
  EXPECT_EQ(classify(row("a", INFINITY, 1e-2, true)), RowStatus::fail);
  // no tolerance: information, unless the case marked the run failed
  EXPECT_EQ(classify(row("a", 0.64, 0.0, true)), RowStatus::info);
  EXPECT_EQ(classify(row("a", 0.64, NAN, true)), RowStatus::info);
  EXPECT_EQ(classify(row("a", NAN, 0.0, false)), RowStatus::fail);
  // an inverted check (the unstabilised case must exceed its tolerance) keeps the case's verdict
  EXPECT_EQ(classify(row("a", 0.3, 0.15, true)), RowStatus::pass);
}

TEST(CaseReport, CsvQuotesCommasQuotesAndLineBreaks) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a, b"), "\"a, b\"");
  EXPECT_EQ(csv_field("say \"x\""), "\"say \"\"x\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
}

TEST(CaseReport, CsvReadsBackWithTheSameColumns) {
  Report r;
  r.command = "reproduce";
  r.rows.push_back({"calibration", row("fitted / Table 2 - 1, max over parameters", 0.64, 0, true),
                    RowStatus::info});
  r.rows.push_back(
      {"calibration", row("test \"x\", predicted", NAN, 0, true, NAN), RowStatus::info});
  r.rows.back().row.note = "model failed: line one\nline two, with a comma";
  r.rows.push_back({"sph", row("sph: a", 1.5e-3, 5e-3, true, 2.25), RowStatus::pass});
  const auto t = parse_csv(report_csv(r));
  ASSERT_EQ(t.size(), 4u);
  for (const auto& line : t) EXPECT_EQ(line.size(), 7u);
  EXPECT_EQ(t[0][0], "section");
  EXPECT_EQ(t[1][1], "fitted / Table 2 - 1, max over parameters");
  EXPECT_EQ(t[1][2], "info");
  EXPECT_EQ(t[1][4], "");  // no tolerance on an information row
  EXPECT_EQ(t[2][1], "test \"x\", predicted");
  EXPECT_EQ(t[2][3], "nan");
  EXPECT_EQ(t[2][5], "");  // shares the run of the row above
  EXPECT_EQ(t[2][6], "model failed: line one\nline two, with a comma");
  EXPECT_EQ(t[3][2], "pass");
  EXPECT_DOUBLE_EQ(std::stod(t[3][3]), 1.5e-3);
  EXPECT_DOUBLE_EQ(std::stod(t[3][5]), 2.25);
}

TEST(CaseReport, PagesCarryCountsTablesAndCaptionedFigures) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "casmf_test_case_report";
  fs::remove_all(dir);
  fs::create_directories(dir / "sph_heat" / "conduction_lambda1");
  std::ofstream(dir / "sph_heat" / "conduction_lambda1" / "profiles.png") << "png";
  std::ofstream(dir / "sph_heat" / "conduction_lambda1" / "unknown.png") << "png";
  Report r;
  r.command = "reproduce";
  r.sections = {{"sph_heat", 3.0}};
  r.rows.push_back(
      {"sph_heat", row("sph: conduction_lambda1", 1.2e-3, 5e-3, true), RowStatus::pass});
  r.rows.push_back(
      {"sph_heat", row("sph: conduction_lambda10", 9e-3, 5e-3, false), RowStatus::fail});
  const auto figs = section_figures(dir.string(), "sph_heat", r.rows);
  ASSERT_EQ(figs.size(), 1u);  // the report shows the figures it can caption
  EXPECT_EQ(figs[0].path, "sph_heat/conduction_lambda1/profiles.png");
  EXPECT_NE(figs[0].caption.find("against the reference"), std::string::npos);
  EXPECT_NE(figs[0].caption.find("0.0012 (tolerance 0.005, pass)"), std::string::npos);
  EXPECT_EQ(figs[0].caption.find("0.009"), std::string::npos);  // another run's row
  const std::string md = report_markdown(r, dir.string());
  EXPECT_NE(md.find("2 rows: 1 checks pass, 1 FAIL, 0 info"), std::string::npos);
  EXPECT_NE(md.find("![sph_heat/conduction_lambda1/profiles.png]"), std::string::npos);
  EXPECT_NE(md.find("**FAIL**"), std::string::npos);
  const std::string html = report_html(r, dir.string());
  EXPECT_NE(html.find("<img src=\"sph_heat/conduction_lambda1/profiles.png\""), std::string::npos);
  EXPECT_NE(html.find("class=\"FAIL\""), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace casmf::cli
