# Helpers shared by the tests (ptv_cli.hpp, tiers.hpp) and the test of the
# two-tier helper itself: each tier breaks when it should.
ptv_add_test(test_tiers SOURCES test_tiers.cpp LIBS GTest::gtest LABELS unit TIMEOUT 30)
