// plv_render: writes a complete synthetic ASL / EuRoC folder, DIR/mav0 (docs/render.md).
//
//   plv_render --out DIR [--seconds S] [--seed N] [--shape sines|orbit] [--rest S] [--ramp S] [--threads T]
//              [--force]     (--help: every option)
//
// Deterministic: the same arguments give the same bytes (any thread count). Prints what it wrote and
// the time taken.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "plv/render/sequence.hpp"
#include "render_cli.hpp"

int main(int argc, char** argv) {
  plv::render::RenderArgs args;
  if (const auto rc = plv::render::parse_render_command_line(argc, argv, &args)) return *rc;
  std::string err;
  plv::render::SequenceConfig cfg;
  cfg.seconds = args.seconds;
  cfg.seed = args.seed;
  cfg.trajectory = args.trajectory;
  cfg.threads = args.threads;
  cfg.overwrite = args.force;
  plv::render::SequenceStats st;
  if (!plv::render::write_sequence(args.out, cfg, &st, &err)) {
    std::fprintf(stderr, "plv_render: %s\n", err.c_str());
    return 1;
  }
  std::printf("plv_render: wrote %s/mav0: %d frames (752x480, 20 Hz), %d IMU samples (200 Hz), seed %llu\n",
              args.out.c_str(), st.frames, st.imu_samples, static_cast<unsigned long long>(cfg.seed));
  std::printf("plv_render: trajectory %s, at rest %g s, smooth start %g s\n",
              plv::render::to_string(args.trajectory.shape), args.trajectory.rest_s, args.trajectory.ramp_s);
  std::printf("plv_render: wall time %.3f s in all, images %.3f s (%.2f ms per frame, %d threads)\n", st.wall_s,
              st.images_wall_s, 1e3 * st.images_wall_s / st.frames, st.threads);
  const auto pct = [](std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    const auto i = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, i > 0 ? i - 1 : 0)];
  };
  double sum = 0.0;
  for (std::size_t k = 0; k < st.render_cpu_ms.size(); ++k) sum += st.render_cpu_ms[k] + st.png_cpu_ms[k];
  std::printf(
      "plv_render: thread CPU time per frame [ms]: render median %.2f p99 %.2f max %.2f, png median %.2f "
      "p99 %.2f; images %.2f s CPU in all (%.2f s on %d idle cores)\n",
      pct(st.render_cpu_ms, 50), pct(st.render_cpu_ms, 99), pct(st.render_cpu_ms, 100), pct(st.png_cpu_ms, 50),
      pct(st.png_cpu_ms, 99), 1e-3 * sum, 1e-3 * sum / st.threads, st.threads);
  return 0;
}
