// The table of `casmf reproduce` / `casmf verify` and its report: every row's status (a check
// that passed or failed, or information), the CSV (RFC 4180), and the report in Markdown and
// HTML with each section's figures (docs/reproduce-report.md).
#pragma once
#include <string>
#include <vector>

#include "cli.hpp"

namespace casmf::cli {

enum class RowStatus { pass, fail, info };
const char* status_name(RowStatus s);  // "pass", "FAIL", "info"

// A row checks something when its tolerance is a positive number; then it passes only when the
// case says so and its error is a finite number. A row without a tolerance is information,
// unless the case marked it failed (a run that should have finished and did not).
RowStatus classify(const CaseRow& r);

struct ReportRow {
  std::string section;  // the case that produced the row (its output folder under the report)
  CaseRow row;          // row.seconds: its own time, or NaN when it shares the run above
  RowStatus status = RowStatus::info;
};

struct SectionTime {
  std::string section;
  double seconds = 0.0;  // wall time of the whole case
};

struct Figure {
  std::string path;     // relative to the report's folder
  std::string caption;  // what it compares, and the errors of its rows
};

struct Report {
  std::string command;  // reproduce or verify
  bool quick = false;
  std::vector<ReportRow> rows;
  std::vector<SectionTime> sections;
  double total_seconds = 0.0;
};

// One CSV field, quoted when it holds a comma, a double quote, CR or LF (quotes doubled).
std::string csv_field(const std::string& s);
// section,case,status,error,tolerance,seconds,note; empty tolerance on information rows,
// empty seconds on a row that shares the run above; "nan" for a NaN error.
std::string report_csv(const Report& r);
// A heading for a section (the case's name when it has none).
std::string section_title(const std::string& section);
// The figures under DIR/<section>/ (PNG, sorted by path), each with its caption.
std::vector<Figure> section_figures(const std::string& dir, const std::string& section,
                                    const std::vector<ReportRow>& rows);
// The report: a summary line, then per section the table and the figures below it.
std::string report_markdown(const Report& r, const std::string& dir);
std::string report_html(const Report& r, const std::string& dir);
// Counts of pass, FAIL and info rows.
struct Counts {
  int pass = 0, fail = 0, info = 0;
};
Counts count(const std::vector<ReportRow>& rows);
// A number for the tables: %.3g, "nan", or "" for an absent value (NaN with absent = true).
std::string fmt_number(double x, bool absent_if_nan = false);

}  // namespace casmf::cli
