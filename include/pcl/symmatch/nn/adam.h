#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief The Adam optimiser over a flat parameter vector, with PyTorch's update rule
 * (bias corrections applied to the step size and to sqrt(v) before eps is added).
 * \ingroup symmatch
 */
template <typename Scalar>
class Adam
{
public:
  struct Options
  {
    double learning_rate = 1e-4;
    double beta1 = 0.9;
    double beta2 = 0.999;
    double eps = 1e-8;
  };

  Adam (std::size_t size, const Options& options) : options_ (options), m_ (size, Scalar (0)), v_ (size, Scalar (0)) {}

  /** \brief One update of parameters from gradients (both of the size given at construction). */
  void
  step (std::vector<Scalar>& parameters, const std::vector<Scalar>& gradients)
  {
    ++step_;
    const double correction1 = 1.0 - std::pow (options_.beta1, double (step_));
    const double correction2 = 1.0 - std::pow (options_.beta2, double (step_));
    const Scalar step_size = Scalar (options_.learning_rate / correction1);
    const Scalar inv_sqrt_correction2 = Scalar (1.0 / std::sqrt (correction2));
    const Scalar b1 = Scalar (options_.beta1), b2 = Scalar (options_.beta2), eps = Scalar (options_.eps);
    for (std::size_t i = 0; i < parameters.size (); ++i) {
      const Scalar g = gradients[i];
      m_[i] = b1 * m_[i] + (Scalar (1) - b1) * g;
      v_[i] = b2 * v_[i] + (Scalar (1) - b2) * g * g;
      parameters[i] -= step_size * m_[i] / (std::sqrt (v_[i]) * inv_sqrt_correction2 + eps);
    }
  }

  const Options&
  getOptions () const
  {
    return options_;
  }
  void
  setLearningRate (double learning_rate)
  {
    options_.learning_rate = learning_rate;
  }

  /** \brief Optimiser state (for checkpoints): steps taken and both moment estimates. */
  std::uint64_t
  getStep () const
  {
    return step_;
  }
  std::vector<Scalar>&
  getFirstMoment ()
  {
    return m_;
  }
  const std::vector<Scalar>&
  getFirstMoment () const
  {
    return m_;
  }
  std::vector<Scalar>&
  getSecondMoment ()
  {
    return v_;
  }
  const std::vector<Scalar>&
  getSecondMoment () const
  {
    return v_;
  }
  void
  setStep (std::uint64_t step)
  {
    step_ = step;
  }

private:
  Options options_;
  std::vector<Scalar> m_, v_;
  std::uint64_t step_ = 0;
};

}  // namespace symmatch
}  // namespace pcl
