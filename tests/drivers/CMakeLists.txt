# SPDX-License-Identifier: MIT
# The example-driver contract, checked for every examples/<name>.cpp that is a target (SPMHD_BUILD_EXAMPLES on):
#   driver.<name>.help        --help: exit 0, and the text names --out, --nx and --tend
#   driver.<name>.bad_option  an unknown option: exit 2
#   driver.<name>.bad_value   --nx abc: exit 2;  --tend -1: exit 2
#   driver.<name>.run         --nx 16 --tend 0.01 --out <build>/driver_out/<name>: exit 0, final.csv and globals.csv
#                             with the contract's columns, >= 2 rows of globals, >= 1 particle row, no nan/inf
# The checks themselves are in check_driver.cmake (a cmake -P script).
#
# Extra arguments a driver needs for the tiny run (and for the bad-value runs, so that only the value under test
# is wrong): a CMake list named SPMHD_DRIVER_ARGS_<name>. Add a line here when a driver needs one.
set(SPMHD_DRIVER_ARGS_sedov --dim 2)

# tests/ is processed before examples/, so the example targets do not exist yet: register the tests at the end
# of the top-level directory, where `if(TARGET <name>)` can tell which drivers are built.
function(spmhd_add_driver_tests script out_dir name extra)
    if(NOT TARGET ${name})
        return()
    endif()
    set(common -DDRIVER=$<TARGET_FILE:${name}> -DNAME=${name} "-DEXTRA_ARGS=${extra}" -DOUT_DIR=${out_dir})
    foreach(mode IN ITEMS help bad_option bad_value run)
        add_test(NAME driver.${name}.${mode} COMMAND "${CMAKE_COMMAND}" ${common} -DMODE=${mode} -P "${script}")
        set_tests_properties(driver.${name}.${mode} PROPERTIES LABELS driver TIMEOUT 300
                             ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
    endforeach()
endfunction()

set(_script "${CMAKE_CURRENT_SOURCE_DIR}/check_driver.cmake")
file(GLOB _driver_sources CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/examples/*.cpp")
foreach(source IN LISTS _driver_sources)
    get_filename_component(name "${source}" NAME_WE)
    # The extra arguments travel as one -D value, with `|` for the list separator.
    list(JOIN SPMHD_DRIVER_ARGS_${name} "|" _extra)
    # EVAL CODE so that the arguments are expanded now, not when the deferred call runs (in another scope).
    set(_args "[[${_script}]] [[${CMAKE_BINARY_DIR}/driver_out/${name}]] [[${name}]] [[${_extra}]]")
    cmake_language(EVAL CODE "cmake_language(DEFER DIRECTORY [[${PROJECT_SOURCE_DIR}]] CALL spmhd_add_driver_tests ${_args})")
endforeach()

# Run control from examples/common (check_run_control.cmake): --dry-run for every driver; --config (one driver:
# the code is shared); bit-identical restarts for a hydro, an MHD and a super-timestepped driver (HDF5 builds).
function(spmhd_add_run_control_tests)
    # restart cases: <test name>|<driver>|<t_end>|<t_end/2>|<extra args separated by ,> (defined here: this runs
    # deferred, in the top-level directory's scope)
    set(restart_cases
        "sod|shock_tube|0.1|0.05|--problem,sod,--av,cullen-dehnen"
        "brio_wu|shock_tube|0.06|0.03|--problem,brio-wu"
        "ohmic_sts|ohmic_diffusion|0.04|0.02|--sts,on,--eta,0.05")
    set(SPMHD_DRIVER_ARGS_sedov --dim 2)
    set(script "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/check_run_control.cmake")
    set(env "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
    foreach(source IN LISTS ARGN)
        get_filename_component(name "${source}" NAME_WE)
        if(NOT TARGET ${name})
            continue()
        endif()
        list(JOIN SPMHD_DRIVER_ARGS_${name} "|" extra)
        add_test(NAME driver.${name}.dry_run COMMAND "${CMAKE_COMMAND}" -DDRIVER=$<TARGET_FILE:${name}> -DNAME=${name}
                 "-DEXTRA_ARGS=${extra}" -DOUT_DIR=${CMAKE_BINARY_DIR}/driver_out/${name}_dry_run -DMODE=dry_run -P "${script}")
        set_tests_properties(driver.${name}.dry_run PROPERTIES LABELS driver TIMEOUT 300 ENVIRONMENT "${env}")
    endforeach()
    if(TARGET shock_tube AND SPMHD_HAVE_TOML)
        add_test(NAME driver.config COMMAND "${CMAKE_COMMAND}" -DDRIVER=$<TARGET_FILE:shock_tube> -DNAME=shock_tube
                 -DOUT_DIR=${CMAKE_BINARY_DIR}/driver_out/config -DMODE=config -P "${script}")
        set_tests_properties(driver.config PROPERTIES LABELS driver TIMEOUT 300 ENVIRONMENT "${env}")
    endif()
    if(NOT SPMHD_HAVE_HDF5)
        message(STATUS "spmhd: restart and snapshot tests not registered (no HDF5 component: apt-get install libhdf5-dev)")
        return()
    endif()
    foreach(case IN LISTS restart_cases)
        string(REPLACE "|" ";" f "${case}")
        list(GET f 0 test)
        list(GET f 1 driver)
        list(GET f 2 tend)
        list(GET f 3 half)
        list(GET f 4 extra)
        string(REPLACE "," "|" extra "${extra}")
        if(NOT TARGET ${driver})
            continue()
        endif()
        add_test(NAME driver.restart.${test} COMMAND "${CMAKE_COMMAND}" -DDRIVER=$<TARGET_FILE:${driver}> -DNAME=${driver}
                 "-DEXTRA_ARGS=${extra}" -DTEND=${tend} -DTEND_HALF=${half}
                 -DOUT_DIR=${CMAKE_BINARY_DIR}/driver_out/restart_${test} -DMODE=restart -P "${script}")
        set_tests_properties(driver.restart.${test} PROPERTIES LABELS "driver;io" TIMEOUT 300 ENVIRONMENT "${env}")
    endforeach()
    # snapshots opened by h5py and yt (Debian's python3-h5py and python3-yt, installed by scripts/install-deps.sh):
    # a 3D hydro and a 3D MHD run (yt 4.1's swift frontend handles Dimension = 3 only)
    find_program(SPMHD_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's, which has the packages
    find_program(SPMHD_PYTHON3 python3)
    set(have_py FALSE)
    if(SPMHD_PYTHON3)
        execute_process(COMMAND "${SPMHD_PYTHON3}" -c "import h5py, yt" RESULT_VARIABLE py_rc OUTPUT_QUIET ERROR_QUIET)
        if(py_rc EQUAL 0)
            set(have_py TRUE)
        endif()
    endif()
    if(NOT have_py)
        message(STATUS "spmhd: snapshot tests with yt and h5py not registered: ${SPMHD_PYTHON3} cannot import h5py and "
                       "yt (apt-get install python3-h5py python3-yt, or scripts/install-deps.sh)")
        return()
    endif()
    # tools/: the self-test and every plot script on fresh driver output
    execute_process(COMMAND "${SPMHD_PYTHON3}" -c "import numpy, matplotlib" RESULT_VARIABLE mpl_rc OUTPUT_QUIET ERROR_QUIET)
    if(mpl_rc EQUAL 0 AND TARGET shock_tube AND TARGET orszag_tang)
        add_test(NAME tools.plots COMMAND "${CMAKE_COMMAND}" -DPYTHON=${SPMHD_PYTHON3} -DTOOLS=${PROJECT_SOURCE_DIR}/tools
                 -DSHOCK_TUBE=$<TARGET_FILE:shock_tube> -DORSZAG_TANG=$<TARGET_FILE:orszag_tang>
                 -DOUT_DIR=${CMAKE_BINARY_DIR}/driver_out/tools -P "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/check_tools.cmake")
        set_tests_properties(tools.plots PROPERTIES LABELS "tools;io" TIMEOUT 300 ENVIRONMENT "${env};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
    elseif(NOT mpl_rc EQUAL 0)
        message(STATUS "spmhd: tools.plots not registered: ${SPMHD_PYTHON3} cannot import numpy and matplotlib "
                       "(apt-get install python3-numpy python3-matplotlib)")
    endif()
    foreach(case "sedov_3d|sedov|--dim,3,--nx,10" "div_advection_3d|div_advection|--dim,3,--nx,10")
        string(REPLACE "|" ";" f "${case}")
        list(GET f 0 test)
        list(GET f 1 driver)
        list(GET f 2 extra)
        string(REPLACE "," "|" extra "${extra}")
        if(NOT TARGET ${driver})
            continue()
        endif()
        add_test(NAME driver.snapshot_yt.${test} COMMAND "${CMAKE_COMMAND}" -DDRIVER=$<TARGET_FILE:${driver}>
                 -DNAME=${driver} "-DEXTRA_ARGS=${extra}" -DPYTHON=${SPMHD_PYTHON3}
                 -DSCRIPT=${CMAKE_CURRENT_FUNCTION_LIST_DIR}/check_snapshot.py
                 -DOUT_DIR=${CMAKE_BINARY_DIR}/driver_out/snapshot_${test}
                 -P "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/check_snapshot_python.cmake")
        set_tests_properties(driver.snapshot_yt.${test} PROPERTIES LABELS "driver;io" TIMEOUT 300 ENVIRONMENT "${env}")
    endforeach()
endfunction()
list(JOIN _driver_sources "]] [[" _sources)
cmake_language(EVAL CODE "cmake_language(DEFER DIRECTORY [[${PROJECT_SOURCE_DIR}]] CALL spmhd_add_run_control_tests [[${_sources}]])")
