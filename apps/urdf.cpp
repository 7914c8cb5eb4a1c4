// dhgen urdf ROBOT [-o FILE]: the model as URDF (runtime/output/urdf.hpp), on stdout or in FILE.
#include "output/urdf.hpp"

#include "cli.hpp"

namespace dhgen::cli {

Action add_urdf(CLI::App& app) {
  struct Options {
    std::string robot, out;
    std::vector<std::string> params;
  };
  auto o = std::make_shared<Options>();
  auto* cmd =
      app.add_subcommand("urdf", "write the model as URDF (links, inertias, joints, limits)");
  cmd->add_option("robot", o->robot, "model file, or a bundled robot's name")->required();
  cmd->add_option("-o,--out", o->out, "file to write (default: standard output)");
  add_param_option(*cmd, o->params);
  return [o] { return print_or_write(o->out, urdf(load(o->robot, o->params))); };
}

}  // namespace dhgen::cli
