# The C programs of tests/ (tests/NAME.c or tests/hard/NAME.c), each linked with chaoslab_core. The test
# programs print PASS/FAIL lines and their failure count, and exit 0 or 1. Not tests (no add_test):
# outputs_helper (run by test_outputs.sh), test_cost (run through sh below), bench_rhs (bench/bench).
set(cl_test_programs test_integrators test_system test_energy test_hdf5 test_section test_lyapunov test_precision
    test_scene test_sprk test_relaxation test_chaos test_stability
    test_user_system    # a system written in a scene (system = lagrangian) against the built-in spring pendulum
    test_sweep          # the sweep seam: executors give byte-identical files; members survive their packed form
    test_grid           # sweeps of several keys: member order, rows against single runs, executors, the limits
    test_draw           # drawings of mechanical systems (draw.c) against their geometry
    test_progress       # the progress line of `chaoslab run` (src/cli/cli.c, compiled in)
    test_cli_parse      # the option parser of every command (src/cli/cli.c, compiled in) on a table of its own
    test_symbolic_limits # cl_sym_derive on a tree with a number that is not finite; C over 8 MB is not compiled
    test_lyapunov_long  # long cases: ctest label "long", run by dev/test-long (not by scripts/test)
    hard/test_hard hard/test_hard_long) # the hard cases: label "hard"; the 1e5 s ones also "long"
foreach(src ${cl_test_programs} test_cost outputs_helper bench_rhs)
  get_filename_component(t ${src} NAME)
  add_executable(${t} ${src}.c)
  target_link_libraries(${t} PRIVATE chaoslab_core)
endforeach()
foreach(t test_progress test_cli_parse)
  target_sources(${t} PRIVATE ${CMAKE_SOURCE_DIR}/src/cli/cli.c ${CMAKE_SOURCE_DIR}/src/cli/datadir.c)
endforeach()
# the arguments of those that read the source tree
set(test_user_system_args ${CMAKE_SOURCE_DIR})
set(test_draw_args ${CMAKE_SOURCE_DIR})
foreach(src ${cl_test_programs})
  get_filename_component(t ${src} NAME)
  add_test(NAME ${t} COMMAND ${t} ${${t}_args})
endforeach()
# Each runs in seconds to a minute: a runaway (a bug that makes steps tiny) fails in 5 minutes, not ctest's 25.
set_tests_properties(test_integrators test_system test_energy test_hdf5 test_section test_lyapunov test_precision
                     test_scene test_sprk test_relaxation test_chaos test_stability test_user_system test_draw
                     PROPERTIES TIMEOUT 300)
set_tests_properties(test_lyapunov_long PROPERTIES LABELS long TIMEOUT 1800)
set_tests_properties(test_hard PROPERTIES LABELS hard TIMEOUT 300)
set_tests_properties(test_hard_long PROPERTIES LABELS "hard;long" TIMEOUT 1800)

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
# What the figures say (tests/test_figures.sh, the scripts' text through an svg terminal): incomplete input marked
# or refused by every script, no unit "1", the thesis only in its system's figures, the chaos map's title on the
# canvas, the run summary's totals and failed steps. (About 2 min.)
add_test(NAME test_figures COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_figures.sh $<TARGET_FILE:chaoslab> ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(test_figures PROPERTIES TIMEOUT 1200)

# The hard cases at the command line (tests/hard/hard.sh): label "hard".
add_test(NAME test_hard_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/hard/hard.sh $<TARGET_FILE:chaoslab>)
set_tests_properties(test_hard_cli PROPERTIES LABELS hard TIMEOUT 300)

# The README's Python example (h5py + numpy) runs on a fresh result, and h5py reads every attribute
# as str or a scalar number, one unit per column. Fails (does not skip) without h5py.
add_test(NAME test_readme_python COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_readme_python.py
         $<TARGET_FILE:chaoslab> ${CMAKE_SOURCE_DIR}/README.md)
set_tests_properties(test_readme_python PROPERTIES LABELS docs TIMEOUT 300)

# Every root attribute of a result file has a unit and a description (attribute_names, attribute_units,
# attribute_descriptions), on a trajectory, section, sweep, Lyapunov, precision and stopped run; a few units
# against their meaning; `chaoslab info` and `info --long` print them (tests/test_root_attrs.py, ~10 s).
add_test(NAME test_root_attrs COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_root_attrs.py $<TARGET_FILE:chaoslab>
         ${CMAKE_SOURCE_DIR})
set_tests_properties(test_root_attrs PROPERTIES TIMEOUT 300)

# The shipped scenes of systems written in the scene (data/scenes/double_pendulum.ini, kepler.ini, lorenz.ini,
# rossler.ini, henon_heiles.ini, henon_heiles_energy_map.ini) against truths computed in the test: closed forms
# (normal modes, the Kepler ellipse, the trace of the Jacobian), published Lyapunov exponents, the invariants
# evaluated by hand (the fixed-energy map: px(0) from the energy formula, the grid points off the surface failed).
# h5py + numpy as test_readme_python; ~12 s together.
# verify.on: every number of /verify, /verify_crossings, /verify_lyapunov against the two runs made by hand (~3 s).
add_test(NAME test_verify COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_verify.py $<TARGET_FILE:chaoslab>
         ${CMAKE_SOURCE_DIR}/data/scenes)
set_tests_properties(test_verify PROPERTIES TIMEOUT 300)

# The angles (tests/test_angles.py): which state variables are angles (built in, inferred, declared), the
# sections and diagrams written wrapped with output.wrap_angles = on only, the figures' axes (~15 s).
add_test(NAME test_angles COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_angles.py $<TARGET_FILE:chaoslab>
         ${CMAKE_SOURCE_DIR}/data/scenes)
set_tests_properties(test_angles PROPERTIES TIMEOUT 300)
# `chaoslab show` prints a Lagrangian scene's energy simplified (no cancelling terms) and equal to E = T + V written
# by hand (tests/test_show_energy.py; double_pendulum.ini, lagrangian_spring_pendulum.ini; ~1 s).
add_test(NAME test_show_energy COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_show_energy.py $<TARGET_FILE:chaoslab>
         ${CMAKE_SOURCE_DIR}/data/scenes)
set_tests_properties(test_show_energy PROPERTIES TIMEOUT 120)

# The summary's sum of the Lyapunov exponents against the trace of J computed by hand: constant traces (Lorenz,
# the damped and the undamped spring pendulum) exact, Van der Pol's mean trace against Simpson's rule on the
# trajectory; the digits printed resolve the difference (tests/test_lyapunov_sum.py; ~5 s).
add_test(NAME test_lyapunov_sum COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_lyapunov_sum.py $<TARGET_FILE:chaoslab>
         ${CMAKE_SOURCE_DIR}/data/scenes)
set_tests_properties(test_lyapunov_sum PROPERTIES TIMEOUT 120)

# Every column chaoslab writes is described once, in its analysis's table (`chaoslab list --columns`), with its
# unit, every row of that table is a column some run writes, and docs/manual/results.md shows the same text
# (tests/test_columns.py; eleven small runs, ~5 s).
add_test(NAME test_columns COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_columns.py $<TARGET_FILE:chaoslab>
         ${CMAKE_SOURCE_DIR})
set_tests_properties(test_columns PROPERTIES LABELS docs TIMEOUT 120)
# dop853's tolerance against scipy's DOP853: bench/dop853_tolerance.txt's chaoslab column re-run, its factors,
# `chaoslab list` and the manual quoting them; the scipy column re-measured only where scipy is importable (~3 s).
add_test(NAME test_dop853_tolerance COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_dop853_tolerance.py
         $<TARGET_FILE:chaoslab> ${CMAKE_SOURCE_DIR})
set_tests_properties(test_dop853_tolerance PROPERTIES TIMEOUT 300)

# integrator.outputs = interpolate with vern98 (Hermite degree 5 < order 9): the final state an exact stop,
# the warning and the measured interpolation error, an exact run's outputs attribute (~3 s).
add_test(NAME test_outputs_interp COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_outputs_interp.py
         $<TARGET_FILE:chaoslab> ${CMAKE_SOURCE_DIR}/data/scenes)
set_tests_properties(test_outputs_interp PROPERTIES TIMEOUT 300)

foreach(t double_pendulum kepler lorenz_rossler henon_heiles henon_heiles_energy_map)
  add_test(NAME test_scene_${t} COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_scene_${t}.py
           $<TARGET_FILE:chaoslab> ${CMAKE_SOURCE_DIR}/data/scenes)
  set_tests_properties(test_scene_${t} PROPERTIES TIMEOUT 300)
endforeach()

# Every generated number in README.md and docs/**/*.md is what its command prints today (timing
# blocks excepted; dev/readme-numbers rewrites them). Uses the release build in build/.
if(NOT CL_SANITIZE)
  add_test(NAME test_readme_numbers COMMAND python3 ${CMAKE_SOURCE_DIR}/dev/readme-numbers --check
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
  set_tests_properties(test_mpi PROPERTIES TIMEOUT 900)
endif()

# `chaoslab animate` (tests/test_animate.sh): the GIF itself, its frame count, the colours of its frames (the traces
# in theirs) and the command's messages. The
# drawings against their geometry (rod lengths, the spring length l, the frames animate writes; files that
# cannot be drawn): test_draw above, a few seconds.
add_test(NAME test_animate COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_animate.sh $<TARGET_FILE:chaoslab>
         ${CMAKE_SOURCE_DIR})
set_tests_properties(test_animate PROPERTIES TIMEOUT 300)
# What a run will write, estimated before it starts (src/cost.c), against real files: rows and size.
add_test(NAME test_cost COMMAND sh -c "d=$(mktemp -d) && $<TARGET_FILE:test_cost> ${CMAKE_SOURCE_DIR}/data/scenes $d; s=$?; rm -rf $d; exit $s")
set_tests_properties(test_cost PROPERTIES TIMEOUT 300)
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
# from a scratch build directory (this one's install_manifest.txt untouched, nothing rebuilt here),
# cmake --install into a moved prefix, run, plot, precision, a scene-defined system, man -l, the
# installed uninstall; the Debian package's fields and contents, installed into and removed from a
# scratch root (tests/test_install.sh). It builds the binary once more: a longer timeout.
if(NOT CL_SANITIZE)
  add_test(NAME test_install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(test_install PROPERTIES TIMEOUT 1500 LABELS install)
endif()
# scripts/uninstall on a scratch prefix with a planted link, a linked directory, paths outside the
# prefix, a FIFO and a directory in its manifest: only the listed regular files under it go.
add_test(NAME test_uninstall COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_uninstall.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(test_uninstall PROPERTIES TIMEOUT 60)

# What `run` writes beside its target and refuses (tests/test_outputs.sh): targets that are not
# regular files, links at the temporary and journal names, killed runs' leftovers, edited journals.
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

# The house rules (docs/manual/layout.md): includes follow the layers, each object exports only its own
# names; each check is also run on a deliberate violation and must reject it.
add_test(NAME test_house COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_house.py ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
