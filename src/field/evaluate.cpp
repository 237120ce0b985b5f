// Point probes and parallel evaluation of point sets.
#include "field/evaluate.h"

#include "field/eval_batch.h"
#include "util/error.h"
#include "util/parallel.h"

namespace felt {

FieldValue evaluate(const Field& f, const Vec3& p) {
  const Tape prog = compile({f});
  const auto ev = make_point_evaluator(prog);
  FieldValue r;
  r.type = f.type();
  float* outs[9];
  for (size_t k = 0; k < prog.output_count(); ++k) outs[k] = &r.v[k];
  ev->eval(&p.x, &p.y, &p.z, 1, outs);
  return r;
}

namespace {

constexpr int64_t kChunk = BatchEvaluator::kLanes * 8;

// Runs the program over fixed chunks of n points on all cores: load(start, m, xs, ys,
// zs) fills a chunk's coordinates, store(start, m, outs) takes its results (outs[k] the
// m values of output k).
template <class Load, class Store>
void evaluate_chunks(const Tape& program, size_t n, Load&& load, Store&& store) {
  FELT_ASSERT(program.output_count() <= 9);  // one field: a scalar, vector or matrix
  PerThread<std::unique_ptr<PointEvaluator>> evaluators([&] { return make_point_evaluator(program, double(n)); });
  for_each_batch(int64_t(n), kChunk, evaluators, [&](std::unique_ptr<PointEvaluator>& ev, int64_t begin, int64_t end) {
    float xs[kChunk], ys[kChunk], zs[kChunk];
    const size_t start = size_t(begin), m = size_t(end - begin);
    load(start, m, xs, ys, zs);
    store(start, m, [&](float* const* outs) { ev->eval(xs, ys, zs, m, outs); });
  });
}

}  // namespace

std::vector<float> evaluate_points(const Tape& program, const std::vector<Vec3>& points) {
  const size_t n = points.size(), nout = program.output_count();
  std::vector<float> result(n * nout);
  evaluate_chunks(
      program, n,
      [&](size_t start, size_t m, float* xs, float* ys, float* zs) {
        for (size_t i = 0; i < m; ++i) {
          xs[i] = points[start + i].x;
          ys[i] = points[start + i].y;
          zs[i] = points[start + i].z;
        }
      },
      [&](size_t start, size_t, auto&& run) {
        float* outs[9];
        for (size_t k = 0; k < nout; ++k) outs[k] = result.data() + k * n + start;
        run(outs);
      });
  return result;
}

void evaluate_points(const Tape& program, const float* xyz, size_t n, float* out) {
  const size_t nout = program.output_count();
  evaluate_chunks(
      program, n,
      [&](size_t start, size_t m, float* xs, float* ys, float* zs) {
        const float* p = xyz + 3 * start;
        for (size_t i = 0; i < m; ++i) {
          xs[i] = p[3 * i];
          ys[i] = p[3 * i + 1];
          zs[i] = p[3 * i + 2];
        }
      },
      [&](size_t start, size_t m, auto&& run) {
        if (nout == 1) {  // already point-major
          float* outs[1] = {out + start};
          run(outs);
          return;
        }
        float values[9][kChunk];
        float* outs[9];
        for (size_t k = 0; k < nout; ++k) outs[k] = values[k];
        run(outs);
        float* o = out + start * nout;
        for (size_t i = 0; i < m; ++i)
          for (size_t k = 0; k < nout; ++k) o[i * nout + k] = values[k][i];
      });
}

}  // namespace felt
