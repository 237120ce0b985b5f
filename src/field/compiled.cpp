// The compiled backend: C++ from a tape's SSA, the system compiler, a disk cache, dlopen.
#include "field/compiled.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include "field/leaf.h"
#include "field/ssa.h"
#include "util/cpu.h"

extern char** environ;

namespace felt {

const char* scalar_ops_source();  // field/scalar_ops.h, embedded (cmake/embed_file.cmake)

namespace {

constexpr size_t kLanes = 128;  // points per kernel call
// The compiler's flags. The contract: no contraction, no fast-math. AVX2 where this CPU
// has it (eight lanes at once; IEEE arithmetic gives the same bits at any width); the
// flags are part of the cache key, so a machine without AVX2 never loads a kernel built
// with it. Vectorizing (docs/engine.md#the-compiled-backend): GCC -O2's cost model
// vectorizes no loop that needs a scalar epilogue, and a batch is any length, so the
// model is -O3's, without vector epilogues (they doubled the compile time);
// -fno-trapping-math lets it if-convert a select or min whose operands divide (it
// changes no value: FELT reads no floating-point exception flags). -O1 with the
// expensive passes compiles in 0.6 of -O2's time and runs as fast; the expensive
// passes include the vzeroupper insertion, without which the process's SSE code ran
// 4x slower after calling a kernel.
// Clang (FELT_CXX=clang++) takes none of GCC's vectorizer options and needs none: its -O2
// vectorizes loops of any trip count and always inserts vzeroupper.
const std::string& compiler_identity();
const std::string& flags() {
  static const std::string f = [] {
    const bool clang = compiler_identity().find("clang") != std::string::npos;
    return std::string(clang ? "-std=c++20 -O2 -fno-trapping-math -ffp-contract=off -fno-math-errno -fPIC -shared"
                             : "-std=c++20 -O1 -fexpensive-optimizations -ftree-vectorize -fvect-cost-model=dynamic "
                               "--param=vect-epilogues-nomask=0 -fno-trapping-math -ffp-contract=off -fno-math-errno "
                               "-fPIC -shared") +
           (cpu_has_avx2() ? " -mavx2" : "");
  }();
  return f;
}

using LeafCall = void (*)(const void* tape, unsigned aux, int order, const float* a, const float* b, const float* c,
                          size_t n, float* const* out);
using KernelFn = void (*)(const float* x, const float* y, const float* z, size_t n, float* const* out, float* scratch,
                          const void* tape, LeafCall leaf);

void call_leaf(const void* tape, unsigned aux, int order, const float* a, const float* b, const float* c, size_t n,
               float* const* out) {
  static_cast<const Tape*>(tape)->leaves[aux]->eval(order, a, b, c, n, out);
}

std::string lower(const char* s) {
  std::string out(s);
  for (char& ch : out) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return out;
}

// Where each value lives in the kernel: a local of the loop of its segment (the run of
// arithmetic it belongs to), or also an array of the scratch, when a leaf reads it, a
// later segment uses it, or it is a leaf's output.
struct Layout {
  std::vector<uint32_t> segment;    // per instruction: leaves before it
  std::vector<int64_t> first_slot;  // per instruction: its first scratch array, or -1
  uint32_t slots = 0;
  uint32_t segments = 1;
};

// A segment ends at each leaf and after kMaxRun operations, and a call of the libm is
// a segment of its own: GCC vectorizes no loop whose body it cannot if-convert whole (a
// call cannot be; K4's eigenvalues ran scalar around its acos and cos), and gives up on
// bodies of thousands of min and max (K1's union of 200 shapes ran scalar at 256).
constexpr uint32_t kMaxRun = 32;

bool calls_libm(TapeOp op) {
  switch (op) {
    case TapeOp::Exp:
    case TapeOp::Log:
    case TapeOp::Sin:
    case TapeOp::Cos:
    case TapeOp::Tan:
    case TapeOp::Acos:
    case TapeOp::Asin:
    case TapeOp::Atan2:
    case TapeOp::Pow: return true;
    default: return false;
  }
}

Layout lay_out(const SsaProgram& p) {
  const size_t n = p.code.size();
  Layout l;
  l.segment.resize(n);
  uint32_t seg = 0, run = 0;
  bool after_call = false;
  for (size_t k = 0; k < n; ++k) {
    const TapeOp op = p.code[k].op;
    if (op == TapeOp::Input || op == TapeOp::Const) {
      l.segment[k] = seg;
      continue;
    }
    const bool call = calls_libm(op);
    if (op != TapeOp::Leaf && run > 0 && (run == kMaxRun || call || after_call)) ++seg, run = 0;
    l.segment[k] = seg;
    if (op == TapeOp::Leaf) ++seg, run = 0;
    else ++run;
    after_call = call;
  }
  l.segments = seg + 1;
  const uint32_t last = seg;
  std::vector<uint8_t> stored(n, 0);
  for (size_t k = 0; k < n; ++k) {
    const SsaInstr& ins = p.code[k];
    if (ins.op == TapeOp::Leaf) stored[k] = 1;
    for (int j = 0; j < tape_op_inputs(ins.op); ++j) {
      const uint32_t d = value_instr(ins.in[j]);
      const TapeOp dop = p.code[d].op;
      if (dop == TapeOp::Input || dop == TapeOp::Const) {
        if (ins.op == TapeOp::Leaf && dop == TapeOp::Const) stored[d] = 1;  // a leaf reads arrays
        continue;
      }
      if (ins.op == TapeOp::Leaf || l.segment[d] != l.segment[k]) stored[d] = 1;
    }
  }
  for (SsaValue v : p.results) {
    const uint32_t d = value_instr(v);
    if (p.code[d].op != TapeOp::Input && p.code[d].op != TapeOp::Const && l.segment[d] != last) stored[d] = 1;
  }
  l.first_slot.assign(n, -1);
  for (size_t k = 0; k < n; ++k)
    if (stored[k]) {
      l.first_slot[k] = l.slots;
      l.slots += p.code[k].nout;
    }
  return l;
}

std::string float_literal(float v) {
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  char buf[48];
  std::snprintf(buf, sizeof buf, "__builtin_bit_cast(float, 0x%08xu)", bits);
  return buf;
}

}  // namespace

std::string kernel_source(const Tape& tape) {
  const SsaProgram& p = *tape.ssa;
  const Layout l = lay_out(p);
  std::ostringstream s;
  s << "// A FELT kernel (field/compiled.cpp): " << p.code.size() << " instructions, " << l.segments << " segments.\n"
    << scalar_ops_source() << "\nnamespace s = felt::scalar_ops;\n"
    << "using Size = decltype(sizeof 0);  // std::size_t, without <cstddef>\n"
    << "using LeafCall = void (*)(const void*, unsigned, int, const float*, const float*, const float*, Size, "
       "float* const*);\n"
    << "extern \"C\" const unsigned felt_kernel_slots = " << l.slots
    << ";\n"
    // No two arrays overlap (the evaluator's contract): saying so lets the compiler run
    // each segment's loop at vector width without checking at run time.
    << "#if defined(__clang__)\n#define FELT_INDEPENDENT_LANES _Pragma(\"clang loop vectorize(assume_safety)\")\n"
    << "#else\n#define FELT_INDEPENDENT_LANES _Pragma(\"GCC ivdep\")\n#endif\n";
  auto array = [&](uint32_t k, uint32_t slot) {
    return "(S + " + std::to_string((uint64_t(l.first_slot[k]) + slot) * kLanes) + ")";
  };
  // A value as the loop of segment `seg` reads it.
  auto ref = [&](SsaValue v, uint32_t seg) -> std::string {
    const uint32_t d = value_instr(v);
    const SsaInstr& ins = p.code[d];
    if (ins.op == TapeOp::Input) return ins.imm == 0 ? "x[i]" : (ins.imm == 1 ? "y[i]" : "z[i]");
    if (ins.op == TapeOp::Const) return float_literal(ins.imm);
    if (ins.op != TapeOp::Leaf && l.segment[d] == seg) return "v" + std::to_string(d);
    return array(d, value_slot(v)) + "[i]";
  };
  // A value as a leaf reads it: an array.
  auto pointer = [&](SsaValue v) -> std::string {
    const uint32_t d = value_instr(v);
    const SsaInstr& ins = p.code[d];
    if (ins.op == TapeOp::Input) return ins.imm == 0 ? "x" : (ins.imm == 1 ? "y" : "z");
    return array(d, value_slot(v));
  };
  // Each segment is a function of its own, called once per batch: the register
  // allocator's time grows faster than a function's length (a fuzzer kernel of 150
  // segments in one function took 19 s to compile, 69% of it allocating registers).
  std::ostringstream body;
  size_t k = 0;
  for (uint32_t seg = 0; seg < l.segments; ++seg) {
    const bool last = seg + 1 == l.segments;
    std::ostringstream loop;
    for (; k < p.code.size() && l.segment[k] == seg && p.code[k].op != TapeOp::Leaf; ++k) {
      const SsaInstr& ins = p.code[k];
      if (ins.op == TapeOp::Input || ins.op == TapeOp::Const) {
        if (l.first_slot[k] >= 0)
          loop << "    " << array(uint32_t(k), 0) << "[i] = " << ref(make_value(uint32_t(k), 0), seg) << ";\n";
        continue;
      }
      loop << "    const float v" << k << " = s::" << lower(tape_op_name(ins.op)) << "(";
      for (int j = 0; j < tape_op_inputs(ins.op); ++j) loop << (j ? ", " : "") << ref(ins.in[j], seg);
      loop << ");\n";
      if (l.first_slot[k] >= 0) loop << "    " << array(uint32_t(k), 0) << "[i] = v" << k << ";\n";
    }
    if (last || loop.tellp() > 0) {
      s << "static __attribute__((noinline)) void segment" << seg
        << "(const float* x, const float* y, const float* z, Size n, float* const* out_, float* S) {\n";
      if (last)
        for (size_t r = 0; r < p.results.size(); ++r) s << "  float* const out" << r << " = out_[" << r << "];\n";
      s << "  FELT_INDEPENDENT_LANES\n  for (Size i = 0; i < n; ++i) {\n" << loop.str();
      if (last)
        for (size_t r = 0; r < p.results.size(); ++r)
          s << "    out" << r << "[i] = " << ref(p.results[r], seg) << ";\n";
      s << "  }\n}\n";
      body << "  segment" << seg << "(x, y, z, n, out_, S);\n";
    }
    if (k < p.code.size() && p.code[k].op == TapeOp::Leaf) {  // the leaf that ends this segment
      const SsaInstr& ins = p.code[k];
      body << "  {\n    float* const o[] = {";
      for (uint32_t j = 0; j < ins.nout; ++j) body << (j ? ", " : "") << array(uint32_t(k), j);
      body << "};\n    leaf(tape, " << ins.aux << "u, " << int(ins.order) << ", " << pointer(ins.in[0]) << ", "
           << pointer(ins.in[1]) << ", " << pointer(ins.in[2]) << ", n, o);\n  }\n";
      ++k;
    }
  }
  s << "extern \"C\" void felt_kernel(const float* x, const float* y, const float* z, Size n, float* const* out_, "
       "float* S, const void* tape, LeafCall leaf) {\n"
    << body.str() << "}\n";
  return s.str();
}

class CompiledKernel {
 public:
  CompiledKernel(KernelFn function, uint32_t slot_count) : fn_(function), slots_(slot_count) {}
  KernelFn fn() const { return fn_; }
  uint32_t slots() const { return slots_; }

 private:
  KernelFn fn_;
  uint32_t slots_;
};

namespace {

std::string compiler() {
  const char* env = std::getenv("FELT_CXX");
  return env && *env ? env : "c++";
}

// Runs argv, its output to `log`; its exit status (-1 if it could not start).
int run(const std::vector<std::string>& argv, const std::string& log) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid;
  const int started = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The compiler's identity for the cache key: its --version, asked once.
const std::string& compiler_identity() {
  static const std::string id = [] {
    const std::string log =
        (std::filesystem::temp_directory_path() / ("felt-cxx-" + std::to_string(getpid()))).string();
    std::string text = compiler();
    if (run({compiler(), "--version"}, log) == 0) {
      std::ifstream f(log);
      std::getline(f, text);
      text = compiler() + ": " + text;
    }
    std::error_code ec;
    std::filesystem::remove(log, ec);
    return text;
  }();
  return id;
}

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

// Loads a kernel's shared object: null unless it opens and names `key` as its own.
std::shared_ptr<const CompiledKernel> load(const std::string& path, const std::string& key) {
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) return nullptr;
  const auto* stored_key = static_cast<const char* const*>(dlsym(h, "felt_kernel_key"));
  const auto* slots = static_cast<const unsigned*>(dlsym(h, "felt_kernel_slots"));
  auto fn = reinterpret_cast<KernelFn>(dlsym(h, "felt_kernel"));
  if (!stored_key || !slots || !fn || key != *stored_key) {
    dlclose(h);
    return nullptr;
  }
  // Never closed: kernels live as long as the process (a few per run).
  return std::make_shared<const CompiledKernel>(fn, *slots);
}

std::mutex& loaded_mutex() {
  static std::mutex m;
  return m;
}
// Kernels this process has loaded, by key.
std::map<std::string, std::weak_ptr<const CompiledKernel>>& loaded_kernels() {
  static std::map<std::string, std::weak_ptr<const CompiledKernel>> k;
  return k;
}

}  // namespace

void detail::forget_loaded_kernels() {
  const std::lock_guard<std::mutex> lock(loaded_mutex());
  loaded_kernels().clear();
}

std::string kernel_cache_directory() {
  if (const char* d = std::getenv("FELT_KERNEL_CACHE"); d && *d) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/felt/kernels";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/felt/kernels";
  return (std::filesystem::temp_directory_path() / "felt-kernels").string();
}

std::shared_ptr<const CompiledKernel> compile_kernel(const Tape& tape, std::string* why) {
  auto fail = [&](const std::string& w) -> std::shared_ptr<const CompiledKernel> {
    if (why) *why = w;
    return nullptr;
  };
  if (!tape.ssa) return fail("the tape has no SSA to compile");
  const std::string body = kernel_source(tape);
  const std::string key_text = body + "\n" + compiler_identity() + "\n" + flags();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(key_text)));
  // The key the object must carry: the hash and the source's length (a collision of
  // both is not a concern; a corrupt or foreign file fails dlopen or this check).
  const std::string key = std::string(hex) + "-" + std::to_string(key_text.size());
  const std::string source = body + "extern \"C\" const char* const felt_kernel_key = \"" + key + "\";\n";

  const std::lock_guard<std::mutex> lock(loaded_mutex());
  auto& loaded = loaded_kernels();
  if (auto k = loaded[key].lock()) return k;
  const std::filesystem::path dir = kernel_cache_directory();
  const std::string path = (dir / ("felt-" + std::string(hex) + ".so")).string();
  if (auto k = load(path, key)) return loaded[key] = k, k;
  // Compile to a name of this process's own, load that, then publish it by renaming over
  // whatever was there (a stale or corrupt entry, or another process's identical one).
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return fail("cannot create the kernel cache " + dir.string() + ": " + ec.message());
  const std::string stem = (dir / ("tmp-" + std::string(hex) + "-" + std::to_string(getpid()))).string();
  {
    std::ofstream f(stem + ".cpp");
    f << source;
    if (!f) return fail("cannot write " + stem + ".cpp");
  }
  std::vector<std::string> argv{compiler()};
  std::istringstream words(flags());
  for (std::string flag; words >> flag;) argv.push_back(flag);
  argv.insert(argv.end(), {"-o", stem + ".so", stem + ".cpp"});
  const int status = run(argv, stem + ".log");
  std::string log_text;
  {
    std::ifstream f(stem + ".log");
    std::getline(f, log_text, '\0');
  }
  std::filesystem::remove(stem + ".cpp", ec);
  std::filesystem::remove(stem + ".log", ec);
  if (status != 0) {
    std::filesystem::remove(stem + ".so", ec);
    return fail(compiler() + (status < 0 ? " could not be run" : " failed: " + log_text.substr(0, 500)));
  }
  auto k = load(stem + ".so", key);
  if (!k) {
    std::filesystem::remove(stem + ".so", ec);
    return fail("the compiled kernel " + stem + ".so does not load: " + std::string(dlerror() ? dlerror() : ""));
  }
  std::filesystem::rename(stem + ".so", path, ec);
  if (ec) std::filesystem::remove(stem + ".so", ec);  // loaded already; the cache just misses
  loaded[key] = k;
  return k;
}

namespace {

class CompiledEvaluator final : public PointEvaluator {
 public:
  CompiledEvaluator(const Tape& tape, std::shared_ptr<const CompiledKernel> kernel)
      : tape_(&tape),
        kernel_(std::move(kernel)),
        scratch_(size_t(kernel_->slots()) * kLanes),
        outs_(tape.output_count()) {}

  // K1 and K3 (bench/compiled_bench.cpp): 5-7.5x the interpreter on arithmetic.
  double relative_cost() const override { return 1.0 / 6; }
  void eval(const float* x, const float* y, const float* z, size_t n, float* const* out) override {
    for (size_t start = 0; start < n; start += kLanes) {
      const size_t m = std::min(kLanes, n - start);
      for (size_t k = 0; k < outs_.size(); ++k) outs_[k] = out[k] + start;
      kernel_->fn()(x + start, y + start, z + start, m, outs_.data(), scratch_.data(), tape_, &call_leaf);
    }
  }

 private:
  const Tape* tape_;
  std::shared_ptr<const CompiledKernel> kernel_;
  std::vector<float> scratch_;
  std::vector<float*> outs_;
};

}  // namespace

std::unique_ptr<PointEvaluator> make_compiled_evaluator(const Tape& tape,
                                                        std::shared_ptr<const CompiledKernel> kernel) {
  return std::make_unique<CompiledEvaluator>(tape, std::move(kernel));
}

}  // namespace felt
