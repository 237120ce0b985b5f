// The compiled backend (docs/engine.md#the-compiled-backend): a tape lowered to C++,
// compiled by the system's compiler into a shared object and loaded, each run of
// arithmetic between two leaves fused into one loop over a batch's lanes (values in
// machine registers, no dispatch), leaves called back through the interface they
// always use. Compiled once per tape and cached on disk by a hash of the source, the
// compiler and its flags, so a farm compiles a tape once and every node loads it.
//
// The bit-identity contract: every instruction is the function field/scalar_ops.h
// defines (the kernel compiles that very file, embedded), in the tape's order, with
// -ffp-contract=off (no fused multiply-adds) and no fast-math; transcendentals are the
// process's libm, as for the interpreter. So a compiled kernel gives the interpreter's
// bits — except which NaN a NaN result is: where both operands of a + b are NaN, the
// machine returns the first operand's, and for commutative ops the compiler picks the
// order (the random-graph fuzzer saw -nan against nan at NaN inputs). Every NaN is
// still NaN where the interpreter's is. Tests: Compiled.*, felt_graph_fuzz --compiled.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "field/evaluator.h"
#include "field/tape.h"

namespace felt {

class CompiledKernel;

// The kernel of `tape`, compiled or loaded from the cache; null when no compiler is
// found or compiling fails (`why` then says what happened; the interpreter serves).
// Thread-safe: concurrent callers and concurrent processes may ask for the same tape.
std::shared_ptr<const CompiledKernel> compile_kernel(const Tape& tape, std::string* why = nullptr);

// The C++ source compile_kernel compiles, for reading and for tests.
std::string kernel_source(const Tape& tape);

// A thread's evaluator of a compiled kernel; the tape and kernel must outlive it.
std::unique_ptr<PointEvaluator> make_compiled_evaluator(const Tape& tape, std::shared_ptr<const CompiledKernel> kernel);

// Where kernels are cached: $FELT_KERNEL_CACHE, else $XDG_CACHE_HOME/felt/kernels, else
// ~/.cache/felt/kernels.
std::string kernel_cache_directory();

namespace detail {
// Forgets the kernels this process has loaded, so the next compile_kernel reads the
// disk cache again (tests of the cache).
void forget_loaded_kernels();
}  // namespace detail

}  // namespace felt
