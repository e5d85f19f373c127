// labanseg-editor: the animator's tool (DESIGN.md editor). Usage: see kUsage.
#include <algorithm>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "editor_app.h"

namespace {

const char* kUsage =
    "usage: labanseg-editor [TAKE | PROJECT.lsproj] [--project FILE.lsproj] [--model FILE.lsm]\n"
    "                       [--method NAME] [--roles FILE.json] [--autosave-seconds S] [--size WxH]\n"
    "                       [--screenshot FILE.png [--frames N] [--panel-screenshots PREFIX]]\n"
    "                       [--bench [--bench-frames N]]\n"
    "  TAKE: .bvh, .amc (with its .asf beside it), .c3d, .gltf, .glb, .fbx; drop files on the window too.\n"
    "  --roles maps joint roles for the takes it opens ({\"left_wrist\": \"Hand_L\", ...}); a project\n"
    "  saved from such a take keeps the file.\n"
    "  --screenshot writes the window after loading (headless: run under xvfb-run) and exits.\n"
    "  --bench prints frames per second while playing and the parameter-change-to-proposals time.\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// User + system CPU seconds of every thread of this process.
double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Frames per second while playing with the first proposal selected (trails on), then the
// time from a parameter change to the new proposals on screen, median of several changes.
int bench(labanseg::EditorApp& app, int frames) {
  using namespace labanseg;
  if (!app.doc().has_take()) {
    std::fprintf(stderr, "labanseg-editor: --bench needs a take\n");
    return 1;
  }
  app.wait_for_jobs(120.0);
  const double settle_start = seconds_now();
  int settle_frames = 0;
  const bool settled = app.settle(120.0, &settle_frames);
  const double settle_s = seconds_now() - settle_start;
  EditorUiState& ui = app.ui();
  EditorDocument& doc = app.doc();
  if (const ProposalSet* set = doc.proposals(doc.current_method())) {
    std::printf(
        "first proposals of the take (%s): segmentation %.0f ms; idle-time work after it %.1f s%s, %.0f fps meanwhile\n",
        doc.current_method().c_str(), set->compute_ms, settle_s, settled ? "" : " (not finished)",
        settle_s > 0.0 ? settle_frames / settle_s : 0.0);
    if (const ProposalRow* row = set->row(kRowRightArm); row != nullptr && !row->segments.empty()) {
      ui.selection.kind = SelectionKind::kProposal;
      ui.selection.method = doc.current_method();
      ui.selection.limb = kRowRightArm;
      ui.selection.index = 0;
    }
  }
  ui.loop_selection = false;
  ui.playing = true;
  for (int i = 0; i < 10; ++i) app.frame();
  const double t0 = seconds_now(), cpu0 = process_cpu_s();
  for (int i = 0; i < frames; ++i) app.frame();
  const double elapsed = seconds_now() - t0, cpu = process_cpu_s() - cpu0;
  const double fps = frames / elapsed;
  std::printf("editor fps, %s (%.1f s, %d native frames), playing, 1600x900: %.1f (target >= 30, ratio %.2f)\n",
              doc.take()->path.c_str(), doc.take()->duration_s(), doc.take()->native_frame_count(), fps, fps / 30.0);
  // The machine may be shared: CPU time of every thread (the UI and llvmpipe's) per frame says
  // what an idle machine would give, between one core's worth and all cores'.
  const double cpu_ms = cpu / frames * 1000.0;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::printf("  CPU per frame (all threads) %.1f ms: on an idle machine %.0f fps (1 core) to %.0f fps (%u cores)\n",
              cpu_ms, 1000.0 / cpu_ms, 1000.0 * cores / cpu_ms, cores);

  // Parameter change -> proposals on screen, per tuned parameter of the current method: three
  // changes to values not seen before, a quarter slider step apart, median wall time. The
  // change is made inside a frame, before its panels are drawn, as a slider's is: the time runs
  // from there to the end of the frame that shows the new proposals. The changes come back to
  // back: only the idle-time work after the take's first proposals (for `lma`: the analyses
  // where the speed threshold moves a limb's boundaries within a step, the range features one
  // step up) helps them, none after a change. Methods that keep their costly analysis across
  // decoder-only parameters (`lma`) show it here.
  const std::string method = doc.current_method();
  const auto m = make_method(method);
  const MethodParams initial = resolve_params(*m, doc.method_params(method));
  const bool dense = initial.count("dense") && initial.at("dense") > 0.5;
  std::printf("parameter change -> proposals on screen (%s, %s search; target <= 100 ms), median of 3 new values:\n",
              method.c_str(), dense ? "dense" : "pruned");
  for (const ParamSpec& spec : m->params()) {
    if (!spec.tuned) continue;
    std::vector<double> wall, job;
    const double base = initial.at(spec.name);
    for (int k = 1; k <= 3; ++k) {
      double v = base + k * spec.step * 0.25;
      if (v > spec.max_value) v = base - k * spec.step * 0.25;
      v = std::clamp(v, spec.min_value, spec.max_value);
      double start = 0.0;
      app.frame([&](ImGuiIO&) {
        start = seconds_now();
        doc.set_method_param(method, spec.name, v);
      });
      const std::uint64_t gen = doc.params_generation();
      for (int guard = 0; guard < 100000; ++guard) {
        app.frame();
        const ProposalSet* set = doc.proposals(method);
        if (set != nullptr && set->generation == gen && !ui.job_running) break;
      }
      wall.push_back((seconds_now() - start) * 1000.0);
      job.push_back(doc.proposals(method)->compute_ms);
    }
    doc.set_method_param(method, spec.name, base);
    app.wait_for_jobs(120.0);
    std::printf("  %-24s %8.1f ms (segmentation alone %.1f ms; ratio %.2f; in order %.0f / %.0f / %.0f ms)\n",
                spec.name.c_str(), median(wall), median(job), median(wall) / 100.0, wall[0], wall[1], wall[2]);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  labanseg::EditorOptions options;
  bool run_bench = false;
  int bench_frames = 300;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw UsageError(a + " expects a value");
        return argv[++i];
      };
      auto number = [&](double lo, double hi) {
        const std::string v = value();
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end != '\0' || !(x >= lo && x <= hi)) {
          throw UsageError(a + " expects a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" +
                           v + "'");
        }
        return x;
      };
      if (a == "--help" || a == "-h") {
        std::printf("%s", kUsage);
        return 0;
      } else if (a == "--project") {
        options.project_path = value();
      } else if (a == "--model") {
        options.model_path = value();
      } else if (a == "--method") {
        options.method = value();
      } else if (a == "--roles") {
        options.roles_path = value();
      } else if (a == "--screenshot") {
        options.screenshot = value();
        options.headless = true;
      } else if (a == "--frames") {
        options.frames = static_cast<int>(number(1, 100000));
      } else if (a == "--panel-screenshots") {
        options.panel_prefix = value();
      } else if (a == "--autosave-seconds") {
        options.autosave_s = number(0.0, 3600.0);
      } else if (a == "--size") {
        const std::string v = value();
        int w = 0, h = 0;
        if (std::sscanf(v.c_str(), "%dx%d", &w, &h) != 2 || w < 320 || h < 240 || w > 8192 || h > 8192) {
          throw UsageError("--size expects WxH between 320x240 and 8192x8192, got '" + v + "'");
        }
        options.width = w;
        options.height = h;
      } else if (a == "--bench") {
        run_bench = true;
        options.headless = true;
        options.autosave_s = 1e9;  // measuring, not editing
      } else if (a == "--bench-frames") {
        bench_frames = static_cast<int>(number(10, 100000));
      } else if (!a.empty() && a[0] == '-') {
        throw UsageError("unknown option " + a);
      } else {
        options.inputs.push_back(a);
      }
    }
    if (!options.panel_prefix.empty() && options.screenshot.empty()) {
      throw UsageError("--panel-screenshots goes with --screenshot");
    }
  } catch (const UsageError& e) {
    std::fprintf(stderr, "labanseg-editor: %s\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    labanseg::EditorApp app(options);
    if ((run_bench || !options.screenshot.empty()) && !options.inputs.empty() && !app.doc().has_take()) {
      return 1;  // the load error was printed
    }
    if (run_bench) return bench(app, bench_frames);
    return app.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "labanseg-editor: %s\n", e.what());
    return 1;
  }
}
