#pragma once
// Deterministic random numbers for the simulator: same seed, same output, bit for bit.
//
// std::mt19937_64's output sequence is fixed by the C++ standard ([rand.predef]: the 10000th value
// of a default-constructed engine is 9981545732273789042), but std::normal_distribution and the
// other distributions are not: libstdc++, libc++ and MSVC each use their own algorithm, so the same
// seed gives different noise on different toolchains. The normal variates are therefore made here
// with the Box-Muller transform (Box & Muller, Ann. Math. Stat. 29, 1958) from uniforms built from
// the engine's raw bits. What remains platform-dependent is only the last-ulp rounding of
// std::log/std::cos/std::sin in the C library.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>

namespace dkf::sim {

/// SplitMix64 finaliser (Steele, Lea & Flood, OOPSLA 2014): decorrelates nearby seeds, so that seed
/// 1 and seed 2, or one seed's independent streams, give unrelated engine states.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Named independent streams: switching one error term on or off does not change the noise of the
/// others.
enum class Stream : std::uint64_t {
  kGyroWhite = 1,
  kAccelWhite,
  kGyroGaussMarkov,
  kAccelGaussMarkov,
  kGyroRateRandomWalk,
  kAccelRateRandomWalk,
  kGyroFlicker,
  kAccelFlicker,
  kTurnOn,  ///< constant bias, scale factor, misalignment (drawn once per run)
  kThermal,
  kGnss,
  kInitialError,
  kGnssCorrelated,
  kUser = 1000,  ///< tests and tools derive their own streams from here
};

class Rng {
 public:
  Rng(std::uint64_t seed, Stream stream)
      : engine_(splitmix64(splitmix64(seed) ^ static_cast<std::uint64_t>(stream))) {}
  Rng(std::uint64_t seed, std::uint64_t stream) : Rng(seed, static_cast<Stream>(stream)) {}

  /// Uniform on the open interval (0, 1): 53 random bits, offset by half a step so 0 never occurs.
  double uniform() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }

  /// Standard normal (Box-Muller; the second variate of each pair is kept for the next call).
  double normal() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    const double phi = 2.0 * M_PI * uniform();
    spare_ = r * std::sin(phi);
    have_spare_ = true;
    return r * std::cos(phi);
  }

  Eigen::Vector3d normal3() {
    const double x = normal(), y = normal(), z = normal();
    return {x, y, z};
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

}  // namespace dkf::sim
