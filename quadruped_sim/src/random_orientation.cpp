#include "quadruped_sim/random_orientation.h"

#include <cmath>

namespace quadruped_sim {

void randomOrientation(double quat[4], std::mt19937_64* rng) {
  // A 4-d standard Gaussian is isotropic, so its direction is uniform on S^3 (Haar on rotations).
  std::normal_distribution<double> normal(0.0, 1.0);
  double norm = 0.0;
  while (norm < 1e-12) {  // a (practically impossible) zero sample has no direction: draw again
    norm = 0.0;
    for (int i = 0; i < 4; ++i) {
      quat[i] = normal(*rng);
      norm += quat[i] * quat[i];
    }
  }
  norm = std::sqrt(norm);
  for (int i = 0; i < 4; ++i) quat[i] /= norm;
}

}  // namespace quadruped_sim
