// The felt command line: argument parsing only; all work is in the library.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "demo.h"
#include "felt/version.h"
#include "util/error.h"
#include "util/parallel.h"

int main(int argc, char** argv) {
  CLI::App app{"FELT: the Field Expression Language Toolkit for resolution-independent volumes"};
  app.set_version_flag("--version", std::string("felt ") + FELT_VERSION);
  int threads = 0;
  app.add_option("--threads", threads, "worker threads (default: all cores)")->check(CLI::NonNegativeNumber);

  felt::DemoOptions demo;
  auto* demo_cmd = app.add_subcommand("demo", "render the built-in demo slice (the default job)");
  for (CLI::App* a : {static_cast<CLI::App*>(&app), demo_cmd}) {
    a->add_option("-o,--output", demo.output, "output PNG path")->capture_default_str();
    a->add_option("--width", demo.width, "image width")->check(CLI::Range(1, 16384))->capture_default_str();
    a->add_option("--height", demo.height, "image height")->check(CLI::Range(1, 16384))->capture_default_str();
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    felt::set_thread_count(threads);
    felt::run_demo(demo);
  } catch (const felt::Error& e) {
    std::fprintf(stderr, "felt: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
