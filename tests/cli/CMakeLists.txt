# The command-line tool's suites (label "cli"): its commands through RunCli(), hostile
# input, a fuzzed parser, and the executable itself (its path comes from the build).
poincare_add_tests(DEPS poincare_cli)
foreach(test IN ITEMS cli_commands_test cli_outputs_test cli_fuzz_test)
  target_compile_definitions(${test} PRIVATE POINCARE_CLI_PATH="$<TARGET_FILE:poincare>")
  add_dependencies(${test} poincare)
endforeach()
