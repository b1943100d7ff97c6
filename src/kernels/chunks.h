#pragma once

// Internal to the kernels library: the element-wise passes walk their vectors in chunks of one
// vector register, so that their bits do not depend on where the memory lies.

#include <Eigen/Core>

#include <type_traits>

namespace pcl {
namespace symmatch {
namespace chunks {

/** \brief Entries per chunk: one 64-byte register (AVX-512), or four of the baseline's. */
template <typename Scalar>
constexpr int kLanes = 64 / int (sizeof (Scalar));

template <typename Scalar>
using Chunk = Eigen::Array<Scalar, kLanes<Scalar>, 1>;

/** \brief A chunk of memory at any address, read-only when Pointer is const. */
template <typename Pointer>
using ChunkMap = Eigen::Map<std::conditional_t<std::is_const<std::remove_pointer_t<Pointer>>::value,
                                               const Chunk<std::remove_const_t<std::remove_pointer_t<Pointer>>>,
                                               Chunk<std::remove_pointer_t<Pointer>>>>;

/** \brief Calls f (chunk of a, chunk of b) on consecutive chunks of the n entries of a and b;
 * the last, partial chunk is a copy padded with pad_a and pad_b, of which only the entries
 * are written back (where a or b is writable).
 *
 * Eigen would walk a vector of unknown address with scalar steps up to the first aligned one,
 * and a vectorised sum would then add in an order, and an exp round in a way, that moves
 * with the address: memory from the allocator differs between runs, and so would the bits.
 * Here every entry takes the same vector code, by its position alone.
 */
template <typename A, typename B, typename F>
void
forChunks (A a, B b, Eigen::Index n, std::remove_pointer_t<A> pad_a, std::remove_pointer_t<B> pad_b, F f)
{
  using ScalarA = std::remove_const_t<std::remove_pointer_t<A>>;
  using ScalarB = std::remove_const_t<std::remove_pointer_t<B>>;
  constexpr int w = kLanes<ScalarA>;
  static_assert (kLanes<ScalarB> == w, "a and b hold the same scalar");
  const Eigen::Index full = n / w * w;
  for (Eigen::Index i = 0; i < full; i += w) {
    ChunkMap<A> ca (a + i);
    ChunkMap<B> cb (b + i);
    f (ca, cb);
  }
  if (full == n)
    return;
  const Eigen::Index tail = n - full;
  Chunk<ScalarA> ta = Chunk<ScalarA>::Constant (pad_a);
  Chunk<ScalarB> tb = Chunk<ScalarB>::Constant (pad_b);
  for (Eigen::Index i = 0; i < tail; ++i) {
    ta[i] = a[full + i];
    tb[i] = b[full + i];
  }
  ChunkMap<A> ca (ta.data ());
  ChunkMap<B> cb (tb.data ());
  f (ca, cb);
  for (Eigen::Index i = 0; i < tail; ++i) {
    if constexpr (!std::is_const<std::remove_pointer_t<A>>::value)
      a[full + i] = ta[i];
    if constexpr (!std::is_const<std::remove_pointer_t<B>>::value)
      b[full + i] = tb[i];
  }
}

/** \brief forChunks over one vector. */
template <typename A, typename F>
void
forChunks (A a, Eigen::Index n, std::remove_pointer_t<A> pad, F f)
{
  // The second vector is a read-only view of the first, so that the tail is written back once.
  using Scalar = std::remove_const_t<std::remove_pointer_t<A>>;
  forChunks (a, static_cast<const Scalar*> (a), n, pad, pad, [&f] (auto& ca, auto&) { f (ca); });
}

}  // namespace chunks
}  // namespace symmatch
}  // namespace pcl
