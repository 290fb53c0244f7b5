// GoogleTest main for the FE tests: deal.II's distributed mesh needs MPI (one rank here).
#include <gtest/gtest.h>

#include "cermet/fe/fe_run.hpp"

int main(int argc, char** argv) {
  cermet::fe::ParallelSession session(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
