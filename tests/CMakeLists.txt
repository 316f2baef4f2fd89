# One test executable per area; each prints PASS/FAIL lines and exits with its failure count.
foreach(t test_integrators test_system test_energy test_hdf5 test_section test_lyapunov test_precision test_scene test_sprk
        test_relaxation test_chaos test_stability)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE chaoslab_core)
  add_test(NAME ${t} COMMAND ${t})
  # Each runs in seconds to a minute: a runaway (a bug that makes steps tiny) fails in 5 minutes, not ctest's 25.
  set_tests_properties(${t} PROPERTIES TIMEOUT 300)
endforeach()

# A system written in a scene (system = lagrangian) against the built-in spring pendulum.
add_executable(test_user_system test_user_system.c)
target_link_libraries(test_user_system PRIVATE chaoslab_core)
add_test(NAME test_user_system COMMAND test_user_system ${CMAKE_SOURCE_DIR})
set_tests_properties(test_user_system PROPERTIES TIMEOUT 300)

add_test(NAME test_user_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_user_cli.sh $<TARGET_FILE:chaoslab> ${CMAKE_SOURCE_DIR})
set_tests_properties(test_user_cli PROPERTIES TIMEOUT 300)

# Stability-limited steps in the run summary and the file (the stiff case names cvode_bdf).
add_test(NAME test_stability_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_stability_cli.sh $<TARGET_FILE:chaoslab> ${CMAKE_SOURCE_DIR})
set_tests_properties(test_stability_cli PROPERTIES TIMEOUT 300)

add_test(NAME test_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:chaoslab> ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME test_build_sundials COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_build_sundials.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(test_cli PROPERTIES TIMEOUT 600)
add_test(NAME test_plot COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.sh $<TARGET_FILE:chaoslab> ${CMAKE_CURRENT_SOURCE_DIR})
# (about 1 min; several under the sanitizers, where every gnuplot script's calls to chaoslab are 3x slower)
set_tests_properties(test_plot PROPERTIES TIMEOUT 1200)

# Benchmark program for scripts/bench (not a test: no add_test).
add_executable(bench_rhs bench_rhs.c)
target_link_libraries(bench_rhs PRIVATE chaoslab_core)

# Long cases: ctest label "long", run by scripts/test-long (not by scripts/test).
foreach(t test_lyapunov_long)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE chaoslab_core)
  add_test(NAME ${t} COMMAND ${t})
  set_tests_properties(${t} PROPERTIES LABELS long TIMEOUT 1800)
endforeach()

# The hard cases (tests/hard/): ctest label "hard"; the 1e5 s ones also "long".
add_executable(test_hard hard/test_hard.c)
target_link_libraries(test_hard PRIVATE chaoslab_core)
add_test(NAME test_hard COMMAND test_hard)
add_test(NAME test_hard_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/hard/hard.sh $<TARGET_FILE:chaoslab>)
set_tests_properties(test_hard test_hard_cli PROPERTIES LABELS hard TIMEOUT 300)
add_executable(test_hard_long hard/test_hard_long.c)
target_link_libraries(test_hard_long PRIVATE chaoslab_core)
add_test(NAME test_hard_long COMMAND test_hard_long)
set_tests_properties(test_hard_long PROPERTIES LABELS "hard;long" TIMEOUT 1800)

# The sweep seam: executors give byte-identical files; members survive their packed form.
add_executable(test_sweep test_sweep.c)
target_link_libraries(test_sweep PRIVATE chaoslab_core)
add_test(NAME test_sweep COMMAND test_sweep)
# Sweeps of several keys: member order, rows against single runs, executors, the limits.
add_executable(test_grid test_grid.c)
target_link_libraries(test_grid PRIVATE chaoslab_core)
add_test(NAME test_grid COMMAND test_grid)

# The README's Python example (h5py + numpy) runs on a fresh result, and h5py reads every attribute
# as str or a scalar number, one unit per column. Fails (does not skip) without h5py.
add_test(NAME test_readme_python COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_readme_python.py
         $<TARGET_FILE:chaoslab> ${CMAKE_SOURCE_DIR}/README.md)
set_tests_properties(test_readme_python PROPERTIES LABELS docs TIMEOUT 300)

# The shipped scenes of systems written in the scene (data/scenes/double_pendulum.ini, kepler.ini, lorenz.ini,
# rossler.ini, henon_heiles.ini) against truths computed in the test: closed forms (normal modes, the Kepler
# ellipse, the trace of the Jacobian), published Lyapunov exponents, the invariants evaluated by hand.
# h5py + numpy as test_readme_python; ~12 s together.
# verify.on: every number of /verify, /verify_crossings, /verify_lyapunov against the two runs made by hand (~3 s).
add_test(NAME test_verify COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_verify.py $<TARGET_FILE:chaoslab>
         ${CMAKE_SOURCE_DIR}/data/scenes)
set_tests_properties(test_verify PROPERTIES TIMEOUT 300)

foreach(t double_pendulum kepler lorenz_rossler henon_heiles)
  add_test(NAME test_scene_${t} COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_scene_${t}.py
           $<TARGET_FILE:chaoslab> ${CMAKE_SOURCE_DIR}/data/scenes)
  set_tests_properties(test_scene_${t} PROPERTIES TIMEOUT 300)
endforeach()

# Every generated number in README.md and docs/*.md is what its command prints today (timing
# blocks excepted; scripts/readme-numbers rewrites them). Uses the release build in build/.
if(NOT CL_SANITIZE)
  add_test(NAME test_readme_numbers COMMAND python3 ${CMAKE_SOURCE_DIR}/scripts/readme-numbers --check
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(test_readme_numbers PROPERTIES LABELS docs TIMEOUT 600)
endif()

# A sweep killed part-way continues with --resume to the same datasets (tests/test_resume.sh).
add_test(NAME test_resume COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_resume.sh $<TARGET_FILE:chaoslab>)
set_tests_properties(test_resume PROPERTIES TIMEOUT 900)
# sweep.on_failure = record: failed members in /failures, the sweep goes on (tests/test_on_failure.sh).
add_test(NAME test_on_failure COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_on_failure.sh $<TARGET_FILE:chaoslab>)
set_tests_properties(test_on_failure PROPERTIES TIMEOUT 120)
# The MPI sweep executor (only when CMake found MPI): ranks x threads give the serial file, a failing
# member stops the run cleanly, a scene without a sweep runs on rank 0.
if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME test_mpi COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi.sh $<TARGET_FILE:chaoslab>
           ${MPIEXEC_EXECUTABLE} ${CMAKE_SOURCE_DIR}/data/scenes)
  set_tests_properties(test_mpi PROPERTIES TIMEOUT 300)
endif()

# Drawings of mechanical systems (draw.c) against their geometry: rod lengths, the spring length l, the
# frames chaoslab animate writes; files that cannot be drawn (tests/test_draw.c, a few seconds). The GIF
# itself, its frame count and the command's messages: tests/test_animate.sh.
add_executable(test_draw test_draw.c)
target_link_libraries(test_draw PRIVATE chaoslab_core)
add_test(NAME test_draw COMMAND test_draw ${CMAKE_SOURCE_DIR})
set_tests_properties(test_draw PROPERTIES TIMEOUT 300)
add_test(NAME test_animate COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_animate.sh $<TARGET_FILE:chaoslab>
         ${CMAKE_SOURCE_DIR})
set_tests_properties(test_animate PROPERTIES TIMEOUT 300)
# What a run will write, estimated before it starts (src/cost.c), against real files: rows and size.
add_executable(test_cost test_cost.c)
target_link_libraries(test_cost PRIVATE chaoslab_core)
add_test(NAME test_cost COMMAND sh -c "d=$(mktemp -d) && $<TARGET_FILE:test_cost> ${CMAKE_SOURCE_DIR}/data/scenes $d; s=$?; rm -rf $d; exit $s")
set_tests_properties(test_cost PROPERTIES TIMEOUT 300)
# The progress line of `chaoslab run` (src/cli/cli.c, compiled in): its content and when it is printed.
add_executable(test_progress test_progress.c ${CMAKE_SOURCE_DIR}/src/cli/cli.c ${CMAKE_SOURCE_DIR}/src/cli/datadir.c)
target_link_libraries(test_progress PRIVATE chaoslab_core)
add_test(NAME test_progress COMMAND test_progress)
# The option parser of every command (src/cli/cli.c, compiled in) on a table of its own.
add_executable(test_cli_parse test_cli_parse.c ${CMAKE_SOURCE_DIR}/src/cli/cli.c ${CMAKE_SOURCE_DIR}/src/cli/datadir.c)
target_link_libraries(test_cli_parse PRIVATE chaoslab_core)
add_test(NAME test_cli_parse COMMAND test_cli_parse)
# The cost on the command line: --dry-run, refusals (disk, memory, a 128 kB tmpfs where mount works),
# the estimate before a large run and the size after it, the memory against the peak RSS, progress.
add_test(NAME test_cost_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_cost.sh $<TARGET_FILE:chaoslab>
         ${CMAKE_SOURCE_DIR}/data/scenes $<IF:$<BOOL:${CL_SANITIZE}>,sanitize,plain>)
set_tests_properties(test_cost_cli PROPERTIES TIMEOUT 300)
# The manual page (`chaoslab man`) against --help's tables, and the bash completion (tests/test_man.sh,
# tests/test_completion.sh).
add_test(NAME test_man COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_man.sh $<TARGET_FILE:chaoslab> ${CMAKE_SOURCE_DIR})
add_test(NAME test_completion COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_completion.sh $<TARGET_FILE:chaoslab> ${CMAKE_SOURCE_DIR})
set_tests_properties(test_man test_completion PROPERTIES TIMEOUT 120)

# Installed, chaoslab works without its build and source trees (hidden in a private mount namespace):
# cmake --install into a moved prefix, run, plot, precision, a scene-defined system, man -l; the Debian
# package's fields and contents, installed into and removed from a scratch root (tests/test_install.sh).
if(NOT CL_SANITIZE)
  add_test(NAME test_install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(test_install PROPERTIES TIMEOUT 600 LABELS install)
endif()

# What `run` writes beside its target and refuses (tests/test_outputs.sh): targets that are not
# regular files, links at the temporary and journal names, killed runs' leftovers, edited journals.
add_executable(outputs_helper outputs_helper.c)
target_link_libraries(outputs_helper PRIVATE chaoslab_core)
add_test(NAME test_outputs COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_outputs.sh $<TARGET_FILE:chaoslab> $<TARGET_FILE:outputs_helper>)
set_tests_properties(test_outputs PROPERTIES TIMEOUT 300)
# The compiled-code cache when others or bad luck interfere: the cache folder swapped for a link, a folder above it
# others can write, no or a read-only HOME, a truncated .so, umask 002, two builders at once, a compiler's path with
# C in it, a compiler that hangs, makes nothing or meets a full disk (about 10 s).
add_test(NAME test_cache COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_cache.sh $<TARGET_FILE:chaoslab>)
set_tests_properties(test_cache PROPERTIES TIMEOUT 300)
# Hostile text and planted files (tests/test_hostile.sh, ~10 s): units with backquotes refused at run; a
# received result file rewritten with h5py (backquote units, scene path, column units), a scene and a result
# named with backquotes and $(...): plot and animate run no command; [mass.NAME] names; symlinks planted
# under the old temporary names and a figure's name leave their target unchanged; a file without the
# complete attribute is refused by info, dump, plot and animate. h5py as test_readme_python.
add_test(NAME test_hostile COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_hostile.sh $<TARGET_FILE:chaoslab>
         ${CMAKE_SOURCE_DIR})
set_tests_properties(test_hostile PROPERTIES TIMEOUT 300)
# Scenes that ask for the impossible are refused at once (tests/test_limits.sh, ~25 s): number literals
# beyond a double, derivations beyond their bounds (under a 2 GB address space), a FIFO as the scene,
# a fixed-step budget beyond integrator.max_steps, and the messages of overflowing runs.
add_test(NAME test_limits COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_limits.sh $<TARGET_FILE:chaoslab> ${CMAKE_SOURCE_DIR}
         $<IF:$<BOOL:${CL_SANITIZE}>,sanitize,plain>)
set_tests_properties(test_limits PROPERTIES TIMEOUT 600)
# cl_sym_derive on a tree with a number that is not finite; cl_expr_parse refuses the literal; C over 8 MB is not compiled.
add_executable(test_symbolic_limits test_symbolic_limits.c)
target_link_libraries(test_symbolic_limits PRIVATE chaoslab_core)
add_test(NAME test_symbolic_limits COMMAND test_symbolic_limits)
