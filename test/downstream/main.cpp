// Downstream smoke test: embed a generated helix with the installed library.
#include <pcl/symmatch/embedding_model.h>

#include <cmath>
#include <cstdio>

int
main ()
{
  const int n = 100;
  Eigen::MatrixXf points (n, 3);
  for (int i = 0; i < n; ++i) {
    const float t = 0.2f * float (i);
    points.row (i) << std::cos (t), std::sin (t), 0.05f * t;
  }

  const pcl::symmatch::EmbeddingModel model;
  Eigen::MatrixXf embedding;
  if (!model.embed (points, embedding)) {
    std::fprintf (stderr, "embed() failed\n");
    return 1;
  }
  if (embedding.rows () != n || embedding.cols () != model.getEmbeddingSize ()) {
    std::fprintf (stderr, "embedding is %ld x %ld, expected %d x %d\n", long (embedding.rows ()),
                  long (embedding.cols ()), n, model.getEmbeddingSize ());
    return 1;
  }
  for (int i = 0; i < n; ++i) {
    const float norm = embedding.row (i).norm ();
    if (!(std::abs (norm - 1.0f) < 1e-4f)) {  // also catches NaN
      std::fprintf (stderr, "row %d has norm %g\n", i, double (norm));
      return 1;
    }
  }
  std::printf ("consumer: %d x %d embedding, all rows unit length\n", n, model.getEmbeddingSize ());
  return 0;
}
