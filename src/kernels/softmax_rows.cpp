#include "kernels/softmax_rows.h"

#include "kernels/chunks.h"

#include <limits>

namespace pcl {
namespace symmatch {

namespace {

using chunks::Chunk;
using chunks::forChunks;

template <typename Scalar>
void
forward (Scalar* s, Eigen::Index rows, Eigen::Index cols, Eigen::Index ld, int threads)
{
  constexpr Scalar kLowest = -std::numeric_limits<Scalar>::infinity ();  // exp gives 0
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index i = 0; i < rows; ++i) {
    Scalar* row = s + i * ld;
    Chunk<Scalar> top = Chunk<Scalar>::Constant (kLowest), sum = Chunk<Scalar>::Zero ();
    forChunks (row, cols, kLowest, [&] (auto& c) { top = top.max (c); });
    const Scalar max = top.maxCoeff ();
    forChunks (row, cols, kLowest, [&] (auto& c) {
      c = (c - max).exp ();
      sum += c;
    });
    const Scalar total = sum.sum ();
    forChunks (row, cols, Scalar (0), [&] (auto& c) { c /= total; });
  }
}

template <typename Scalar>
void
backward (const Scalar* s, Scalar* ds, Eigen::Index rows, Eigen::Index cols, Eigen::Index ld, Scalar scale, int threads)
{
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index i = 0; i < rows; ++i) {
    Chunk<Scalar> products = Chunk<Scalar>::Zero ();
    forChunks (ds + i * ld, s + i * ld, cols, Scalar (0), Scalar (0), [&] (auto& d, auto& p) { products += d * p; });
    const Scalar dot = products.sum ();
    forChunks (ds + i * ld, s + i * ld, cols, Scalar (0), Scalar (0),
               [&] (auto& d, auto& p) { d = scale * (p * (d - dot)); });
  }
}

}  // namespace

void
softmaxRows (float* s, Eigen::Index rows, Eigen::Index cols, Eigen::Index ld, int threads)
{
  forward (s, rows, cols, ld, threads);
}

void
softmaxRows (double* s, Eigen::Index rows, Eigen::Index cols, Eigen::Index ld, int threads)
{
  forward (s, rows, cols, ld, threads);
}

void
softmaxRowsBackward (const float* s, float* ds, Eigen::Index rows, Eigen::Index cols, Eigen::Index ld, float scale,
                     int threads)
{
  backward (s, ds, rows, cols, ld, scale, threads);
}

void
softmaxRowsBackward (const double* s, double* ds, Eigen::Index rows, Eigen::Index cols, Eigen::Index ld, double scale,
                     int threads)
{
  backward (s, ds, rows, cols, ld, scale, threads);
}

}  // namespace symmatch
}  // namespace pcl
