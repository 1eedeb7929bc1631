# One fuzz ctest: seeds WORK/corpus from SEEDS ("|"-separated files) and SEEDGEN (a program that
# writes seeds into a directory), then runs FUZZER for SECONDS (with the libFuzzer dictionary
# DICT when one is given). Any crash, leak, timeout (30 s per
# input) or out-of-memory (2 GB) fails the test; the reproducer lands in WORK/artifacts/.
file(MAKE_DIRECTORY "${WORK}/corpus" "${WORK}/artifacts")
string(REPLACE "|" ";" seeds "${SEEDS}")
foreach(s IN LISTS seeds)
  if(NOT EXISTS "${s}")
    message(FATAL_ERROR "fuzz seed missing: ${s} (set -DPENUMBRA_DATA_DIR to shared/data)")
  endif()
  file(COPY "${s}" DESTINATION "${WORK}/corpus")
endforeach()
if(SEEDGEN)
  execute_process(COMMAND "${SEEDGEN}" "${WORK}/corpus" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "seed generator failed: ${rc}")
  endif()
endif()
set(dict "")
if(DICT)
  set(dict "-dict=${DICT}")
endif()
execute_process(
  COMMAND "${FUZZER}" -max_total_time=${SECONDS} -timeout=30 -rss_limit_mb=2048
          -max_len=${MAX_LEN} -print_final_stats=1 "-artifact_prefix=${WORK}/artifacts/" ${dict}
          "${WORK}/corpus"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FUZZER} failed (${rc}); reproducer in ${WORK}/artifacts/")
endif()
