# The report's figures: legible at page width, σ_int scales from 0, the normalising stress stated,
# no issue numbers (tests/report/test_report_figures.py; synthetic inputs, a few seconds).
add_test(NAME report_figures
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_report_figures.py)
set_tests_properties(report_figures PROPERTIES LABELS "report" TIMEOUT 120)
