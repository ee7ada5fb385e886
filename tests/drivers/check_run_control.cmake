# SPDX-License-Identifier: MIT
# cmake -DDRIVER=<exe> -DNAME=<name> -DMODE=<dry_run|config|restart> -DOUT_DIR=<dir> [-DEXTRA_ARGS=a|b]
#       [-DTEND=<t>] -P check_run_control.cmake
# The run control every driver gets from examples/common (see tests/drivers/CMakeLists.txt):
#   dry_run  --dry-run: exit 0, prints the resolved configuration, writes nothing (not even the output directory)
#   config   --config FILE: values are used and the command line overrides them; an unknown key, a wrong type, an
#            out-of-range value, a bad choice and a syntax error each exit 2 with a message naming the key or line
#   restart  (-DTEND=, -DTEND_HALF=) an uninterrupted run to TEND against one stopped at TEND/2 and continued with --restart from its
#            checkpoint: final.csv and globals.csv byte-identical; also a restart from the uninterrupted run's
#            mid-run checkpoint into a new directory; a truncated checkpoint and changed physics are refused
cmake_minimum_required(VERSION 3.21)
foreach(var DRIVER NAME MODE OUT_DIR)
    if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
        message(FATAL_ERROR "check_run_control.cmake: -D${var}=... is required")
    endif()
endforeach()
string(REPLACE "|" ";" extra "${EXTRA_ARGS}")

function(run_driver prefix)
    execute_process(COMMAND "${DRIVER}" ${extra} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out
                    TIMEOUT 280)
    set(${prefix}_rc "${rc}" PARENT_SCOPE)
    set(${prefix}_out "${out}" PARENT_SCOPE)
endfunction()

# expect(<rc> <regex or ""> args...): the exit status and, when given, a regex the output must match
function(expect rc regex)
    run_driver(r ${ARGN})
    string(REPLACE ";" " " shown "${ARGN}")
    if(NOT "${r_rc}" STREQUAL "${rc}")
        message(FATAL_ERROR "${NAME} ${shown}: expected exit status ${rc}, got '${r_rc}'. Output:\n${r_out}")
    endif()
    if(regex AND NOT r_out MATCHES "${regex}")
        message(FATAL_ERROR "${NAME} ${shown}: output does not match '${regex}'. Output:\n${r_out}")
    endif()
    message(STATUS "${NAME} ${shown}: exit ${r_rc} as expected")
    set(last_out "${r_out}" PARENT_SCOPE)
endfunction()

function(same_file a b)
    execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${a}" "${b}" RESULT_VARIABLE differ)
    if(differ)
        message(FATAL_ERROR "${NAME}: ${a} and ${b} differ (the restarted run is not bit-identical)")
    endif()
    message(STATUS "${NAME}: ${a} and ${b} are byte-identical")
endfunction()

file(REMOVE_RECURSE "${OUT_DIR}")
file(MAKE_DIRECTORY "${OUT_DIR}")
set(tiny --nx 16 --tend 0.01 --progress 0)

if(MODE STREQUAL "dry_run")
    expect(0 "dry run: the set-up is valid" ${tiny} --out "${OUT_DIR}/never" --dry-run)
    if(NOT last_out MATCHES "nx = 16  # command line")
        message(FATAL_ERROR "${NAME} --dry-run: the resolved configuration lacks 'nx = 16  # command line':\n${last_out}")
    endif()
    if(EXISTS "${OUT_DIR}/never")
        message(FATAL_ERROR "${NAME} --dry-run created its output directory")
    endif()
    # the printed configuration is itself a valid --config file
    string(FIND "${last_out}" "# ${NAME}: resolved configuration" begin)
    string(FIND "${last_out}" "# dry run:" end)
    math(EXPR length "${end} - ${begin}")
    string(SUBSTRING "${last_out}" ${begin} ${length} config)
    string(REGEX REPLACE "\nout = [^\n]*" "\nout = \"${OUT_DIR}/again\"" config "${config}")
    file(WRITE "${OUT_DIR}/resolved.toml" "${config}")
    expect(0 "dry run" --config "${OUT_DIR}/resolved.toml" --dry-run)

elseif(MODE STREQUAL "config")
    set(cfg "${OUT_DIR}/run.toml")
    file(WRITE "${cfg}" "# a parameter file\nnx = 16\ntend = 0.01\nprogress = 0\nout = \"${OUT_DIR}/from_config\"\n")
    expect(0 "" --config "${cfg}")
    if(NOT EXISTS "${OUT_DIR}/from_config/final.csv")
        message(FATAL_ERROR "${NAME} --config: the file's 'out' was not used")
    endif()
    expect(0 "nx = 20  # command line" --config "${cfg}" --nx 20 --dry-run)
    expect(0 "tend = 0.01  # config" --config "${cfg}" --dry-run)
    foreach(case
            "nxx = 16|unknown key 'nxx'"
            "nx = 16.5|key 'nx' of config '[^']*': expected an integer, got the float 16.5"
            "nx = \"16\"|key 'nx' of config '[^']*': expected an integer, got the string 16"
            "nx = 2|key 'nx' of config '[^']*' = 2 is outside"
            "tend = -1|key 'tend' of config '[^']*' = -1 is outside"
            "tend = true|key 'tend' of config '[^']*': expected a number, got the boolean true"
            "out = 3|key 'out' of config '[^']*': expected a string, got the integer 3"
            "nx = = 3|line 1, column"
            "tend = 2000-01-01 0|line 1: more than one value on the line"
            "[section]\nnx = 16|key 'section' of config '[^']*' \\(line 1\\) is a table")
        string(REPLACE "|" ";" parts "${case}")
        list(GET parts 0 body)
        list(GET parts 1 regex)
        file(WRITE "${OUT_DIR}/bad.toml" "${body}\n")
        expect(2 "${regex}" --config "${OUT_DIR}/bad.toml")
    endforeach()
    expect(2 "no such file" --config "${OUT_DIR}/missing.toml")

elseif(MODE STREQUAL "restart")
    if(NOT DEFINED TEND OR NOT DEFINED TEND_HALF)  # cmake has no floating point: both are given
        message(FATAL_ERROR "check_run_control.cmake: restart needs -DTEND= and -DTEND_HALF=")
    endif()
    set(half "${TEND_HALF}")
    set(sched --snapshot-dt ${half} --checkpoint-dt ${half} --progress 0)
    expect(0 "" --nx 16 --tend ${TEND} ${sched} --out "${OUT_DIR}/full")
    expect(0 "" --nx 16 --tend ${half} ${sched} --out "${OUT_DIR}/split")
    foreach(f checkpoint_0000.h5 snapshot_0000.hdf5 snapshot_0001.hdf5 snapshot_0001.xmf)
        if(NOT EXISTS "${OUT_DIR}/split/${f}")
            message(FATAL_ERROR "${NAME}: the run to ${half} did not write ${f}")
        endif()
    endforeach()
    expect(0 "restarted from" --restart "${OUT_DIR}/split/checkpoint_0000.h5" --tend ${TEND} --out "${OUT_DIR}/split")
    same_file("${OUT_DIR}/full/final.csv" "${OUT_DIR}/split/final.csv")
    same_file("${OUT_DIR}/full/globals.csv" "${OUT_DIR}/split/globals.csv")
    # a "crash" after the uninterrupted run's mid-run checkpoint, continued in a new directory
    expect(0 "" --restart "${OUT_DIR}/full/checkpoint_0000.h5" --tend ${TEND} --out "${OUT_DIR}/crash")
    same_file("${OUT_DIR}/full/final.csv" "${OUT_DIR}/crash/final.csv")
    # refusals: a truncated checkpoint, a snapshot, changed physics
    execute_process(COMMAND head -c 4000 "${OUT_DIR}/full/checkpoint_0000.h5" OUTPUT_FILE "${OUT_DIR}/truncated.h5")
    expect(2 "truncated or corrupt" --restart "${OUT_DIR}/truncated.h5" --out "${OUT_DIR}/bad")
    expect(2 "not a checkpoint" --restart "${OUT_DIR}/full/snapshot_0001.hdf5" --out "${OUT_DIR}/bad")
    expect(2 "differs from the value" --restart "${OUT_DIR}/full/checkpoint_0000.h5" --nx 20 --out "${OUT_DIR}/bad")
    expect(2 "is before the time of" --restart "${OUT_DIR}/full/checkpoint_0000.h5" --tend 0 --out "${OUT_DIR}/bad")
    # the output schedule may change at a restart (the trajectory then differs: the steps land on other times)
    expect(0 "" --restart "${OUT_DIR}/full/checkpoint_0000.h5" --snapshot-dt 0 --checkpoint-dt 0 --out "${OUT_DIR}/quiet")
else()
    message(FATAL_ERROR "check_run_control.cmake: unknown MODE '${MODE}'")
endif()
