// The batch's own outputs: summary.csv and the static index.html.
#include "prehend/batch/batch.h"

#include "prehend/error.h"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace prehend::batch {
namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string fixed(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path, "cannot write the file");
  out << text;
  out.flush();
  if (!out) throw InputError(path, "cannot write the file (disk full?)");
}

bool has_result(const ModelOutcome& o) { return o.status != Status::Failed; }

}  // namespace

void write_summary_csv(const std::string& path, const BatchSummary& summary) {
  std::ostringstream out;
  out << "id,status,fit,grasps,best_probability,seconds,rank,worker,json,png,path,error\n";
  for (const ModelOutcome& o : summary.outcomes) {
    out << csv_field(o.id) << ',' << status_name(o.status) << ',' << csv_field(o.fit) << ','
        << o.grasps << ',' << (has_result(o) ? fixed(o.best_probability, 6) : "") << ','
        << fixed(o.seconds, 3) << ',' << o.rank << ',' << o.worker << ','
        << (has_result(o) ? csv_field(o.id + ".json") : "") << ','
        << (has_result(o) ? csv_field(o.id + ".png") : "") << ',' << csv_field(o.path) << ','
        << csv_field(o.error) << '\n';
  }
  write_file(path, out.str());
}

void write_index_html(const std::string& path, const BatchSummary& summary) {
  std::ostringstream out;
  out << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
         "<title>Prehend batch: two-hand grasps</title>\n<style>\n"
         "body{font-family:system-ui,sans-serif;margin:1.5em;color:#222}\n"
         ".grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(320px,1fr));gap:1em}\n"
         ".card{border:1px solid #ccc;border-radius:6px;padding:.6em;background:#fafafa}\n"
         ".card img{width:100%;height:auto;display:block}\n"
         ".failed{border-color:#c33;background:#fff4f4}\n.error{color:#a00;font-family:monospace}\n"
         "</style></head><body>\n<h1>Prehend batch: two-hand grasps</h1>\n<p>"
      << summary.outcomes.size() << " models: " << summary.done << " done, " << summary.skipped
      << " up to date (skipped), " << summary.failed << " failed; " << summary.ranks
      << " rank(s) x " << summary.workers << " worker(s), " << fixed(summary.seconds, 1)
      << " s. <a href=\"summary.csv\">summary.csv</a></p>\n<div class=\"grid\">\n";
  for (const ModelOutcome& o : summary.outcomes) {
    const std::string id = html_escape(o.id);
    out << "<div class=\"card" << (has_result(o) ? "" : " failed") << "\" id=\"" << id << "\">\n"
        << "<h3>" << id << "</h3>\n";
    if (has_result(o)) {
      out << "<a href=\"" << id << ".json\"><img src=\"" << id << ".png\" alt=\"grasps on " << id
          << "\" loading=\"lazy\"></a>\n<p>" << o.grasps << " grasps, best P = "
          << fixed(o.best_probability, 3) << ", fit: " << html_escape(o.fit) << " ("
          << status_name(o.status) << ")</p>\n";
    } else {
      out << "<p class=\"error\">" << html_escape(o.error) << "</p>\n";
    }
    out << "<p><small>" << html_escape(o.path) << "</small></p>\n</div>\n";
  }
  out << "</div>\n</body></html>\n";
  write_file(path, out.str());
}

}  // namespace prehend::batch
