// The felt command line: argument parsing only; all work is in the library.
#include "cli.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>
#include <system_error>

#include "demo.h"
#include "farm.h"
#include "felt/version.h"
#include "lang/driver.h"
#include "phase_plot.h"
#include "render/image.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/progress.h"

namespace felt {
const char* default_scene_source();  // examples/pyroclastic_sphere.felt, embedded
}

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

// --frames A-B (or one frame A), frame numbers 0 or more; false (and says why) otherwise.
bool parse_frames(const std::string& text, int& first, int& last) {
  const size_t dash = text.find('-');
  const std::string a = text.substr(0, dash), b = dash == std::string::npos ? a : text.substr(dash + 1);
  auto number = [](const std::string& t) {
    return !t.empty() && t.size() < 10 && t.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!number(a) || !number(b) || std::stol(a) > std::stol(b)) {
    std::fprintf(stderr, "felt: error: --frames needs A-B with 0 <= A <= B (or one frame A), got '%s'\n", text.c_str());
    return false;
  }
  first = int(std::stol(a));
  last = int(std::stol(b));
  return true;
}

// A finite number > 0 (CLI11's PositiveNumber lets NaN through).
const CLI::Validator kFinitePositive(
    [](std::string& s) {
      char* end = nullptr;
      const float v = std::strtof(s.c_str(), &end);
      return !s.empty() && *end == 0 && std::isfinite(v) && v > 0 ? std::string()
                                                                  : "must be a finite number > 0, got " + s;
    },
    "POSITIVE");

// A whole number in [lo, hi], with a message that names the range as people write it
// (CLI11's own prints DBL_MAX's 309 digits for "no upper bound").
CLI::Validator whole_number(int64_t lo, int64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) {
        int64_t v = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec == std::errc() && end == s.data() + s.size() && v >= lo && v <= hi) return std::string();
        return "must be a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got '" + s + "'";
      },
      "");
}
constexpr int64_t kMostThreads = 4096, kMostFrame = 99999999;

const CLI::Validator kNonEmpty(
    [](std::string& s) { return s.empty() ? std::string("must not be empty") : std::string(); }, "");

// Wedge values become parts of file names: letters, digits and . _ + - only, and not
// "." or "..", so no value can point a file elsewhere.
bool safe_file_part(const std::string& v) {
  if (v.empty() || v == "." || v == "..") return false;
  for (const char c : v)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '+' && c != '-') return false;
  return true;
}

}  // namespace

namespace felt {

int cli_main(int argc, char** argv) {
  CLI::App app{"FELT: the Field Expression Language Toolkit for resolution-independent volumes"};
  app.set_version_flag("--version", std::string("felt ") + FELT_VERSION);
  int threads = 0;
  app.add_option("--threads", threads, "worker threads (default: all cores); results never depend on it")
      ->check(whole_number(0, kMostThreads));

  // With no subcommand felt renders the default scene (the pyroclastic sphere of
  // ch. 3.3.1) to pyroclastic_sphere.png; these options override its render() call.
  felt::lang::RenderOverrides overrides;
  std::vector<std::string> sets;
  auto render_options = [&](CLI::App* a) {
    a->add_option("-o,--output", overrides.output, "image path (.png or .exr) for render()");
    a->add_option("--width", overrides.width, "image width")->check(whole_number(1, 65536));
    a->add_option("--height", overrides.height, "image height")->check(whole_number(1, 65536));
    a->add_option("--step", overrides.step, "ray-march step")->check(kFinitePositive);
    a->add_option("--frame", overrides.frame, "frame number for %04d in image names")
        ->check(whole_number(0, kMostFrame));
    a->add_option("--set", sets, "override a param: --set name=value (repeatable)");
  };
  render_options(&app);

  felt::PhasePlotOptions phase_plot;
  auto* phase_cmd = app.add_subcommand(
      "phaseplot", "plot phase functions and their sampler's draws as SVG (figs. A.1, A.2): phaseplot hg 0.99 0.5");
  phase_cmd->add_option("kind", phase_plot.kind, "hg (values: g) or ff (values: mu, with --n)")->required();
  phase_cmd->add_option("values", phase_plot.values, "one curve per value")->required();
  phase_cmd->add_option("--n", phase_plot.n, "Fournier-Forand refractive index")->capture_default_str();
  phase_cmd->add_option("--draws", phase_plot.draws, "sampler draws per curve")->capture_default_str();
  phase_cmd->add_option("-o,--output", phase_plot.output, "output SVG path")->capture_default_str();
  felt::DemoOptions demo;
  auto* demo_cmd = app.add_subcommand("demo", "write a slice image of a procedural field and its exact gradient");
  demo_cmd->add_option("-o,--output", demo.output, "output PNG path")->capture_default_str();
  demo_cmd->add_option("--width", demo.width, "image width")->check(whole_number(1, 16384))->capture_default_str();
  demo_cmd->add_option("--height", demo.height, "image height")->check(whole_number(1, 16384))->capture_default_str();

  // felt run and felt check take the same options: check says whether run would accept
  // them (and the script), without running it. felt farm checks its tasks that way.
  std::string script, wedge, frames, strip, sandbox;
  std::vector<std::string> readable;
  uint64_t max_steps = 0;
  double time_limit = 0;
  auto run_options = [&](CLI::App* a) {
    a->add_option("script", script, "the .felt file")->required();
    render_options(a);
    a->add_option("--wedge", wedge,
                  "run once per value of a param: --wedge billow=0.33,0.5,1 (output files get .billow0.33 etc.)");
    a->add_option("--threads", threads, "worker threads")->check(whole_number(0, kMostThreads));
    a->add_option("--frames", frames, "frames A-B (or A) of a frame loop: sets params firstframe=A and lastframe=B");
    a->add_option("--strip", strip,
                  "render strip K of N of each image (K/N, 0 <= K < N): NAME.stripKofN.exr, joined by felt assemble");
    a->add_option("--sandbox", sandbox,
                  "confine every write and read to DIR; stop after 10^7 statements or 600 s and within 1 GiB "
                  "unless set otherwise");
    a->add_option("--allow-read", readable, "with --sandbox: let the script read files under DIR too (repeatable)");
    a->add_option("--max-steps", max_steps, "stop the script after this many statements (0: no limit)")
        ->check(whole_number(0, int64_t(1) << 53));
    a->add_option("--time-limit", time_limit, "stop the script after this many seconds, builtins included")
        ->check(kFinitePositive);
  };
  auto* run_cmd = app.add_subcommand("run", "run a FELT script");
  run_options(run_cmd);
  auto* check_cmd = app.add_subcommand(
      "check", "parse and type-check a script, and its options as felt run would take them, without running it");
  run_options(check_cmd);

  felt::FarmOptions farm;
  std::string farm_frames;
  auto* farm_cmd =
      app.add_subcommand("farm", "submit a frame range, a wedge or the strips of one image as a Slurm job array");
  farm_cmd->add_option("script", script, "the .felt file")->required();
  farm_cmd->add_option("--frames", farm_frames, "one task per frame of A-B");
  farm_cmd->add_option("--wedge", farm.wedge, "one task per value: --wedge billow=0.33,0.5,1");
  farm_cmd
      ->add_option("--strips", farm.strips, "N tasks, each a strip of the image, then one that assembles -o NAME.exr")
      ->check(whole_number(1, 4096));
  farm_cmd->add_option("-o,--output", overrides.output, "image path (.exr for --strips)");
  farm_cmd->add_option("--width", overrides.width, "image width")->check(whole_number(1, 65536));
  farm_cmd->add_option("--height", overrides.height, "image height")->check(whole_number(1, 65536));
  farm_cmd->add_option("--step", overrides.step, "ray-march step")->check(kFinitePositive);
  farm_cmd->add_option("--set", sets, "override a param in every task: --set name=value (repeatable)");
  farm_cmd->add_option("--dir", farm.dir, "the job's folder: scripts, logs, done markers (default felt-farm/SCRIPT)");
  farm_cmd->add_option("--partition", farm.partition, "the Slurm partition");
  farm_cmd->add_option("--cpus", farm.cpus, "cpus per task")->check(whole_number(1, 4096));
  farm_cmd->add_option("--retries", farm.retries, "further attempts of a failed task (default 2)")
      ->check(whole_number(0, 100));
  farm_cmd->add_flag("--wait", farm.wait, "wait until the job has finished (and the strips are assembled)");
  farm_cmd->add_flag("--dry-run", farm.dry_run, "write the task scripts and print the sbatch commands, submit nothing");

  std::string assembled;
  std::vector<std::string> strips;
  auto* assemble_cmd =
      app.add_subcommand("assemble", "join the strips of a render made with felt run --strip K/N into one EXR");
  assemble_cmd->add_option("-o,--output", assembled, "the whole image (.exr)")->required();
  assemble_cmd->add_option("strips", strips, "the strip files (NAME.strip*of*.exr)")->required();

  std::string topic;
  auto* help_cmd = app.add_subcommand("help", "list the builtins, or explain one: felt help grad");
  help_cmd->add_option("name", topic, "a builtin");

  // No option takes an empty value: "-o ''" is a mistake, never "use the default".
  std::function<void(CLI::App*)> refuse_empty = [&](CLI::App* a) {
    for (CLI::Option* o : a->get_options())
      if (o->get_type_size() > 0) o->check(kNonEmpty);
    for (CLI::App* sub : a->get_subcommands([](CLI::App*) { return true; })) refuse_empty(sub);
  };
  refuse_empty(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) { return app.exit(e) == 0 ? 0 : 2; }
  felt::set_thread_count(threads);
  felt::set_progress_enabled(true);  // bars on a terminal, for work over half a second
  if (*farm_cmd) {
    if (!farm_frames.empty()) {
      if (!parse_frames(farm_frames, farm.first_frame, farm.last_frame)) return 2;
    }
    std::error_code ec;
    farm.felt = std::filesystem::read_symlink("/proc/self/exe", ec).string();
    farm.script = std::filesystem::absolute(script, ec).string();
    if (farm.dir.empty()) farm.dir = "felt-farm/" + std::filesystem::path(script).stem().string();
    farm.dir = std::filesystem::absolute(farm.dir, ec).string();
    farm.output = overrides.output;
    for (const std::string& s : sets) farm.run_args.insert(farm.run_args.end(), {"--set", s});
    if (!overrides.output.empty()) farm.run_args.insert(farm.run_args.end(), {"-o", overrides.output});
    if (overrides.width > 0) farm.run_args.insert(farm.run_args.end(), {"--width", std::to_string(overrides.width)});
    if (overrides.height > 0) farm.run_args.insert(farm.run_args.end(), {"--height", std::to_string(overrides.height)});
    if (overrides.step > 0) {  // the shortest text that reads back as the same float
      char text[32];
      const auto end = std::to_chars(text, text + sizeof text, overrides.step).ptr;
      farm.run_args.insert(farm.run_args.end(), {"--step", std::string(text, end)});
    }
    return felt::run_farm(farm);
  }
  if (*assemble_cmd) {
    try {
      felt::assemble_strips(strips, assembled);
    } catch (const felt::Error& e) {
      std::fprintf(stderr, "felt: error: %s\n", e.what());
      return 1;
    }
    std::fprintf(stderr, "assemble: wrote %s from %zu strips\n", assembled.c_str(), strips.size());
    return 0;
  }
  if (*help_cmd) {
    if (!felt::lang::print_help(topic, std::cout)) {
      std::fprintf(stderr, "felt: error: no builtin named '%s' (felt help lists them)\n", topic.c_str());
      return 2;
    }
    return 0;
  }
  felt::lang::ScriptOptions options;
  options.render = overrides;
  options.sandbox = sandbox;
  options.readable = readable;
  options.max_steps = max_steps;
  options.time_limit = time_limit;
  if (!readable.empty() && sandbox.empty()) {
    std::fprintf(stderr, "felt: error: --allow-read widens a sandbox: give --sandbox DIR too\n");
    return 2;
  }
  if (!parse_sets(sets, options.overrides)) return 2;
  if (!frames.empty()) {
    if (options.overrides.count("firstframe") || options.overrides.count("lastframe")) {
      std::fprintf(stderr, "felt: error: --frames sets the params firstframe and lastframe: give it or --set them, "
                           "not both\n");
      return 2;
    }
    int first = 0, last = 0;
    if (!parse_frames(frames, first, last)) return 2;
    options.overrides["firstframe"] = std::to_string(first);
    options.overrides["lastframe"] = std::to_string(last);
  }
  if (!strip.empty()) {
    // K/N with 0 <= K < N.
    const size_t slash = strip.find('/');
    const std::string k = strip.substr(0, slash), n = slash == std::string::npos ? "" : strip.substr(slash + 1);
    auto number = [](const std::string& t) {
      return !t.empty() && t.size() < 7 && t.find_first_not_of("0123456789") == std::string::npos;
    };
    if (!number(k) || !number(n) || std::stoi(n) < 1 || std::stoi(k) >= std::stoi(n)) {
      std::fprintf(stderr, "felt: error: --strip needs K/N with 0 <= K < N, got '%s'\n", strip.c_str());
      return 2;
    }
    options.render.strip = std::stoi(k);
    options.render.strips = std::stoi(n);
  }
  if (*check_cmd) {
    // What run checks only once the script reaches render(): the image's name and folder,
    // and, where the height is given, whether the image has as many tile rows as strips.
    try {
      if (!overrides.output.empty()) {
        if (options.render.strips > 0) felt::strip_path(overrides.output, 0, options.render.strips);
        felt::check_image_path(felt::frame_path(overrides.output, std::max(overrides.frame, 0)));
      }
      if (options.render.strips > 0 && overrides.height > 0)
        felt::strip_rows(overrides.height, options.render.strip, options.render.strips, felt::kTilePixels);
    } catch (const felt::Error& e) {
      std::fprintf(stderr, "felt: error: %s\n", e.what());
      return 2;
    }
  }
  if ((*run_cmd || *check_cmd) && !wedge.empty()) {
    // One run per value; every image it writes is tagged with the value.
    const size_t eq = wedge.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 >= wedge.size()) {
      std::fprintf(stderr, "felt: error: --wedge needs name=v1,v2,..., got '%s'\n", wedge.c_str());
      return 2;
    }
    const std::string name = wedge.substr(0, eq);
    std::stringstream values(wedge.substr(eq + 1));
    std::vector<std::string> all;
    for (std::string v; std::getline(values, v, ',');) {
      if (!safe_file_part(v)) {
        std::fprintf(stderr,
                     "felt: error: --wedge value '%s' cannot be part of a file name (letters, digits, . _ + - only)\n",
                     v.c_str());
        return 2;
      }
      all.push_back(v);
    }
    for (const std::string& v : all) {
      felt::lang::ScriptOptions one = options;
      one.check_only = bool(*check_cmd);
      one.overrides[name] = v;
      one.render.suffix = "." + name + v;
      const int rc = felt::lang::run_script(script, one, std::cout, std::cerr);
      if (rc != 0) return rc;
    }
    return 0;
  }
  if (*run_cmd || *check_cmd) {
    options.check_only = bool(*check_cmd);
    return felt::lang::run_script(script, options, std::cout, std::cerr);
  }
  // A subcommand's felt::Error is one line and exit status 1.
  auto reporting = [](auto&& run) {
    try {
      run();
    } catch (const felt::Error& e) {
      std::fprintf(stderr, "felt: error: %s\n", e.what());
      return 1;
    }
    return 0;
  };
  if (*phase_cmd) return reporting([&] { felt::write_phase_plot(phase_plot); });
  if (*demo_cmd) return reporting([&] { felt::run_demo(demo); });
  std::fprintf(stderr,
               "felt: no command given: rendering the default scene (examples/pyroclastic_sphere.felt) to %s; "
               "felt --help lists the commands\n",
               overrides.output.empty() ? "pyroclastic_sphere.png" : overrides.output.c_str());
  return felt::lang::run_script_text("<default scene: examples/pyroclastic_sphere.felt>", felt::default_scene_source(),
                                     options, std::cout, std::cerr);
}

}  // namespace felt
