#pragma once
// Threads standing in for the processes of a data-parallel run, for tests without MPI.

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <vector>

namespace pcl {
namespace symmatch {
namespace test {

/** \brief Sums between threads that stand for the processes of a data-parallel run, the
 * way MPI_Allreduce sums between processes: each party gets the total of all parties.
 */
template <typename Scalar>
class ThreadSum
{
public:
  explicit ThreadSum (int parties) : buffers_ (std::size_t (parties)) {}

  void
  sum (int party, Scalar* values, std::size_t count)
  {
    buffers_[std::size_t (party)] = values;
    wait ();
    // Added in party order by everyone, so that all parties get the same bits.
    std::vector<Scalar> ordered (count, Scalar (0));
    for (const Scalar* buffer : buffers_)
      for (std::size_t i = 0; i < count; ++i)
        ordered[i] += buffer[i];
    wait ();
    std::copy (ordered.begin (), ordered.end (), values);
    wait ();
  }

private:
  void
  wait ()
  {
    std::unique_lock<std::mutex> lock (mutex_);
    const int generation = generation_;
    if (++arrived_ == int (buffers_.size ())) {
      arrived_ = 0;
      ++generation_;
      condition_.notify_all ();
    }
    else
      condition_.wait (lock, [&] { return generation_ != generation; });
  }

  std::vector<Scalar*> buffers_;
  std::mutex mutex_;
  std::condition_variable condition_;
  int arrived_ = 0, generation_ = 0;
};

}  // namespace test
}  // namespace symmatch
}  // namespace pcl
