# sim → replay twice through the command-line tools → byte-identical output.csv; the evaluation
# of it measured the run (every expected output matched, figures in a plausible band, not the
# 0.00 of an empty match); a replay on another output phase than the truth's grid fails eval.
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${SIM} --motion slew --slew-start 20 --duration 90 --seed 5 --out ${WORK} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "orientd-sim failed")
endif()
foreach(i 1 2)
  execute_process(COMMAND ${ORIENTD} replay --config ${WORK}/config.toml --gyro ${WORK}/gyro.csv
                  --trackers ${WORK}/trackers.csv --out ${WORK}/out${i}.csv RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "orientd replay failed")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/out1.csv ${WORK}/out2.csv RESULT_VARIABLE diff)
if(diff)
  message(FATAL_ERROR "two replays of the same inputs differ")
endif()
execute_process(COMMAND ${EVAL} --truth ${WORK}/truth.csv --output ${WORK}/out1.csv --phases ${WORK}/phases.csv --skip 30
                RESULT_VARIABLE rc OUTPUT_VARIABLE report)
message(STATUS "${report}")
if(rc)
  message(FATAL_ERROR "orientd-eval failed (${rc})")
endif()
# "outputs N  matched M of E expected": all of them.
string(REGEX MATCH "outputs ([0-9]+)  matched ([0-9]+) of ([0-9]+) expected" m "${report}")
if(NOT m OR CMAKE_MATCH_2 LESS 590 OR NOT CMAKE_MATCH_2 EQUAL CMAKE_MATCH_3)
  message(FATAL_ERROR "eval matched ${CMAKE_MATCH_2} of ${CMAKE_MATCH_3} expected outputs (want all, about 600 from 30 s)")
endif()
# The whole run's attitude and rate RMS (total): a slew from 20 s; bands far from 0 and from broken.
string(REGEX MATCH "phase all[^\n]*\n  attitude [^R]*RMS x +([0-9.]+) y +([0-9.]+) z +([0-9.]+) total +([0-9.]+)[^\n]*\n  rate [^R]*RMS x +([0-9.]+) y +([0-9.]+) z +([0-9.]+) total +([0-9.]+)" m "${report}")
if(NOT m)
  message(FATAL_ERROR "eval report not understood")
endif()
set(att ${CMAKE_MATCH_4})
set(rate ${CMAKE_MATCH_8})
if(att LESS 0.5 OR att GREATER 40 OR rate LESS 5 OR rate GREATER 60)
  message(FATAL_ERROR "evaluated figures out of band: attitude ${att}″ (0.5..40), rate ${rate}″/s (5..60)")
endif()
# Outputs on another phase of the grid than the truth: eval must refuse, not print 0.00.
file(READ ${WORK}/config.toml cfg)
string(REGEX REPLACE "phase_s = [0-9.e-]+" "phase_s = 0.05" cfg "${cfg}")
file(WRITE ${WORK}/config-phase.toml "${cfg}")
execute_process(COMMAND ${ORIENTD} replay --config ${WORK}/config-phase.toml --gyro ${WORK}/gyro.csv
                --trackers ${WORK}/trackers.csv --out ${WORK}/out-phase.csv RESULT_VARIABLE rc)
execute_process(COMMAND ${EVAL} --truth ${WORK}/truth.csv --output ${WORK}/out-phase.csv RESULT_VARIABLE rc
                OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 4)
  message(FATAL_ERROR "eval of off-grid outputs exited ${rc}, want 4 (${err})")
endif()
