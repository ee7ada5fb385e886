# SPDX-License-Identifier: MIT
# cmake -DDRIVER=<exe> -DNAME=<name> -DOUT_DIR=<dir> -DPYTHON=<python3> -DSCRIPT=<check_snapshot.py>
#       [-DEXTRA_ARGS=a|b] -P check_snapshot_python.cmake
# Runs the driver to t = 0.01 with --snapshot-dt 0.01 and astrophysical units, then check_snapshot.py opens the
# final snapshot with h5py and yt and compares it with final.csv.
cmake_minimum_required(VERSION 3.21)
string(REPLACE "|" ";" extra "${EXTRA_ARGS}")
file(REMOVE_RECURSE "${OUT_DIR}")
set(units 1.989e33 3.0857e18 3.156e13)  # M_sun, pc, Myr
list(GET units 0 um)
list(GET units 1 ul)
list(GET units 2 ut)
execute_process(COMMAND "${DRIVER}" ${extra} --tend 0.01 --snapshot-dt 0.01 --progress 0 --unit-mass ${um}
                        --unit-length ${ul} --unit-time ${ut} --out "${OUT_DIR}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out TIMEOUT 280)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NAME}: the run failed (${rc}):\n${out}")
endif()
if(NOT EXISTS "${OUT_DIR}/snapshot_0001.hdf5" OR NOT EXISTS "${OUT_DIR}/snapshot_0001.xmf")
    message(FATAL_ERROR "${NAME}: no ${OUT_DIR}/snapshot_0001.hdf5 (+ .xmf) after --snapshot-dt 0.01:\n${out}")
endif()
execute_process(COMMAND "${PYTHON}" "${SCRIPT}" "${OUT_DIR}/snapshot_0001.hdf5" "${OUT_DIR}/final.csv" ${um} ${ul} ${ut}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out TIMEOUT 280)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NAME}: check_snapshot.py failed (${rc})")
endif()
