soro_add_test(view_tests test_view.cpp)

# The page in headless Chromium (test_browser.py, Debian's /usr/bin/chromium, python3-numpy,
# python3-pil): a few seconds. Skipped (exit 77) without chromium; not in the checking build,
# where it would only re-test the browser.
if(NOT SORO_SANITIZE)
  add_test(NAME view.browser
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_browser.py $<TARGET_FILE:soro_app> ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/test-output/view_browser)
  set_tests_properties(view.browser PROPERTIES SKIP_RETURN_CODE 77 LABELS browser TIMEOUT 300
    ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_THREAD_LIMIT=1")
endif()
