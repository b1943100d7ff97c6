#include "training/impl/training_step.hpp"

namespace pcl {
namespace symmatch {

bool
parseObjective (const std::string& name, Objective& objective)
{
  for (Objective o : {Objective::NN, Objective::NN_NNSYM, Objective::SUP, Objective::UNSUP})
    if (name == objectiveName (o)) {
      objective = o;
      return true;
    }
  return false;
}

const char*
objectiveName (Objective objective)
{
  switch (objective) {
  case Objective::NN:
    return "nn";
  case Objective::NN_NNSYM:
    return "nn_nnsym";
  case Objective::SUP:
    return "sup";
  case Objective::UNSUP:
    return "unsup";
  }
  return "unknown";
}

bool
parseMatchLoss (const std::string& name, MatchLoss& loss)
{
  for (MatchLoss l : {MatchLoss::POSITION, MatchLoss::LIKELIHOOD})
    if (name == matchLossName (l)) {
      loss = l;
      return true;
    }
  return false;
}

const char*
matchLossName (MatchLoss loss)
{
  switch (loss) {
  case MatchLoss::POSITION:
    return "position";
  case MatchLoss::LIKELIHOOD:
    return "likelihood";
  }
  return "unknown";
}

double
defaultGamma (Objective objective)
{
  switch (objective) {
  case Objective::NN:
    return 0.0;
  case Objective::UNSUP:
    return 0.2;
  case Objective::NN_NNSYM:
  case Objective::SUP:
    return 1.0;
  }
  return 0.0;
}

template class TrainingStep<float>;
template class TrainingStep<double>;

}  // namespace symmatch
}  // namespace pcl
