// Downstream smoke test: embed a generated helix with the installed library, find the
// installed default models, and load every model the package installs beside them.
#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/embedding_model.h>
#include <pcl/symmatch/model_file.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace {

/** \brief True when path is the installed model called name (not the source tree's). */
bool
isInstalledModel (const std::string& path, const std::string& name)
{
  const std::string suffix = "/share/pcl_symmatch/models/" + name;
  if (path.size () >= suffix.size () && path.compare (path.size () - suffix.size (), suffix.size (), suffix) == 0)
    return true;
  std::fprintf (stderr, "model path '%s' is not the installed %s\n", path.c_str (), name.c_str ());
  return false;
}

}  // namespace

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
  const std::string default_path = pcl::symmatch::getDefaultModelPath ();
  if (!isInstalledModel (default_path, "default.model") ||
      !isInstalledModel (pcl::symmatch::getDefaultSymmetryModelPath (), "symmetry.model"))
    return 1;
  const std::string model_dir = default_path.substr (0, default_path.rfind ('/') + 1);
  for (const char* name :
       {"default.model", "symmetry.model", "faust_r_sup.model", "faust_r_sup_mirror.model", "faust_r_unsup.model",
        "faust_r_unsup_likelihood_mirror_nearest.model", "scape_a_nn_rot.model",
        "faust_r_scape_a_nn_likelihood_mirror_nearest_principal_partial_local_turn.model"}) {
    std::string error;
    if (!pcl::symmatch::loadModel (model_dir + name, error)) {
      std::fprintf (stderr, "installed model does not load: %s\n", error.c_str ());
      return 1;
    }
  }
  std::printf ("consumer: %d x %d embedding, all rows unit length; all eight installed models load\n", n,
               model.getEmbeddingSize ());
  return 0;
}
