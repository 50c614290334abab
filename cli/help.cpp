// `cvrsplat help [COMMAND]`, `--version` on every subcommand, and help text in
// words: CLI11 shows an option's validators as their internals (a map
// transformer prints `{engine->0,flat->2,lambert->1} OR {0,2,1}`); the
// formatter here shows the accepted words instead (`engine|flat|lambert`).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"

namespace cvrsplat::cli {
namespace {

// "value in {a->0,b->1} OR {0,1}" (a map transformer) or "{a,b}" (IsMember)
// -> "a|b"; anything else as it is.
std::string words_of(std::string v) {
  if (v.rfind("value in ", 0) == 0) v.erase(0, 9);
  if (v.size() < 2 || v.front() != '{') return v;
  const size_t close = v.find('}');
  if (close == std::string::npos) return v;
  std::string out;
  size_t pos = 1;
  while (pos < close) {
    const size_t comma = std::min(v.find(',', pos), close);
    std::string item = v.substr(pos, comma - pos);
    if (const size_t arrow = item.find("->"); arrow != std::string::npos) item.resize(arrow);
    out += (out.empty() ? "" : "|") + item;
    pos = comma + 1;
  }
  return out;
}

class WordsFormatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override {
    if (!opt->get_option_text().empty() || opt->get_type_size() == 0) return CLI::Formatter::make_option_opts(opt);
    // get_type_name() is "TYPE:validator:validator…"; a choice replaces the type.
    const std::string full = opt->get_type_name();
    std::string type = full.substr(0, full.find(':')), extra;
    for (size_t pos = full.find(':'); pos != std::string::npos;) {
      const size_t next = full.find(':', pos + 1);
      const std::string v = full.substr(pos + 1, next == std::string::npos ? std::string::npos : next - pos - 1);
      const std::string w = words_of(v);
      if (w != v) type = w;  // a list of choices
      // A range reads "INT in [0 - 7]": the type is said once.
      else if (!v.empty()) extra += " " + (v.rfind(type + " ", 0) == 0 ? v.substr(type.size() + 1) : v);
      pos = next;
    }
    std::string out = " " + type + extra;
    if (!opt->get_default_str().empty()) out += " (default " + opt->get_default_str() + ")";
    if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) out += " ...";
    if (opt->get_required()) out += " REQUIRED";
    return out;
  }
};

}  // namespace

std::shared_ptr<CLI::Formatter> words_formatter() { return std::make_shared<WordsFormatter>(); }

Command add_help(CLI::App& root) {
  auto topic = std::make_shared<std::string>();
  CLI::App* app = root.add_subcommand("help", "This list, or one command's options: cvrsplat help COMMAND");
  app->add_option("COMMAND", *topic, "a command");
  CLI::App* r = &root;
  return Command{app, [r, topic] {
                   // The formatter directly: App::help() of an app whose subcommand ran
                   // ("help") would describe that subcommand.
                   const auto page = [&](const CLI::App* app, const std::string& usage) {
                     std::fputs(app->get_formatter()->make_help(app, usage, CLI::AppFormatMode::Normal).c_str(), stdout);
                     return 0;
                   };
                   if (topic->empty()) return page(r, r->get_name());
                   for (const CLI::App* sub : r->get_subcommands({}))
                     if (sub->get_name() == *topic) return page(sub, r->get_name() + " " + sub->get_name());
                   std::fprintf(stderr, "help: no command %s; cvrsplat help lists them\n", topic->c_str());
                   return 2;
                 }};
}

}  // namespace cvrsplat::cli
