# orientd replay streams its inputs: a long recording (≈ 100 MB of gyro.csv) replays in a small
# constant memory (max RSS ≤ 64 MiB, as printed by the command), and a bad row stops it with the
# row's file:line.
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${SIM} --motion orbital --duration 3000 --seed 2 --out ${WORK} RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "orientd-sim failed")
endif()
file(SIZE ${WORK}/gyro.csv size)
execute_process(COMMAND ${ORIENTD} replay --config ${WORK}/config.toml --gyro ${WORK}/gyro.csv
                --trackers ${WORK}/trackers.csv --out ${WORK}/out.csv RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "gyro.csv ${size} bytes: ${out}")
if(rc)
  message(FATAL_ERROR "orientd replay failed")
endif()
string(REGEX MATCH "max RSS ([0-9]+) KiB" m "${out}")
if(NOT m OR CMAKE_MATCH_1 GREATER 65536)
  message(FATAL_ERROR "replay of ${size} bytes used ${CMAKE_MATCH_1} KiB (limit 65536)")
endif()
# A row out of order in the middle: the command fails and names the line.
file(STRINGS ${WORK}/gyro.csv head LIMIT_COUNT 1000)
list(APPEND head "0.5,2500,2500,2500")
string(REPLACE ";" "\n" text "${head}")
file(WRITE ${WORK}/bad.csv "${text}\n")
execute_process(COMMAND ${ORIENTD} replay --config ${WORK}/config.toml --gyro ${WORK}/bad.csv
                --trackers ${WORK}/trackers.csv --out ${WORK}/bad-out.csv RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc OR NOT err MATCHES "bad.csv:1001: t_s 0.500000000 is not after")
  message(FATAL_ERROR "out-of-order row: exit ${rc}, '${err}'")
endif()
