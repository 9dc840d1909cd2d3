// `dodeca report`: one self-contained HTML page (DIR/report.html) assembled from the registered
// report sections (command_registry.hpp), in ascending order. A section that throws is replaced by a
// visible error box; the page is still written, and the exit code is then 4.

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/atomic_file.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"

namespace dodeca::cli {
namespace {

namespace fs = std::filesystem;

struct ReportArgs {
  std::string out = "out";
  bool quick = false;
  std::vector<std::string> configs;
  bool json = false;
};


/// "Rotor overlap (fig. 17)" -> "rotor-overlap-fig-17"; unique by suffix if needed.
std::string slug(const std::string& title, std::vector<std::string>& used) {
  std::string s;
  for (unsigned char ch : title) {
    if (std::isalnum(ch)) s += static_cast<char>(std::tolower(ch));
    else if (!s.empty() && s.back() != '-') s += '-';
  }
  while (!s.empty() && s.back() == '-') s.pop_back();
  if (s.empty()) s = "section";
  std::string u = s;
  for (int k = 2; std::find(used.begin(), used.end(), u) != used.end(); ++k) u = s + "-" + std::to_string(k);
  used.push_back(u);
  return u;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

constexpr const char* kStyle = R"css(
:root { --ink:#1a202c; --muted:#4a5568; --line:#e2e8f0; --accent:#2b6cb0; --bg:#f7fafc; }
* { box-sizing: border-box; }
body { margin:0; font: 15px/1.55 -apple-system, "Segoe UI", "DejaVu Sans", Helvetica, Arial, sans-serif;
       color:var(--ink); background:var(--bg); }
header.top { background:#1a365d; color:#fff; padding:28px 0 22px; }
header.top h1 { margin:0 0 4px; font-size:26px; letter-spacing:.2px; }
header.top p { margin:0; color:#cbd5e0; font-size:13.5px; }
.wrap { max-width:1180px; margin:0 auto; padding:0 28px; }
nav.toc { background:#fff; border:1px solid var(--line); border-radius:8px; padding:14px 22px; margin:24px 0; }
nav.toc h2 { font-size:14px; text-transform:uppercase; letter-spacing:.08em; color:var(--muted); margin:0 0 6px; }
nav.toc ol { margin:0; padding-left:22px; columns:2; }
nav.toc a { color:var(--accent); text-decoration:none; }
nav.toc a:hover { text-decoration:underline; }
nav.toc .failed a { color:#c53030; }
section { background:#fff; border:1px solid var(--line); border-radius:8px; padding:8px 26px 22px; margin:0 0 24px; }
section > h2 { font-size:21px; border-bottom:2px solid var(--line); padding-bottom:6px; }
section .timing { float:right; color:var(--muted); font-size:12px; font-weight:normal; margin-top:6px; }
h3 { font-size:16px; margin:18px 0 6px; }
table { border-collapse:collapse; width:100%; font-size:13.5px; margin:10px 0 16px; }
th, td { padding:6px 9px; border-bottom:1px solid var(--line); text-align:left; vertical-align:top; }
th { background:#edf2f7; font-weight:600; white-space:nowrap; }
tr:nth-child(even) td { background:#fafcfe; }
td.num, th.num { text-align:right; font-variant-numeric:tabular-nums; white-space:nowrap; }
.yes { color:#276749; font-weight:600; } .no { color:#c53030; font-weight:600; }
a { color:var(--accent); }
figure { margin:0; }
.gallery { display:grid; grid-template-columns:repeat(auto-fill, minmax(520px, 1fr)); gap:18px; }
.card { border:1px solid var(--line); border-radius:8px; padding:10px; background:#fff; }
.card .pair { display:grid; grid-template-columns:1fr 1fr; gap:8px; }
.card img { width:100%; height:auto; display:block; border:1px solid #edf2f7; border-radius:4px; }
.card figcaption { font-size:13px; color:var(--muted); margin-top:6px; }
.error-box { border:2px solid #c53030; background:#fff5f5; color:#742a2a; border-radius:6px; padding:12px 16px; }
.error-box pre { white-space:pre-wrap; margin:6px 0 0; font-size:13px; }
.note { color:var(--muted); font-size:13px; }
footer { color:var(--muted); font-size:12px; padding:10px 0 30px; }
)css";

struct SectionOutcome {
  std::string title;
  std::string id;
  bool ok = true;
  std::string error;
  double seconds = 0.0;
  std::string html;
};

std::vector<std::string> split_commas(const std::vector<std::string>& items) {
  std::vector<std::string> out;
  for (const auto& item : items) {
    std::stringstream ss(item);
    std::string tok;
    while (std::getline(ss, tok, ',')) {
      if (!tok.empty()) out.push_back(tok);
    }
  }
  return out;
}

/// Runs every section in order; Ctrl-C ends the report after the section under way.
std::vector<SectionOutcome> run_sections(const std::vector<ReportEntry>& entries, const ReportContext& ctx) {
  std::vector<std::string> used_ids;
  std::vector<SectionOutcome> outcomes;
  const CancelToken& cancel = interrupt_token();
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  for (const ReportEntry& e : entries) {
    if (cancel.requested()) break;
    if (tty)
      std::cerr << "\rdodeca report: section " << outcomes.size() + 1 << " of " << entries.size() << ": " << e.title
                << "\x1b[K" << std::flush;
    SectionOutcome s;
    s.title = e.title;
    s.id = slug(e.title, used_ids);
    const auto t0 = std::chrono::steady_clock::now();
    std::ostringstream buf;
    try {
      e.write(ctx, buf);
      s.html = buf.str();
    } catch (const std::exception& ex) {
      s.ok = false;
      s.error = ex.what();
    } catch (...) {
      s.ok = false;
      s.error = "unknown exception";
    }
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!s.ok) std::cerr << "dodeca report: section '" << s.title << "' failed: " << s.error << "\n";
    outcomes.push_back(std::move(s));
  }
  if (tty) std::cerr << "\r\x1b[K" << std::flush;
  return outcomes;
}

/// The page: header, contents, the sections (a failed one as an error box), footer.
std::string page_html(const ReportContext& ctx, const std::vector<SectionOutcome>& outcomes, std::size_t sections) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       << "<title>dodeca report</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n";
  std::string names;
  for (const auto& n : ctx.configs) names += (names.empty() ? "" : ", ") + n;
  html << "<header class=\"top\"><div class=\"wrap\"><h1>dodeca report</h1><p>Modular Dodecacopter vehicles "
       << "&middot; " << ctx.configs.size() << " configuration" << (ctx.configs.size() == 1 ? "" : "s") << ": "
       << html_escape(names) << " &middot; generated " << utc_now() << (ctx.quick ? " &middot; quick mode" : "")
       << "</p></div></header>\n<div class=\"wrap\">\n";
  if (outcomes.size() < sections)
    html << "<div class=\"error-box\"><strong>Partial report:</strong> interrupted (Ctrl-C) after " << outcomes.size()
         << " of " << sections << " sections.</div>\n";
  html << "<nav class=\"toc\"><h2>Contents</h2><ol>\n";
  for (const auto& s : outcomes) {
    html << "<li" << (s.ok ? "" : " class=\"failed\"") << "><a href=\"#" << s.id << "\">" << html_escape(s.title)
         << "</a>" << (s.ok ? "" : " (failed)") << "</li>\n";
  }
  if (outcomes.empty()) html << "<li>(no sections registered)</li>\n";
  html << "</ol></nav>\n";
  for (const auto& s : outcomes) {
    html << "<section id=\"" << s.id << "\">\n<h2>" << html_escape(s.title) << "<span class=\"timing\">"
         << fmt(s.seconds, 2) << " s</span></h2>\n";
    if (s.ok) {
      html << s.html << "\n";
    } else {
      html << "<div class=\"error-box\"><strong>This section failed.</strong><pre>" << html_escape(s.error)
           << "</pre></div>\n";
    }
    html << "</section>\n";
  }
  html << "<footer>Generated by <code>dodeca report</code>. Pictures are in the same folder as this page.</footer>\n"
       << "</div>\n</body>\n</html>\n";
  return html.str();
}

/// The summary on stdout (a table, or --json) and the failures and interruption on stderr.
void print_outcomes(const std::vector<SectionOutcome>& outcomes, std::size_t sections, long failed,
                    const fs::path& file, bool json) {
  const bool interrupted = outcomes.size() < sections;
  if (json) {
    nlohmann::json secs = nlohmann::json::array();
    for (const auto& s : outcomes) {
      secs.push_back({{"title", s.title}, {"id", s.id}, {"ok", s.ok}, {"seconds", s.seconds}, {"error", s.error}});
    }
    nlohmann::json j = {{"file", file.string()}, {"sections", secs}, {"failed", failed}};
    if (interrupted) j["interrupted"] = true;
    print_json(j);
  } else {
    Table t({"section", "status", "seconds"});
    for (const auto& s : outcomes) t.add_row({s.title, s.ok ? "ok" : "FAILED", fmt(s.seconds, 2)});
    std::cout << t.str() << "wrote " << file.string() << " (" << outcomes.size() << " sections, " << failed
              << " failed)\n";
  }
  if (failed > 0) {
    std::cerr << "dodeca report: " << failed << " section(s) failed:";
    for (const auto& s : outcomes) {
      if (!s.ok) std::cerr << " '" << s.title << "'";
    }
    std::cerr << "\n";
  }
  if (interrupted)
    std::cerr << "dodeca report: interrupted; the output is partial (" << outcomes.size() << " of " << sections
              << " sections)\n";
}

void run(const ReportArgs& a, ExitCode* code) {
  ReportContext ctx;
  ctx.out_dir = fs::path(a.out);
  ctx.quick = a.quick;
  ctx.configs = split_commas(a.configs);
  if (ctx.configs.empty()) {
    for (const auto& b : builtin_list()) ctx.configs.push_back(b.name);
  }
  for (const auto& name : ctx.configs) (void)load_config(name);  // bad names are bad input (exit 2)
  std::error_code ec;
  fs::create_directories(ctx.out_dir, ec);
  if (ec || !fs::is_directory(ctx.out_dir)) {
    throw InputError("--out " + a.out + ": cannot create the output folder (" + ec.message() + ")");
  }
  std::vector<ReportEntry> entries = report_registry();
  std::stable_sort(entries.begin(), entries.end(), [](const auto& x, const auto& y) { return x.order < y.order; });
  const std::vector<SectionOutcome> outcomes = run_sections(entries, ctx);
  const fs::path file = ctx.out_dir / "report.html";
  if (!write_file_atomically(file, page_html(ctx, outcomes, entries.size())))
    throw InputError("--out " + a.out + ": cannot write " + file.string());
  const long failed = std::count_if(outcomes.begin(), outcomes.end(), [](const auto& s) { return !s.ok; });
  print_outcomes(outcomes, entries.size(), failed, file, a.json);
  *code = outcomes.size() < entries.size() ? ExitCode::kInterrupted
          : failed > 0                     ? ExitCode::kSolverFailure
                                           : ExitCode::kOk;
}

void setup(CLI::App& app, ExitCode* code) {
  auto a = std::make_shared<ReportArgs>();
  auto* cmd = app.add_subcommand(
      "report",
      "Write DIR/report.html (and its pictures) from every registered report section, in order: an overview "
      "of the configurations, then each capability's section. A failing section becomes an error box in the "
      "page; the page is still written and the exit code is 4.");
  cmd->add_option("--out", a->out, "output folder (created if missing)")->default_val("out");
  cmd->add_flag("--quick", a->quick, "smaller sweeps and shorter simulations (for tests; < 20 s per section)");
  cmd->add_option("--configs", a->configs,
                  "comma-separated configurations to cover (built-in names or files); default: all built-ins")
      ->delimiter(',');
  cmd->add_flag("--json", a->json, "print {\"file\", \"sections\": [{\"title\", \"ok\", \"seconds\", \"error\"}]}");
  cmd->callback([a, code] { run(*a, code); });
}

DODECA_REGISTER_COMMAND("report", setup);

}  // namespace
}  // namespace dodeca::cli
