# capsflow_test(<name> LABEL <unit|integration|slow> SOURCES ... LIBS ...)
# One executable per source file under test; every GoogleTest case becomes a
# CTest test carrying the label, so `ctest -L unit` / `-LE slow` select them.
function(capsflow_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} capsflow_options GTest::gtest GTest::gtest_main fmt::fmt)
  target_compile_definitions(${name} PRIVATE
    CAPSFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CAPSFLOW_EXE="$<TARGET_FILE:capsflow>")
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

capsflow_test(test_text LABEL unit SOURCES core/text_test.cpp LIBS capsflow_core)
capsflow_test(test_schema LABEL unit SOURCES config/schema_test.cpp LIBS capsflow_config)
capsflow_test(test_value LABEL unit SOURCES config/value_test.cpp LIBS capsflow_config)
capsflow_test(test_loader LABEL unit SOURCES config/loader_test.cpp LIBS capsflow_config)
capsflow_test(test_config LABEL unit SOURCES config/config_test.cpp LIBS capsflow_config)
capsflow_test(test_explain LABEL unit SOURCES config/explain_test.cpp LIBS capsflow_config)
capsflow_test(test_json_writer LABEL unit SOURCES io/json_writer_test.cpp LIBS capsflow_io)
capsflow_test(test_run_log LABEL unit SOURCES io/run_log_test.cpp LIBS capsflow_io)
capsflow_test(test_run_directory LABEL unit SOURCES io/run_directory_test.cpp LIBS capsflow_io)
capsflow_test(test_progress LABEL unit SOURCES io/progress_test.cpp LIBS capsflow_io)
capsflow_test(test_case_plan LABEL unit SOURCES apps/case_plan_test.cpp LIBS capsflow_app)
capsflow_test(test_cli LABEL integration SOURCES apps/cli_test.cpp LIBS capsflow_app)
add_dependencies(test_cli capsflow)
add_subdirectory(fluid)
