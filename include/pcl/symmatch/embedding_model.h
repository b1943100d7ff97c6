#pragma once

#include <pcl/symmatch/nn/input_normalization.h>
#include <pcl/symmatch/nn/point_net.h>

#include <pcl/memory.h>

#include <cstdint>
#include <memory>
#include <utility>

namespace pcl {
namespace symmatch {

/** \brief Points of a cloud whose vote chooses its frame (FrameChoice::CHOOSE): on FAUST-R
 * training shapes, whole, cut, holed, resampled, mirrored and turned, 512 points chose the
 * turns that 1024 did (frame_vote_points), wrong for 7 of 655 inputs, where 256 chose 16
 * wrong and the distance to the reference 34 (doc/experiments.md, 2026-12-22).
 */
constexpr int frame_choice_points = 512;
/** \brief Points of a cloud that vote on its frame with FrameChoice::VOTE: with 256 the vote
 * chose wrong turns for other people's bodies (SCAPE-A 430.9 against 261.0 with 1024) and
 * for unevenly sampled ones (75.7 against 32.8) (doc/experiments.md, 2026-12-21).
 */
constexpr int frame_vote_points = 1024;
/** \brief For a model without a turned reference (format version 2), which chooses by the
 * distance to the reference instead of the vote: the points each turn is scored on, and when
 * the second best scores within frame_distance_margin of the best, the points the two are
 * scored again on, so that a close call costs more points but only then.
 */
constexpr int frame_distance_points = 128;
constexpr float frame_distance_margin = 1.5f;
constexpr int frame_distance_recount = 512;

/** \brief How a model that normalises into the principal frame turns a cloud.
 * \ingroup symmatch
 */
enum class FrameChoice
{
  /** of the principal frame's turns, the one whose points vote most for a frame the network
   * knows (EmbeddingModel::frameVote), on frame_choice_points points. A model without a
   * turned reference (format version 2) takes the turn whose embeddings lie nearest to the
   * reference (frameScore) instead. For a cloud in any rotation. */
  CHOOSE,
  /** the vote of CHOOSE on frame_vote_points points, for a descriptor about 1.6 times as
   * slow (doc/benchmarks.md); needs a turned reference (format version 3) */
  VOTE,
  /** the cloud's own axes, centred and scaled as in the principal frame: for clouds already
   * standing as the model's first training shape stood (for the FAUST models: y up, x
   * left/right, facing +z), when the principal axes are not to be trusted (a flat or
   * partial cloud) or the choice's cost is not to be paid */
  INPUT_AXES
};

/** \brief The seed of SubsetAveraging's random parts. */
constexpr std::uint64_t subset_averaging_seed = 0x5eed;

/** \brief Test-time averaging over random parts of a cloud (EmbeddingModel::embed). With
 * rounds > 0, each round splits the cloud at random into parts of about points points, embeds
 * every part as a cloud of its own, and each point's descriptor is the normalised mean of its
 * rounds' embeddings. The installed models were trained on clouds of 1000 points; on FAUST-R's
 * training pairs 8 rounds took the mean error of the default model from 21.4 to 19.5, while
 * unevenly sampled clouds of a few thousand points and other people's bodies got worse
 * (doc/benchmarks.md, "Test-time averaging"). The parts are drawn by a
 * fixed seed, so a cloud always gets the same descriptors; a cloud of fewer than 1.5 x points
 * points is one part, and is embedded once.
 * \ingroup symmatch
 */
struct SubsetAveraging
{
  /** \brief Rounds (0: none, the whole cloud embedded once). */
  int rounds = 0;
  /** \brief Points per part. */
  int points = 1000;
};

/** \brief A trained embedding: the network in single precision, the input normalisation it
 * was trained with and, for a model that normalises into the principal frame, the reference
 * embeddings its frames are chosen by. Inference is const and may run from several threads
 * at once.
 * \ingroup symmatch
 */
class EmbeddingModel
{
public:
  using Ptr = shared_ptr<EmbeddingModel>;
  using ConstPtr = shared_ptr<const EmbeddingModel>;

  explicit EmbeddingModel (const PointNetConfig& config = PointNetConfig (),
                           const InputNormalization& normalization = InputNormalization ())
  : network_ (config), normalization_ (normalization)
  {}

  /** \brief A model of this network (a model file's, which it takes without copying). */
  EmbeddingModel (PointNet<float> network, const InputNormalization& normalization)
  : network_ (std::move (network)), normalization_ (normalization)
  {}

  PointNet<float>&
  getNetwork ()
  {
    return network_;
  }
  const PointNet<float>&
  getNetwork () const
  {
    return network_;
  }

  const InputNormalization&
  getNormalization () const
  {
    return normalization_;
  }
  void
  setNormalization (const InputNormalization& normalization)
  {
    normalization_ = normalization;
  }

  /** \brief k, the size of one descriptor. */
  int
  getEmbeddingSize () const
  {
    return network_.getConfig ().embedding_size;
  }

  /** \brief The embeddings (r x k, rows of unit length) of points of training shapes in
   * their own frames, which a PRINCIPAL_FRAME model compares each candidate frame of a cloud
   * with (frameScore); empty for the other normalisations.
   */
  const Eigen::MatrixXf&
  getReference () const
  {
    return reference_;
  }
  void
  setReference (const Eigen::MatrixXf& reference)
  {
    reference_ = reference;
  }

  /** \brief The embeddings of the reference's points in each of the principal frame's other
   * turns, (principalFrameTurns ().size () - 1) r x k: what the network makes of training
   * shapes in frames it was not trained in. Empty for the other normalisations, and for a
   * model saved without them (format version 2), which cannot take FrameChoice::VOTE.
   */
  const Eigen::MatrixXf&
  getTurnedReference () const
  {
    return turned_reference_;
  }
  void
  setTurnedReference (const Eigen::MatrixXf& turned_reference)
  {
    turned_reference_ = turned_reference;
  }

  /** \brief How far embeddings (m x k) lie from the reference: the mean over their rows of
   * the squared distance to the nearest reference row. A frame the network knows from
   * training gives embeddings where training shapes have theirs; a turned or upside-down one
   * does not.
   */
  float
  frameScore (const Eigen::Ref<const Eigen::MatrixXf>& embeddings, int threads = 1) const;

  /** \brief The vote of embeddings (m x k) against a frame: the fraction of rows whose
   * nearest row among the reference and the turned reference is a turned one, lower being
   * more like a training frame. A cloud unlike any training shape (another person, a part of
   * a body) is far from the reference in every turn, but its points are still nearer to one
   * side than to the other. Needs a turned reference.
   */
  float
  frameVote (const Eigen::Ref<const Eigen::MatrixXf>& embeddings, int threads = 1) const;

  /** \brief Normalises one cloud (n x 3, any position, scale and, for PRINCIPAL_FRAME, any
   * rotation) and embeds it: n x k rows of unit length. For PRINCIPAL_FRAME the candidates of
   * the normalisation are scored as choice says (FrameChoice), each round on points drawn by
   * a fixed seed, so that a cloud always gets the same frame, and with all candidates in one
   * batch; of equal scores the earlier turn wins. With FrameChoice::INPUT_AXES the cloud
   * keeps its own axes instead (the other normalisations always do). Writes the transform
   * used to transform when given. Returns false (PCL_ERROR) on an empty, degenerate or
   * non-finite cloud, or a PRINCIPAL_FRAME model without a reference (for VOTE, without a
   * turned reference). With averaging (SubsetAveraging), the frame is chosen as without it,
   * and the cloud in that frame is embedded in parts; false (PCL_ERROR) for negative rounds
   * or fewer than one point per part.
   */
  bool
  embed (const Eigen::MatrixXf& points, Eigen::MatrixXf& embedding, int threads = 1,
         InputTransform* transform = nullptr, FrameChoice choice = FrameChoice::CHOOSE,
         const SubsetAveraging& averaging = SubsetAveraging ()) const;

private:
  /** \brief The network's embedding of a normalised cloud, averaged over random parts. */
  bool
  embedInParts (const Eigen::MatrixXf& cloud, const SubsetAveraging& averaging, Eigen::MatrixXf& embedding,
                int threads) const;

  PointNet<float> network_;
  InputNormalization normalization_;
  Eigen::MatrixXf reference_, turned_reference_;
};

}  // namespace symmatch
}  // namespace pcl
