// report.md and report.html of `casmf reproduce` / `casmf verify`: the same content, one table
// per section with its figures under it (docs/reproduce-report.md).
#include <cmath>
#include <cstdio>
#include <sstream>

#include "case_report.hpp"

namespace casmf::cli {
namespace {

std::string seconds_text(double s) {
  if (std::isnan(s)) return "";
  char b[32];
  std::snprintf(b, sizeof b, s < 10 ? "%.3g" : "%.1f", s);
  return b;
}

std::string summary_line(const Report& r) {
  const Counts c = count(r.rows);
  std::ostringstream o;
  o << r.rows.size() << " rows: " << c.pass << " checks pass, " << c.fail << " FAIL, " << c.info
    << " info; " << seconds_text(r.total_seconds) << " s in all ("
    << (c.fail ? "SOME FAIL" : "every check passes") << ")";
  return o.str();
}

const char* kLegend =
    "pass: the error is within its tolerance. FAIL: it is not, the error is not a number, or the "
    "run failed. info: a number reported without a check (no tolerance). Time: the row's own "
    "wall time in seconds; empty where the row is computed from the run of the row above it "
    "(whose time covers both).";

double section_seconds(const Report& r, const std::string& s) {
  for (const SectionTime& t : r.sections)
    if (t.section == s) return t.seconds;
  return NAN;
}

std::string md_cell(std::string s) {
  for (std::size_t p = s.find('|'); p != std::string::npos; p = s.find('|', p + 2))
    s.replace(p, 1, "\\|");
  return s;
}

// a caption as Markdown text: * and _ (p*, file names) are not emphasis
std::string md_text(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '*' || c == '_') o += '\\';
    o += c;
  }
  return o;
}

std::string html(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&')
      o += "&amp;";
    else if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

std::string tol_text(const ReportRow& x) {
  return x.status == RowStatus::info && !(x.row.tolerance > 0.0) ? "" : fmt_number(x.row.tolerance);
}
}  // namespace

std::string report_markdown(const Report& r, const std::string& dir) {
  std::ostringstream o;
  o << "# casmf " << r.command << (r.quick ? " --quick" : "") << "\n\n"
    << summary_line(r) << ".\n\n"
    << kLegend << "\n";
  for (const SectionTime& st : r.sections) {
    o << "\n## " << section_title(st.section) << "\n\n`" << st.section << "`, "
      << seconds_text(section_seconds(r, st.section)) << " s.\n\n"
      << "| case | status | error | tolerance | time (s) | note |\n|---|---|---|---|---|---|\n";
    for (const ReportRow& x : r.rows) {
      if (x.section != st.section) continue;
      const std::string s = status_name(x.status);
      o << "| " << md_cell(x.row.name) << " | " << (x.status == RowStatus::fail ? "**FAIL**" : s)
        << " | " << fmt_number(x.row.error) << " | " << tol_text(x) << " | "
        << seconds_text(x.row.seconds) << " | " << md_cell(x.row.note) << " |\n";
    }
    const std::vector<Figure> figs = section_figures(dir, st.section, r.rows);
    for (const Figure& f : figs)
      o << "\n![" << md_cell(f.path) << "](" << f.path << ")\n\n**Figure.** " << md_text(f.caption)
        << "\n";
    if (figs.empty()) o << "\nNo figures in this section.\n";
  }
  return o.str();
}

std::string report_html(const Report& r, const std::string& dir) {
  std::ostringstream o;
  const std::string title = "casmf " + r.command + (r.quick ? " --quick" : "");
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
    << html(title) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;max-width:75em;margin:1em auto;padding:0 1em;}\n"
    << "table{border-collapse:collapse;font-size:90%;}td,th{border:1px solid #bbb;"
    << "padding:2px 6px;text-align:left;}td.n{text-align:right;font-family:monospace;}\n"
    << ".pass{color:#060;}.FAIL{color:#fff;background:#b00;font-weight:bold;}.info{color:#555;}\n"
    << "figure{margin:1em 0;}img{max-width:100%;border:1px solid #ddd;}"
    << "figcaption{font-size:90%;color:#333;}\n</style>\n</head>\n<body>\n<h1>" << html(title)
    << "</h1>\n<p><b>" << html(summary_line(r)) << ".</b></p>\n<p>" << html(kLegend) << "</p>\n";
  for (const SectionTime& st : r.sections) {
    o << "<h2>" << html(section_title(st.section)) << "</h2>\n<p><code>" << html(st.section)
      << "</code>, " << seconds_text(section_seconds(r, st.section)) << " s.</p>\n"
      << "<table>\n<tr><th>case</th><th>status</th><th>error</th><th>tolerance</th>"
      << "<th>time (s)</th><th>note</th></tr>\n";
    for (const ReportRow& x : r.rows) {
      if (x.section != st.section) continue;
      const std::string s = status_name(x.status);
      o << "<tr><td>" << html(x.row.name) << "</td><td class=\"" << s << "\">" << s
        << "</td><td class=\"n\">" << fmt_number(x.row.error) << "</td><td class=\"n\">"
        << tol_text(x) << "</td><td class=\"n\">" << seconds_text(x.row.seconds) << "</td><td>"
        << html(x.row.note) << "</td></tr>\n";
    }
    o << "</table>\n";
    const std::vector<Figure> figs = section_figures(dir, st.section, r.rows);
    for (const Figure& f : figs)
      o << "<figure><img src=\"" << html(f.path) << "\" alt=\"" << html(f.path) << "\"><figcaption>"
        << html(f.caption) << "</figcaption></figure>\n";
    if (figs.empty()) o << "<p>No figures in this section.</p>\n";
  }
  o << "</body>\n</html>\n";
  return o.str();
}

}  // namespace casmf::cli
