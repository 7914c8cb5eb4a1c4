// dhgen urdf ROBOT [-o FILE]: the model as URDF (runtime/output/urdf.hpp), on stdout or in FILE.
#include "output/urdf.hpp"

#include <iostream>

#include "cli.hpp"
#include "files.hpp"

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
  return [o] {
    const std::string text = urdf(load(o->robot, o->params));
    if (o->out.empty()) {
      std::cout << text;
      return 0;
    }
    write_file(o->out, text);
    std::cerr << "wrote " << o->out << "\n";
    return 0;
  };
}

}  // namespace dhgen::cli
