#pragma once
// The processes of a data-parallel training run: MPI's under mpirun, else this one alone.

#include <pcl/symmatch/nn/layers.h>

#include <pcl/console/print.h>

#include <cstdlib>

#ifdef SYMMATCH_WITH_MPI
#include <mpi.h>
#endif

namespace pcl {
namespace symmatch {
namespace program {

/** \brief Under mpirun (Open MPI or a PMI launcher) the MPI processes; otherwise this
 * process alone, and MPI is never initialised, so single-process use needs no MPI runtime.
 */
class Processes
{
public:
  Processes (int& argc, char**& argv)
  {
    const bool launched = std::getenv ("OMPI_COMM_WORLD_SIZE") || std::getenv ("PMI_SIZE") || std::getenv ("PMIX_RANK");
#ifdef SYMMATCH_WITH_MPI
    if (launched) {
      int provided;
      // Only the main thread calls MPI, between the OpenMP regions.
      MPI_Init_thread (&argc, &argv, MPI_THREAD_FUNNELED, &provided);
      MPI_Comm_rank (MPI_COMM_WORLD, &rank_);
      MPI_Comm_size (MPI_COMM_WORLD, &size_);
      mpi_ = true;
    }
#else
    (void)argc;
    (void)argv;
    unsupported_ = launched;
#endif
  }

  ~Processes ()
  {
#ifdef SYMMATCH_WITH_MPI
    if (mpi_)
      MPI_Finalize ();
#endif
  }

  Processes (const Processes&) = delete;
  Processes&
  operator= (const Processes&) = delete;

  /** \brief True when started by mpirun but built without MPI. */
  bool
  isUnsupported () const
  {
    return unsupported_;
  }

  int
  getRank () const
  {
    return rank_;
  }

  int
  getSize () const
  {
    return size_;
  }

  /** \brief The process that reads and writes files and prints. */
  bool
  isMain () const
  {
    return rank_ == 0;
  }

  /** \brief Sums over the processes, in place (MPI_Allreduce). */
  BatchReducer<float>
  getReducer () const
  {
#ifdef SYMMATCH_WITH_MPI
    return [] (float* values, std::size_t count) {
      MPI_Allreduce (MPI_IN_PLACE, values, int (count), MPI_FLOAT, MPI_SUM, MPI_COMM_WORLD);
    };
#else
    return {};
#endif
  }

  /** \brief The bitwise or of every process's flags, the same on all of them: so that all
   * stop at the same iteration, whichever received the signal.
   */
  int
  agree (int flags) const
  {
#ifdef SYMMATCH_WITH_MPI
    if (mpi_)
      MPI_Allreduce (MPI_IN_PLACE, &flags, 1, MPI_INT, MPI_BOR, MPI_COMM_WORLD);
#endif
    return flags;
  }

  /** \brief After an error in one process: the exit code, having stopped the others, which
   * would otherwise wait for it forever.
   */
  int
  fail () const
  {
#ifdef SYMMATCH_WITH_MPI
    if (mpi_ && size_ > 1)
      MPI_Abort (MPI_COMM_WORLD, 1);
#endif
    return 1;
  }

private:
  int rank_ = 0, size_ = 1;
  bool mpi_ = false, unsupported_ = false;
};

}  // namespace program
}  // namespace symmatch
}  // namespace pcl
