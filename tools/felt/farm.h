// felt farm: a frame range, a wedge or the strips of one image as a Slurm job array.
#pragma once

#include <string>
#include <vector>

namespace felt {

struct FarmOptions {
  std::string felt;                   // this felt, by absolute path (every task runs it)
  std::string script;                 // the .felt file, by absolute path
  std::vector<std::string> run_args;  // given to every task's felt run (--set, -o, --width, ...)
  // What the tasks split: frames [first, last], the values of a wedge, or `strips` strips of one image.
  int first_frame = -1, last_frame = -1;
  std::string wedge;  // name=v1,v2,...
  int strips = 0;
  std::string output;  // -o: the image (strips: the assembled whole)
  std::string dir;     // the job's folder: task scripts, logs, done markers
  std::string partition;
  int cpus = 0;          // cpus per task (0: Slurm's default)
  int retries = 2;       // further attempts of a failed task
  bool wait = false;     // wait until the job ends (sbatch --wait)
  bool dry_run = false;  // write the scripts, print the sbatch lines, submit nothing
};

// Writes the job's scripts into options.dir and submits them with sbatch: one array task
// per frame, wedge value or strip (a task whose output is done is skipped when the job is
// submitted again; a failed one is retried), and for strips an assembly job after them.
// Returns the exit status (0 submitted, or with `wait` finished; 1 failed; 2 bad usage);
// says what it did on stderr.
int run_farm(const FarmOptions& options);

}  // namespace felt
