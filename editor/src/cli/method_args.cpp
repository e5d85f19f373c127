#include "method_args.h"

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/segmentation/params_file.h"
#include "labanseg/authoring/segmentation/take_segmentation.h"

namespace labanseg::cli {

MethodChoice method_choice(const Args& args) {
  // Parameters: the file's (if any), then the command line's.
  MethodParams overrides;
  MethodChoice choice;
  choice.name = args.value("--method", "lma");
  if (args.has("--params")) {
    const ParamsFile params = read_params_file(args.value("--params"));
    if (!args.has("--method")) choice.name = params.method;
    if (params.method != choice.name) {
      throw InputError::in_file(args.value("--params"), "holds parameters of method " + params.method +
                                                            ", not " + choice.name);
    }
    overrides = params.params;
  }
  const auto method = make_method(choice.name);
  if (!method) throw UsageError{"unknown method '" + choice.name + "'"};
  choice.search = args.value("--search", "pruned");
  if (choice.search != "pruned" && choice.search != "dense") throw UsageError{"--search is pruned or dense"};
  if (method_needs_effort_model(choice.name)) overrides["dense"] = choice.search == "dense" ? 1.0 : 0.0;
  else if (args.has("--search")) throw UsageError{"--search applies to the lma methods only"};
  const std::string arm = args.value("--arm", "both");
  if (arm != "both" && arm != "left" && arm != "right") throw UsageError{"--arm is left, right or both"};
  if (arm != "both") overrides["arm"] = arm == "right" ? 1.0 : 2.0;
  choice.params = resolve_params(*method, overrides);
  return choice;
}

}  // namespace labanseg::cli
