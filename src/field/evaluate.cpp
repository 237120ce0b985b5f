// Point probes and parallel evaluation of point sets.
#include "field/evaluate.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "field/eval_batch.h"

namespace felt {

FieldValue evaluate(const Field& f, const Vec3& p) {
  const Program prog = compile({f});
  BatchEvaluator ev(prog);
  FieldValue r;
  r.type = f.type();
  float* outs[9];
  for (size_t k = 0; k < prog.output_count(); ++k) outs[k] = &r.v[k];
  ev.eval(&p.x, &p.y, &p.z, 1, outs);
  return r;
}

std::vector<float> evaluate_points(const Program& program, const std::vector<Vec3>& points) {
  const size_t n = points.size(), nout = program.output_count();
  std::vector<float> result(n * nout);
  constexpr size_t kChunk = BatchEvaluator::kLanes * 8;
  tbb::enumerable_thread_specific<BatchEvaluator> evaluators([&] { return BatchEvaluator(program); });
  tbb::parallel_for(tbb::blocked_range<size_t>(0, (n + kChunk - 1) / kChunk), [&](const auto& range) {
    BatchEvaluator& ev = evaluators.local();
    std::vector<float> xs(kChunk), ys(kChunk), zs(kChunk);
    std::vector<float*> outs(nout);
    for (size_t c = range.begin(); c != range.end(); ++c) {
      const size_t start = c * kChunk, m = std::min(kChunk, n - start);
      for (size_t i = 0; i < m; ++i) {
        xs[i] = points[start + i].x;
        ys[i] = points[start + i].y;
        zs[i] = points[start + i].z;
      }
      for (size_t k = 0; k < nout; ++k) outs[k] = result.data() + k * n + start;
      ev.eval(xs.data(), ys.data(), zs.data(), m, outs.data());
    }
  });
  return result;
}

}  // namespace felt
