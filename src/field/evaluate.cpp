// Point probes and parallel evaluation of point sets.
#include "field/evaluate.h"

#include "field/eval_batch.h"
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

std::vector<float> evaluate_points(const Tape& program, const std::vector<Vec3>& points) {
  const size_t n = points.size(), nout = program.output_count();
  std::vector<float> result(n * nout);
  constexpr int64_t kChunk = BatchEvaluator::kLanes * 8;
  PerThread<std::unique_ptr<PointEvaluator>> evaluators([&] { return make_point_evaluator(program); });
  for_each_batch(int64_t(n), kChunk, evaluators, [&](std::unique_ptr<PointEvaluator>& ev, int64_t begin, int64_t end) {
    float xs[kChunk], ys[kChunk], zs[kChunk];
    std::vector<float*> outs(nout);
    const size_t start = size_t(begin), m = size_t(end - begin);
    for (size_t i = 0; i < m; ++i) {
      xs[i] = points[start + i].x;
      ys[i] = points[start + i].y;
      zs[i] = points[start + i].z;
    }
    for (size_t k = 0; k < nout; ++k) outs[k] = result.data() + k * n + start;
    ev->eval(xs, ys, zs, m, outs.data());
  });
  return result;
}

}  // namespace felt
