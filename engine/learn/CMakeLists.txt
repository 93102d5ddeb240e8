# engine/learn: weight learning (PLL, blocked PLL, discriminative PLL, CLL, voted perceptron).
# LBFGSpp is header-only (Debian liblbfgspp-dev); it has no CMake package there.
find_path(LBFGSPP_INCLUDE_DIR LBFGS.h PATH_SUFFIXES include REQUIRED)
add_library(ksmc_learn
  learn.cpp
  training.cpp
  pseudo_likelihood.cpp
  optimizer.cpp
  weighted_network.cpp
  discriminative.cpp
  perceptron.cpp
  learned_model.cpp
  probability_fit.cpp
)
ksmc_target_defaults(ksmc_learn)
ksmc_unity_build(ksmc_learn)
target_include_directories(ksmc_learn SYSTEM PRIVATE ${LBFGSPP_INCLUDE_DIR})
target_link_libraries(ksmc_learn PUBLIC ksmc_infer ksmc_ground ksmc_model PRIVATE Eigen3::Eigen fmt::fmt)
