# Numbered examples, each a C++ program with a Python twin (same name, .py) doing the same thing.
# Built into <build>/examples/; python/tests/test_examples.py runs every pair and compares them.
function(seqsync_example name)
  add_executable(example_${name} ${name}.cpp)
  target_link_libraries(example_${name} PRIVATE ${ARGN} seqsync_warnings)
  set_target_properties(example_${name} PROPERTIES OUTPUT_NAME ${name} RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
endfunction()

seqsync_example(01_teach_and_sync_points seqsync::sync seqsync::teach)
seqsync_example(02_learn_and_replay seqsync::execute)
if(TARGET seqsync_eval)
  seqsync_example(03_plot_activations seqsync::eval)
endif()
