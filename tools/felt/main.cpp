// The felt command line: argument parsing only; all work is in the library.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "demo.h"
#include "felt/version.h"
#include "lang/driver.h"
#include "util/error.h"
#include "util/parallel.h"

namespace {

// "name=value" pairs of --set.
bool parse_sets(const std::vector<std::string>& sets, std::map<std::string, std::string>& out) {
  for (const std::string& s : sets) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::fprintf(stderr, "felt: error: --set needs name=value, got '%s'\n", s.c_str());
      return false;
    }
    out[s.substr(0, eq)] = s.substr(eq + 1);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"FELT: the Field Expression Language Toolkit for resolution-independent volumes"};
  app.set_version_flag("--version", std::string("felt ") + FELT_VERSION);
  int threads = 0;
  app.add_option("--threads", threads, "worker threads (default: all cores); results never depend on it")
      ->check(CLI::NonNegativeNumber);

  felt::DemoOptions demo;
  auto* demo_cmd = app.add_subcommand("demo", "render the built-in demo slice (the default job)");
  for (CLI::App* a : {static_cast<CLI::App*>(&app), demo_cmd}) {
    a->add_option("-o,--output", demo.output, "output PNG path")->capture_default_str();
    a->add_option("--width", demo.width, "image width")->check(CLI::Range(1, 16384))->capture_default_str();
    a->add_option("--height", demo.height, "image height")->check(CLI::Range(1, 16384))->capture_default_str();
  }

  std::string script;
  std::vector<std::string> sets;
  auto* run_cmd = app.add_subcommand("run", "run a FELT script");
  run_cmd->add_option("script", script, "the .felt file")->required();
  run_cmd->add_option("--set", sets, "override a param: --set name=value (repeatable)");
  run_cmd->add_option("--threads", threads, "worker threads")->check(CLI::NonNegativeNumber);
  auto* check_cmd = app.add_subcommand("check", "parse and type-check a script without running it");
  check_cmd->add_option("script", script, "the .felt file")->required();
  check_cmd->add_option("--set", sets, "check params overrides too");

  std::string topic;
  auto* help_cmd = app.add_subcommand("help", "list the builtins, or explain one: felt help grad");
  help_cmd->add_option("name", topic, "a builtin");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  felt::set_thread_count(threads);
  if (*help_cmd) {
    if (!felt::lang::print_help(topic, std::cout)) {
      std::fprintf(stderr, "felt: error: no builtin named '%s' (felt help lists them)\n", topic.c_str());
      return 2;
    }
    return 0;
  }
  if (*run_cmd || *check_cmd) {
    felt::lang::ScriptOptions options;
    options.check_only = bool(*check_cmd);
    if (!parse_sets(sets, options.overrides)) return 2;
    return felt::lang::run_script(script, options, std::cout, std::cerr);
  }
  try {
    felt::run_demo(demo);
  } catch (const felt::Error& e) {
    std::fprintf(stderr, "felt: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
