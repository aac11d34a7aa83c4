#include "case_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace casmf::cli {

const char* status_name(RowStatus s) {
  switch (s) {
    case RowStatus::pass:
      return "pass";
    case RowStatus::fail:
      return "FAIL";
    case RowStatus::info:
      return "info";
  }
  return "?";
}

RowStatus classify(const CaseRow& r) {
  const bool check = std::isfinite(r.tolerance) && r.tolerance > 0.0;
  if (!check) return r.pass ? RowStatus::info : RowStatus::fail;
  if (!std::isfinite(r.error)) return RowStatus::fail;
  return r.pass ? RowStatus::pass : RowStatus::fail;
}

Counts count(const std::vector<ReportRow>& rows) {
  Counts c;
  for (const ReportRow& r : rows) {
    if (r.status == RowStatus::pass) ++c.pass;
    if (r.status == RowStatus::fail) ++c.fail;
    if (r.status == RowStatus::info) ++c.info;
  }
  return c;
}

std::string fmt_number(double x, bool absent_if_nan) {
  if (std::isnan(x)) return absent_if_nan ? "" : "nan";
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + "\"";
}

namespace {
// full precision for the CSV: a reader may recompute from it
std::string csv_number(double x, bool absent_if_nan) {
  if (std::isnan(x)) return absent_if_nan ? "" : "nan";
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", x);
  return b;
}
bool is_check(const CaseRow& r) {
  return std::isfinite(r.tolerance) && r.tolerance > 0.0;
}
}  // namespace

std::string report_csv(const Report& r) {
  std::ostringstream o;
  o << "section,case,status,error,tolerance,seconds,note\r\n";
  for (const ReportRow& x : r.rows) {
    const CaseRow& c = x.row;
    o << csv_field(x.section) << "," << csv_field(c.name) << "," << status_name(x.status) << ","
      << csv_number(c.error, false) << ","
      << (is_check(c) ? csv_number(c.tolerance, false) : std::string()) << ","
      << csv_number(c.seconds, true) << "," << csv_field(c.note) << "\r\n";
  }
  return o.str();
}

}  // namespace casmf::cli
