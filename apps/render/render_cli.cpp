#include "render_cli.hpp"

#include <string>

#include "plv/cli/cli.hpp"

namespace plv::render {

std::optional<int> parse_render_command_line(int argc, const char* const* argv, RenderArgs* args, std::ostream& out,
                                             std::ostream& err) {
  CLI::App app{
      "Renders a synthetic EuRoC/ASL sequence (a textured room, EuRoC cam0 at 20 Hz, ADIS16448 IMU at 200 Hz, "
      "exact ground truth) into DIR/mav0. By default the first second is at rest, then a 1.5 s smooth start; "
      "--rest 0 --ramp 0 starts in full motion. The same arguments give the same bytes, whatever the thread "
      "count (docs/render.md).",
      "plv_render"};
  plv::cli::setup(app);
  RenderArgs a;
  app.add_option("--out", a.out,
                 "output folder: the sequence goes to DIR/mav0, a note of how it was made to DIR/plv_render.yaml")
      ->required()
      ->type_name("DIR");
  app.add_option("--seconds", a.seconds, "length [s]: round(20 S) frames")
      ->transform(plv::cli::positive(kMaxRenderSeconds))
      ->type_name("S");
  app.add_option("--seed", a.seed, "seed of the trajectory, textures, biases and noise (unsigned 64-bit)")
      ->transform(plv::cli::unsigned_integer(0, UINT64_MAX))
      ->type_name("N");
  app.add_option("--threads", a.threads,
                 "render threads (default: all hardware threads); the output does not depend on it")
      ->transform(plv::cli::integer(1, kMaxRenderThreads))
      ->default_str("")
      ->type_name("T");
  std::string shape = to_string(a.trajectory.shape);
  app.add_option("--shape", shape,
                 "trajectory: sines (sums of sinusoids about one heading) or orbit (laps of an ellipse about the "
                 "room's centre, looking outwards at the walls)")
      ->check(CLI::IsMember(
          {std::string(to_string(TrajectoryShape::kSines)), std::string(to_string(TrajectoryShape::kOrbit))}))
      ->type_name("SHAPE");
  app.add_option("--rest", a.trajectory.rest_s, "at rest from the first frame for this long [s]")
      ->transform(plv::cli::real(0.0, kMaxRenderSeconds))
      ->type_name("S");
  app.add_option("--ramp", a.trajectory.ramp_s,
                 "smooth start from rest to full motion [s]: 0 (with --rest 0: in full motion at the first frame) "
                 "or at least 0.05 (one frame period)")
      ->transform(plv::cli::real(0.0, kMaxRenderSeconds))
      ->type_name("S");
  app.add_flag("--force", a.force, "replace an existing DIR/mav0 (without it, an existing one is an error)");
  if (const auto rc = plv::cli::parse(app, argc, argv, out, err)) return rc;
  if (!shape_from_string(shape, &a.trajectory.shape)) {  // IsMember already refused any other name
    err << "plv_render: --shape: " << shape << " is not a trajectory shape\n";
    return 2;
  }
  std::string why;
  if (!validate_render_args(a, &why)) {
    err << "plv_render: " << why << "\nRun 'plv_render --help' for the options.\n";
    return 2;
  }
  *args = a;
  return std::nullopt;
}

}  // namespace plv::render
