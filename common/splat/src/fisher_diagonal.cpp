#include "agdds/splat/fisher_diagonal.hpp"

#include <stdexcept>
#include <string>

namespace agdds::splat {

void FisherAccumulator::reset(int gaussian_count) {
  if (gaussian_count < 0) throw std::invalid_argument("FisherAccumulator: negative Gaussian count");
  total_.set_zero(gaussian_count);
  view_count_ = 0;
}

void FisherAccumulator::add_view(const FisherDiagonal& h_view) {
  if (h_view.size() != total_.size())
    throw std::invalid_argument("FisherAccumulator::add_view: view has " + std::to_string(h_view.size()) +
                                " Gaussians, accumulator " + std::to_string(total_.size()));
  total_.means += h_view.means;
  ++view_count_;
}

}  // namespace agdds::splat
