// `vkloco-prof compare BASE.json NEW.json [--threshold 10%]`: exit status 1 on a
// regression, so that a CI job fails on one.
#include <cstdio>
#include <cstdlib>

#include "prof_commands.hpp"
#include "vkloco/error.hpp"
#include "vkloco/files/files.hpp"
#include "vkloco/prof/compare.hpp"

namespace vkloco::prof {
namespace {

struct CompareOptions {
  std::string base, next;
  std::string threshold = "10%";
};

// "10%" or "0.1" as the fraction 0.1.
double parse_threshold(const std::string& text) {
  const bool percent = !text.empty() && text.back() == '%';
  const std::string number = percent ? text.substr(0, text.size() - 1) : text;
  char* end = nullptr;
  const double value = std::strtod(number.c_str(), &end);
  if (number.empty() || end != number.c_str() + number.size()) {
    throw Error("--threshold must be a percentage (10%) or a fraction (0.1), got '" + text + "'");
  }
  return percent ? value / 100.0 : value;
}

Report read_report(const std::string& path) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(files::read_file_bytes(path, "profile report"));
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(path + ": not JSON (" + e.what() + ")");
  }
  return report_from_json(json, path);
}

int run_compare(const CompareOptions& o) {
  const double threshold = parse_threshold(o.threshold);
  const Report base = read_report(o.base);
  const Report next = read_report(o.next);
  const Comparison comparison = compare(base, next, threshold);
  std::fputs(to_table(comparison, threshold).c_str(), stdout);
  if (!comparison.regressed()) return 0;
  std::fprintf(stderr, "vkloco-prof: %s is slower than %s beyond the threshold and the spread\n", o.next.c_str(),
               o.base.c_str());
  return 1;
}

}  // namespace

void add_compare_command(CLI::App& app, cli::Run& run) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* sub = app.add_subcommand("compare", "compare two `run --json` reports region by region; exit 1 on a "
                                                "regression beyond the threshold and the region's spread");
  sub->add_option("base", o->base, "the baseline report")->required();
  sub->add_option("new", o->next, "the report to judge")->required();
  sub->add_option("--threshold", o->threshold, "slower by more than this (and its spread) is a regression")
      ->capture_default_str();
  sub->callback([&run, o] { run = [o] { return run_compare(*o); }; });
}

}  // namespace vkloco::prof
