// Peak memory and time of inference on a large cloud: a synthetic figure of N points (default
// one million) embedded by pcl::EmbeddingEstimation with the default model. Peak resident
// memory is per process, so compare chunk sizes in separate runs:
//   bench_memory [points] [chunk (default: the network's)] [threads (default: all)]
#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/embedding_estimation.h>
#include <pcl/symmatch/model_file.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <sys/resource.h>

namespace {

double
peakMegabytes ()
{
  rusage usage{};
  getrusage (RUSAGE_SELF, &usage);
  return double (usage.ru_maxrss) / 1024.0;  // ru_maxrss is in kB on Linux
}

long long
argument (int argc, char** argv, int index, long long fallback)
{
  if (argc <= index)
    return fallback;
  char* end = nullptr;
  const long long value = std::strtoll (argv[index], &end, 10);
  if (*end != '\0' || value < 0) {
    std::fprintf (stderr, "bench_memory: '%s' is not a count\n", argv[index]);
    std::exit (1);
  }
  return value;
}

}  // namespace

int
main (int argc, char** argv)
{
  using namespace pcl::symmatch;
  const long long points = argument (argc, argv, 1, 1000000), chunk = argument (argc, argv, 2, 0),
                  threads = argument (argc, argv, 3, 0);
  std::string error;
  const EmbeddingModel::Ptr model = loadModel (getDefaultModelPath (), error);
  if (!model) {
    std::fprintf (stderr, "bench_memory: %s\n", error.c_str ());
    return 1;
  }
  if (chunk > 0)
    model->getNetwork ().setInferenceChunk (std::size_t (chunk));
  const auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  SyntheticFigure (FigureProportions (), std::size_t (points), 1).computeCloud (FigurePose (), *cloud);
  const double before = peakMegabytes ();

  EmbeddingEstimation<pcl::PointXYZ, pcl::SymmatchSignature20> estimation;
  estimation.setModel (model);
  estimation.setNumberOfThreads (unsigned (threads));
  estimation.setInputCloud (cloud);
  pcl::PointCloud<pcl::SymmatchSignature20> descriptors;
  const auto start = std::chrono::steady_clock::now ();
  estimation.compute (descriptors);
  const double seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - start).count ();
  if (descriptors.size () != cloud->size () || !descriptors.is_dense) {
    std::fprintf (stderr, "bench_memory: the embedding failed\n");
    return 1;
  }
  std::printf ("%lld points, chunk %zu: %.1f s; peak resident memory %.0f MB before embedding (cloud and model), "
               "%.0f MB after\n",
               points, model->getNetwork ().getInferenceChunk (), seconds, before, peakMegabytes ());
  return 0;
}
