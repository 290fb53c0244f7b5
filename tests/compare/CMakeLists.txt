# The MCA–FE comparison library (pipelines/compare/) on small synthetic fields and curves whose
# answers are known in closed form.
cermet_add_gtest(test_compare_unit
  SOURCES test_plastic_zone.cpp test_curves.cpp test_checks.cpp
  LIBS cermet_compare
  LABELS unit compare)
