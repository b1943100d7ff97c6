#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief A small seeded generator (xoshiro256**, seeded by splitmix64) whose streams are
 * the same on every platform and standard library, unlike std's distributions.
 */
class Random
{
public:
  explicit Random (std::uint64_t seed = 0) { setSeed (seed); }

  void
  setSeed (std::uint64_t seed)
  {
    for (auto& word : state_) {
      seed += 0x9e3779b97f4a7c15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      word = z ^ (z >> 31);
    }
  }

  std::uint64_t
  next ()
  {
    const std::uint64_t result = rotl (state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl (state_[3], 45);
    return result;
  }

  /** \brief Uniform in [0, 1) with 53 random bits. */
  double
  uniform ()
  {
    return double (next () >> 11) * 0x1.0p-53;
  }

  double
  uniform (double low, double high)
  {
    return low + (high - low) * uniform ();
  }

  /** \brief Uniform integer in [0, n), n > 0 (rejection sampling, no modulo bias). */
  std::uint64_t
  uniformIndex (std::uint64_t n)
  {
    const std::uint64_t limit = ~std::uint64_t (0) - (~std::uint64_t (0) % n);
    std::uint64_t value;
    do
      value = next ();
    while (value >= limit);
    return value % n;
  }

  /** \brief Standard normal (Box-Muller). */
  double
  normal ()
  {
    const double u1 = 1.0 - uniform ();  // in (0, 1]
    const double u2 = uniform ();
    return std::sqrt (-2.0 * std::log (u1)) * std::cos (6.283185307179586 * u2);
  }

  /** \brief A point uniform on the unit sphere: z uniform in [-1, 1], then the azimuth uniform
   * in [0, 2 pi) (Archimedes: equal heights of the sphere have equal areas).
   */
  std::array<double, 3>
  unitVector ()
  {
    const double z = uniform (-1.0, 1.0), azimuth = uniform (0.0, 6.283185307179586);
    const double planar = std::sqrt (std::max (0.0, 1.0 - z * z));
    return {planar * std::cos (azimuth), planar * std::sin (azimuth), z};
  }

  /** \brief k distinct indices of [0, n), k <= n, in random order (partial Fisher-Yates). */
  std::vector<int>
  sampleWithoutReplacement (int n, int k)
  {
    std::vector<int> pool (n);
    for (int i = 0; i < n; ++i)
      pool[i] = i;
    for (int i = 0; i < k; ++i)
      std::swap (pool[i], pool[i + int (uniformIndex (std::uint64_t (n - i)))]);
    pool.resize (k);
    return pool;
  }

  /** \brief The full generator state, for checkpoints. */
  const std::uint64_t*
  getState () const
  {
    return state_;
  }
  void
  setState (const std::uint64_t state[4])
  {
    for (int i = 0; i < 4; ++i)
      state_[i] = state[i];
  }

private:
  static std::uint64_t
  rotl (std::uint64_t x, int k)
  {
    return (x << k) | (x >> (64 - k));
  }

  std::uint64_t state_[4];
};

}  // namespace symmatch
}  // namespace pcl
