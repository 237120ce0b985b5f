#!/usr/bin/env bash
# Compile latency of the two candidate compiled backends (issue 27), on a generated
# kernel shaped like a FELT tape: N straight-line instructions (the tape's op mix: add,
# sub, mul, min, max, abs, sqrt, select) inside a loop over a batch's lanes.
#   scripts/backend_latency.sh [N]      (default 1000)
# Prints the wall time of: g++ -O2 -shared (the "generate C++, dlopen" backend), clang
# -O2 -shared, and LLVM's JIT through lli on the same kernel as IR (what an ORC backend
# pays to compile, plus lli's start-up, measured alone on an empty module), and the
# time dlopen takes to load the shared object. Results: docs/benchmarks.md.
set -euo pipefail
N=${1:-1000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 - "$N" > "$work/kernel.cpp" <<'EOF'
import random, sys
n = int(sys.argv[1])
rng = random.Random(27)
print('#include <cmath>')
print('extern "C" void kernel(const float* x, const float* y, const float* z, unsigned n, float* out) {')
print('  for (unsigned i = 0; i < n; ++i) {')
print('    const float r0 = x[i], r1 = y[i], r2 = z[i];')
regs = 3
for k in range(n):
    a, b, c = (rng.randrange(regs) for _ in range(3))
    op = rng.choice(['+', '-', '*', 'min', 'max', 'abs', 'sqrt', 'sel', 'const'])
    if op in '+-*':
        e = f'r{a} {op} r{b}'
    elif op == 'min':
        e = f'(r{b} < r{a} ? r{b} : r{a})'
    elif op == 'max':
        e = f'(r{b} > r{a} ? r{b} : r{a})'
    elif op == 'abs':
        e = f'std::fabs(r{a})'
    elif op == 'sqrt':
        e = f'std::sqrt(std::fabs(r{a}))'
    elif op == 'sel':
        e = f'(r{a} >= 0 ? r{b} : r{c})'
    else:
        e = f'{rng.uniform(-2, 2):.6f}f'
    print(f'    const float r{regs} = {e};')
    regs += 1
print(f'    out[i] = r{regs - 1};')
print('  }')
print('}')
EOF
cat > "$work/load.cpp" <<'EOF'
#include <dlfcn.h>
#include <chrono>
#include <cstdio>
int main(int, char** argv) {
  const auto t0 = std::chrono::steady_clock::now();
  void* h = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  void* f = h ? dlsym(h, "kernel") : nullptr;
  const auto t1 = std::chrono::steady_clock::now();
  std::printf("dlopen + dlsym: %.2f ms%s\n", std::chrono::duration<double>(t1 - t0).count() * 1e3, f ? "" : " (failed)");
  return f ? 0 : 1;
}
EOF
flags="-O2 -ffp-contract=off -fno-math-errno -fPIC -shared"
seconds() { local t0 t1; t0=$(date +%s.%N); "$@" > /dev/null 2>&1; t1=$(date +%s.%N); echo "$t1 - $t0" | bc; }
echo "kernel of $N instructions"
echo "g++ $flags: $(seconds g++ $flags "$work/kernel.cpp" -o "$work/k_gcc.so") s"
echo "clang++ $flags: $(seconds clang++ $flags "$work/kernel.cpp" -o "$work/k_clang.so") s"
# LLVM's JIT: what an ORC backend would run after building IR from the tape (which is
# cheap): the -O2 pass pipeline on unoptimised IR (opt), then code generation (lli's
# JIT, start-up on an empty module subtracted). The C++ front end's own share is the
# time clang takes to emit that unoptimised IR.
clang++ -O0 -Xclang -disable-O0-optnone -ffp-contract=off -fno-math-errno -S -emit-llvm "$work/kernel.cpp" \
  -o "$work/kernel0.ll"
echo "clang++ front end alone (-O0 -emit-llvm): $(seconds clang++ -O0 -Xclang -disable-O0-optnone -S -emit-llvm \
  "$work/kernel.cpp" -o "$work/k.ll") s"
opt=$(command -v opt-14 || command -v opt || echo /usr/lib/llvm-14/bin/opt)
echo "LLVM -O2 passes (opt): $(seconds "$opt" -O2 -S "$work/kernel0.ll" -o "$work/kernel.ll") s"
cat >> "$work/kernel.ll" <<'EOF'
define i32 @main() {
  %b = alloca [128 x float]
  %p = getelementptr [128 x float], [128 x float]* %b, i32 0, i32 0
  call void @kernel(float* %p, float* %p, float* %p, i32 128, float* %p)
  ret i32 0
}
EOF
printf 'define i32 @main() {\n  ret i32 0\n}\n' > "$work/empty.ll"
lli=$(command -v lli-14 || command -v lli || echo /usr/lib/llvm-14/bin/lli)
jit=$(seconds "$lli" -O2 "$work/kernel.ll")
base=$(seconds "$lli" -O2 "$work/empty.ll")
echo "LLVM JIT code generation (lli -O2, minus its start-up of ${base} s): $(echo "$jit - $base" | bc) s"
g++ -O2 "$work/load.cpp" -o "$work/load" -ldl
"$work/load" "$work/k_gcc.so"
