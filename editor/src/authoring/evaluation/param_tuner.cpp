#include "labanseg/authoring/evaluation/param_tuner.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace labanseg {

namespace {

double snap(double v) {
  return std::round(v * 1e6) / 1e6;
}

}  // namespace

TuneResult tune_params(const SegmentationMethod& method, const MethodParams& start,
                       const std::function<double(const MethodParams&)>& objective,
                       const TuneOptions& options) {
  std::vector<ParamSpec> tuned;
  for (const ParamSpec& p : method.params()) {
    const bool fixed = std::find(options.fixed.begin(), options.fixed.end(), p.name) != options.fixed.end();
    const bool freed = std::find(options.freed.begin(), options.freed.end(), p.name) != options.freed.end();
    if ((p.tuned || freed) && !fixed && p.step > 0.0 && p.max_value > p.min_value) tuned.push_back(p);
  }
  std::map<std::vector<double>, double> cache;  // tuned values -> objective
  TuneResult result;
  result.params = start;
  auto tuned_key = [&](const MethodParams& params) {
    std::vector<double> key;
    for (const ParamSpec& p : tuned) key.push_back(params.at(p.name));
    return key;
  };
  auto evaluate = [&](const MethodParams& params, bool* fresh) {
    const std::vector<double> key = tuned_key(params);
    const auto it = cache.find(key);
    *fresh = it == cache.end();
    if (!*fresh) return it->second;
    const double s = objective(params);
    cache.emplace(key, s);
    return s;
  };
  bool fresh = false;
  result.score = evaluate(result.params, &fresh);
  result.start_score = result.score;

  bool budget_left = true;
  auto has_budget = [&] { return static_cast<int>(cache.size()) < options.max_evaluations; };

  // +-step coordinate descent with halving steps, from result.params.
  auto descend = [&] {
    std::vector<double> step;
    for (const ParamSpec& p : tuned) step.push_back(p.step);
    while (budget_left && !tuned.empty()) {
      bool improved = false;
      for (std::size_t k = 0; k < tuned.size() && budget_left; ++k) {
        const ParamSpec& p = tuned[k];
        const double current = result.params.at(p.name);
        MethodParams best_params;
        double best = result.score;
        for (double sign : {+1.0, -1.0}) {
          const double v = snap(std::clamp(current + sign * step[k], p.min_value, p.max_value));
          if (v == current) continue;
          if (!has_budget()) {
            budget_left = false;
            break;
          }
          MethodParams trial = result.params;
          trial[p.name] = v;
          const double s = evaluate(trial, &fresh);
          if (s > best) best = s, best_params = trial;
        }
        if (!best_params.empty()) {
          result.params = best_params;
          result.score = best;
          improved = true;
        }
      }
      if (improved) continue;
      bool all_small = true;
      for (std::size_t k = 0; k < tuned.size(); ++k) {
        step[k] *= 0.5;
        all_small = all_small && step[k] < tuned[k].step * options.min_step_fraction;
      }
      if (all_small) break;
    }
  };

  // One sweep of each parameter's whole grid in turn; true when it moved a parameter.
  auto sweep = [&] {
    bool moved = false;
    for (std::size_t k = 0; k < tuned.size() && budget_left; ++k) {
      const ParamSpec& p = tuned[k];
      const double stride = std::max(p.step, (p.max_value - p.min_value) / (kMaxLinePoints - 1));
      const double current = result.params.at(p.name);
      MethodParams best_params;
      double best = result.score;
      for (int i = 0; i < kMaxLinePoints && budget_left; ++i) {
        const double v = snap(std::min(p.min_value + i * stride, p.max_value));
        if (v != current) {
          MethodParams trial = result.params;
          trial[p.name] = v;
          if (!has_budget() && cache.count(tuned_key(trial)) == 0) {
            budget_left = false;
            break;
          }
          const double s = evaluate(trial, &fresh);
          if (s > best) best = s, best_params = trial;
        }
        if (v >= p.max_value) break;
      }
      if (!best_params.empty()) {
        result.params = best_params;
        result.score = best;
        moved = true;
      }
    }
    return moved;
  };

  descend();
  while (options.line_search && budget_left && sweep()) descend();
  result.evaluations = static_cast<int>(cache.size());
  return result;
}

TuneResult tune_method(const SegmentationMethod& method, const MethodParams& start,
                       const std::vector<EvalTake>& takes, const TuneOptions& options,
                       const MethodContext& context) {
  return tune_params(
      method, start,
      [&](const MethodParams& params) {
        return score_method(method, params, takes, options.tolerance_s, context).similarity();
      },
      options);
}

}  // namespace labanseg
