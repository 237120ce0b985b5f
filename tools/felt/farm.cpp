// felt farm: job arrays for Slurm. Every task is a plain `felt run` of the same script
// with its frame (--frames F), wedge value (--wedge name=v) or strip (--strip K/N), so a
// farm render is exactly what those commands give on one machine, and strips assemble
// into the single-machine image bit for bit.
#include "farm.h"

#include <sys/wait.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli.h"
#include "render/image.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace felt {

namespace {

namespace fs = std::filesystem;

// A word for bash, single-quoted.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string joined(const std::vector<std::string>& words) {
  std::string s;
  for (const std::string& w : words) s += (s.empty() ? "" : " ") + quoted(w);
  return s;
}

void write_script(const std::string& path, const std::string& text) {
  write_atomically(path, [&](const std::string& temp) {
    std::ofstream f(temp);
    f << text;
    if (!f) throw Error("cannot write '" + path + "'");
  });
  fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec,
                  fs::perm_options::replace);
}

// Runs a command, returning its standard output (its errors go to ours); felt::Error
// if it fails.
std::string run_command(const std::string& command) {
  std::fflush(stderr);
  FILE* p = popen(command.c_str(), "r");
  if (!p) throw Error("cannot run " + command);
  std::string out;
  char buf[512];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw Error("'" + command + "' failed" + (out.empty() ? std::string() : ":\n" + out));
  return out;
}

// Each task's own arguments of felt run.
std::vector<std::vector<std::string>> task_arguments(const FarmOptions& o) {
  std::vector<std::vector<std::string>> tasks;
  if (o.first_frame >= 0)
    for (int f = o.first_frame; f <= o.last_frame; ++f) tasks.push_back({"--frames", std::to_string(f)});
  if (!o.wedge.empty()) {
    const size_t eq = o.wedge.find('=');
    std::stringstream values(o.wedge.substr(eq + 1));
    for (std::string v; std::getline(values, v, ',');) tasks.push_back({"--wedge", o.wedge.substr(0, eq) + "=" + v});
  }
  for (int k = 0; k < o.strips; ++k) tasks.push_back({"--strip", std::to_string(k) + "/" + std::to_string(o.strips)});
  return tasks;
}

std::string task_script(const FarmOptions& o, const std::vector<std::vector<std::string>>& tasks,
                        const std::string& cwd) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by felt farm: one task of a Slurm job array, a plain felt run of the script.\n"
    << "# A task already done (its marker in done/) is skipped; a failed one is tried again.\n"
    << "set -u\n"
    << "cd " << quoted(cwd) << " || exit 1\n"
    << "id=${SLURM_ARRAY_TASK_ID:?run this with sbatch --array}\n"
    << "done_file=" << quoted(o.dir + "/done") << "/task-$id\n"
    << "if [ -e \"$done_file\" ]; then echo \"task $id: already done\"; exit 0; fi\n"
    << "case $id in\n";
  for (size_t i = 0; i < tasks.size(); ++i) s << "  " << i << ") args=(" << joined(tasks[i]) << ");;\n";
  s << "  *) echo \"task $id: no such task\" >&2; exit 1;;\n"
    << "esac\n"
    << "for attempt in $(seq 1 " << o.retries + 1 << "); do\n"
    << "  if " << joined({o.felt, "run", o.script}) << (o.run_args.empty() ? "" : " " + joined(o.run_args))
    << " \"${args[@]}\"; then\n"
    << "    touch \"$done_file\"\n"
    << "    echo \"task $id: done (attempt $attempt)\"\n"
    << "    exit 0\n"
    << "  fi\n"
    << "  echo \"task $id: attempt $attempt failed\" >&2\n"
    << "done\n"
    << "exit 1\n";
  return s.str();
}

// Slurm expands %j, %x, %a ... in --output file names: a % of the folder's own is %%.
std::string slurm_file_name(const std::string& path) {
  std::string out;
  for (const char c : path) out += c == '%' ? std::string("%%") : std::string(1, c);
  return out;
}

// Every kind of task as felt check sees it (the run's argument rules, the script's parse
// and type check, the image's name and folder): what the cluster would refuse in
// milliseconds is refused here, before anything is written or queued. Frames differ
// only by their number, so the first and last stand for them all; each wedge value is
// checked, and the last strip (whether the image has that many tile rows).
bool tasks_pass_check(const FarmOptions& o, const std::vector<std::vector<std::string>>& tasks) {
  std::vector<size_t> which;
  if (o.first_frame >= 0) which = {0, tasks.size() - 1};
  else if (o.strips > 0) which = {tasks.size() - 1};
  else
    for (size_t i = 0; i < tasks.size(); ++i) which.push_back(i);
  for (const size_t i : which) {
    std::vector<std::string> words = {"felt", "check", o.script};
    words.insert(words.end(), o.run_args.begin(), o.run_args.end());
    words.insert(words.end(), tasks[i].begin(), tasks[i].end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    if (cli_main(int(argv.size()) - 1, argv.data()) != 0) {
      std::fprintf(stderr, "felt: error: farm: task %zu (%s) would fail as above: nothing was written or submitted\n",
                   i, joined(tasks[i]).c_str());
      return false;
    }
  }
  return true;
}

std::string sbatch_common(const FarmOptions& o, const std::string& name) {
  std::string c = "sbatch --parsable --job-name=" + quoted(name);
  if (!o.partition.empty()) c += " --partition=" + quoted(o.partition);
  if (o.cpus > 0) c += " --cpus-per-task=" + std::to_string(o.cpus);
  return c;
}

}  // namespace

int run_farm(const FarmOptions& o) {
  std::vector<std::vector<std::string>> tasks;
  try {  // bad usage: exit status 2
    const int kinds = (o.first_frame >= 0) + !o.wedge.empty() + (o.strips > 0);
    if (kinds != 1) throw Error("farm: give one of --frames A-B, --wedge name=v1,v2,... or --strips N");
    if (!o.wedge.empty() && (o.wedge.find('=') == std::string::npos || o.wedge.find('=') == 0))
      throw Error("farm: --wedge needs name=v1,v2,..., got '" + o.wedge + "'");
    if (o.strips > 0 && o.output.empty())
      throw Error("farm: --strips needs -o NAME.exr, the image the strips assemble into");
    if (o.strips > 0) strip_path(o.output, 0, o.strips);  // an EXR, or say so now
    if (o.retries < 0 || o.retries > 100) throw Error("farm: --retries must be between 0 and 100");
    tasks = task_arguments(o);
    if (tasks.empty()) throw Error("farm: nothing to run");
    for (const char c : fs::path(o.script).stem().string() + o.dir)
      if (std::iscntrl(static_cast<unsigned char>(c)))
        throw Error("farm: the script's name and the job's folder must not hold control characters (a newline, a tab)");
  } catch (const Error& e) {
    std::fprintf(stderr, "felt: error: %s\n", e.what());
    return 2;
  }
  if (!tasks_pass_check(o, tasks)) return 2;
  try {
    const std::string cwd = fs::current_path().string();
    fs::create_directories(o.dir + "/logs");
    fs::create_directories(o.dir + "/done");
    const std::string name = "felt-" + fs::path(o.script).stem().string();
    write_script(o.dir + "/task.sh", task_script(o, tasks, cwd));
    const bool assemble = o.strips > 0;
    std::string array = sbatch_common(o, name) + " --requeue --array=0-" + std::to_string(tasks.size() - 1) +
                        " --output=" + quoted(slurm_file_name(o.dir + "/logs") + "/task-%a.log") +
                        " --chdir=" + quoted(cwd);
    // --wait waits for the array, then for the assembly (which then has nothing to wait
    // for: a failed task ends the farm before it, rather than leaving it pending).
    if (o.wait) array += " --wait";
    array += " " + quoted(o.dir + "/task.sh");
    std::string assembly;
    if (assemble) {
      std::vector<std::string> words = {o.felt, "assemble", "-o", o.output};
      for (int k = 0; k < o.strips; ++k) words.push_back(strip_path(o.output, k, o.strips));
      write_script(o.dir + "/assemble.sh",
                   "#!/bin/bash\n# Written by felt farm: joins the strips once every task is done.\ncd " + quoted(cwd) +
                       " || exit 1\nexec " + joined(words) + "\n");
      assembly = sbatch_common(o, name + "-assemble") +
                 " --output=" + quoted(slurm_file_name(o.dir + "/logs/assemble.log")) + " --chdir=" + quoted(cwd) +
                 (o.wait ? " --wait" : "") + " --dependency=afterok:JOB " + quoted(o.dir + "/assemble.sh");
    }
    if (o.dry_run) {
      std::fprintf(stderr, "farm: %zu tasks in %s (dry run: nothing submitted)\n%s\n%s%s", tasks.size(), o.dir.c_str(),
                   array.c_str(), assembly.c_str(), assembly.empty() ? "" : "\n");
      return 0;
    }
    std::string job = run_command(array);
    job = job.substr(0, job.find_first_of(";\n"));
    std::fprintf(stderr, "farm: job %s, %zu tasks of %s (logs in %s/logs)\n", job.c_str(), tasks.size(),
                 o.script.c_str(), o.dir.c_str());
    if (assemble) {
      const size_t at = assembly.find("JOB");
      assembly.replace(at, 3, job);
      std::string then = run_command(assembly);
      then = then.substr(0, then.find_first_of(";\n"));
      std::fprintf(stderr, "farm: job %s assembles %s after job %s\n", then.c_str(), o.output.c_str(), job.c_str());
    }
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "felt: error: %s\n", e.what());
    return 1;
  } catch (const fs::filesystem_error& e) {
    std::fprintf(stderr, "felt: error: farm: %s\n", e.what());
    return 1;
  }
}

}  // namespace felt
