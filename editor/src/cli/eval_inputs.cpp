#include "eval_inputs.h"

#include <algorithm>
#include <sstream>

#include "effort_model_path.h"
#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg::cli {

ListArgs::ListArgs(int argc, char** argv, int first, const std::vector<std::string>& list_options) {
  rest_.emplace_back("labanseg");
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (std::find(list_options.begin(), list_options.end(), a) == list_options.end()) {
      rest_.push_back(a);
      continue;
    }
    std::vector<std::string>& values = lists_[a];
    const std::size_t before = values.size();
    while (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0)
      values.emplace_back(argv[++i]);
    if (values.size() == before) throw UsageError{"option " + a + " needs at least one file"};
  }
  for (std::string& s : rest_) pointers_.push_back(s.data());
}

std::vector<std::string> ListArgs::list(const std::string& option) const {
  const auto it = lists_.find(option);
  return it == lists_.end() ? std::vector<std::string>{} : it->second;
}

std::vector<EvalTake> load_eval_takes(const std::vector<std::string>& takes,
                                      const std::vector<std::string>& truth,
                                      const std::vector<std::string>& behaviours,
                                      const std::string& roles_path) {
  if (takes.empty()) throw UsageError{"expected at least one TAKE file"};
  if (truth.size() != takes.size()) {
    throw UsageError{"expected one --truth CSV per TAKE (" + std::to_string(takes.size()) +
                     " take(s), " + std::to_string(truth.size()) + " truth file(s))"};
  }
  if (!behaviours.empty() && behaviours.size() != takes.size()) {
    throw UsageError{"expected one --behaviours CSV (or -) per TAKE (" +
                     std::to_string(takes.size()) + " take(s), " +
                     std::to_string(behaviours.size()) + " behaviour file(s))"};
  }
  std::vector<EvalTake> out;
  for (std::size_t i = 0; i < takes.size(); ++i) {
    out.push_back(
        load_eval_take(takes[i], truth[i], behaviours.empty() ? "" : behaviours[i], roles_path));
  }
  return out;
}

std::vector<LoadedSource> suite_sources(const Args& args, bool tuned_only) {
  if (!args.has("--suite")) {
    if (args.has("--source") || args.has("--hold-out")) throw UsageError{"--source and --hold-out need --suite FILE"};
    return {};
  }
  if (args.has("--source") && args.has("--hold-out")) throw UsageError{"give --source or --hold-out, not both"};
  const Suite suite = read_suite(args.value("--suite"));
  std::vector<LoadedSource> out;
  if (args.has("--source")) {
    out.push_back(load_source(suite.source(args.value("--source"))));
    return out;
  }
  const std::string held_out = args.value("--hold-out");
  if (!held_out.empty()) suite.source(held_out);  // an unknown name is an error, not a no-op
  for (const SuiteSource& s : suite.sources) {
    if (s.name == held_out || (tuned_only && !s.tuned)) continue;
    out.push_back(load_source(s));
  }
  if (out.empty()) throw UsageError{"the suite leaves no source to work on"};
  return out;
}

std::vector<std::string> parse_method_list(const std::string& text) {
  const std::vector<std::string> known = method_names();
  if (text == "all") return known;
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string name;
  while (std::getline(in, name, ',')) {
    if (name.empty()) continue;
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw UsageError{"unknown method '" + name + "' (known: " + list + ", or all)"};
    }
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
  }
  if (out.empty()) throw UsageError{"--method names no method"};
  return out;
}

double tolerance_option(const Args& args) {
  const double t = args.number("--tolerance", 0.5);
  if (!(t > 0.0 && t <= 10.0)) throw UsageError{"--tolerance must be in (0, 10] seconds"};
  return t;
}

MethodContext method_context(const Args& args, const std::vector<std::string>& methods,
                             EffortModel& storage) {
  MethodContext context;
  const long long threads = args.integer("--threads", 1);
  if (threads < 1 || threads > 256) throw UsageError{"--threads is 1..256"};
  context.threads = static_cast<int>(threads);
  bool needs_model = args.has("--model");
  for (const std::string& m : methods) needs_model = needs_model || method_needs_effort_model(m);
  if (needs_model) {
    storage = read_effort_model_file(effort_model_path(args.value("--model")));
    context.effort_model = &storage;
  }
  return context;
}

}  // namespace labanseg::cli
