# The HTML report of `seqsync demo` opened in headless Chromium (check_report.py): activation
# charts, the success-rate table and inline PNG pictures present; no script errors, broken images
# or fetched resources; a non-blank screenshot. Skipped when Chromium is not installed (fails when
# CI=true).
add_test(NAME ReportTest.RendersInChromium
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_report_test.sh $<TARGET_FILE:seqsync> ${seqsync_sanitized})
# The demo renders its pictures with OSMesa, which leaks inside Mesa (see tests/sim/lsan.supp):
# matters under SEQSYNC_SANITIZE only.
set_tests_properties(ReportTest.RendersInChromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS report
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/sim/lsan.supp")
# `seqsync view` of a box run, driven in headless Chromium (check_view.py): play, scrub, the 3D
# canvas drawn and changing between two times, no script errors, nothing fetched. Under the
# sanitizers only its seqsync part runs (the browser part runs no seqsync code).
add_test(NAME ViewTest.ReplaysInChromium
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_view_test.sh $<TARGET_FILE:seqsync> ${seqsync_sanitized})
set_tests_properties(ViewTest.ReplaysInChromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS report)
