// ara bench <what>: benchmarks, printed side by side with their baselines where one exists.
#include <fmt/format.h>

#include "cli.hpp"
#include "render_bench.hpp"

namespace ara::app {

void add_bench_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  CLI::App* bench = app.add_subcommand("bench", "benchmarks");
  bench->require_subcommand(1);
  auto opts = std::make_shared<bench::RenderBenchOptions>();
  CLI::App* render = bench->add_subcommand("render", "median time to render one 640x480 RGB-D frame on one core");
  render->add_option("--members", opts->members, "plate members in the benchmark world")->capture_default_str()->check(CLI::Range(1, 5000));
  render->add_option("--frames", opts->frames, "frames to time")->capture_default_str()->check(CLI::Range(1, 100000));
  render->add_option("--seed", opts->seed, "world and noise seed")->capture_default_str();
  render->callback([opts, &out, &run] {
    run = [opts, &out] {
      const nlohmann::json r = bench::bench_render(*opts);
      out.emit(r, fmt::format("render: median {:.2f} ms/frame over {} frames ({} members, {} triangles, 1 thread, {})",
                              r["median_ms"].get<double>(), r["frames"].get<int>(), r["members"].get<int>(),
                              r["triangles"].get<int>(), r["cpu"].get<std::string>()));
    };
  });
}

}  // namespace ara::app
