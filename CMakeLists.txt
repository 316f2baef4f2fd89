cmake_minimum_required(VERSION 3.18)
project(chaoslab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
option(CL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# SUNDIALS 7: the optimised static build of Debian 13's source package that dev/build-sundials
# leaves in build/sundials (whatever the build directory); no other SUNDIALS is used. 7.x exports
# SameMajorVersion compatibility: give no version, check it here.
set(CL_SUNDIALS_LOCAL_DIR "${CMAKE_SOURCE_DIR}/build/sundials")
set(CL_SUNDIALS_LOCAL_CONFIG "${CL_SUNDIALS_LOCAL_DIR}/install/lib/cmake/sundials")
if(NOT EXISTS "${CL_SUNDIALS_LOCAL_DIR}/stamp" OR NOT EXISTS "${CL_SUNDIALS_LOCAL_CONFIG}/SUNDIALSConfig.cmake")
  message(FATAL_ERROR "no SUNDIALS 7 in ${CL_SUNDIALS_LOCAL_DIR}: run dev/build-sundials (or scripts/install-deps) first")
endif()
unset(SUNDIALS_DIR CACHE)
find_package(SUNDIALS REQUIRED CONFIG COMPONENTS core arkode cvode nvecserial
  PATHS "${CL_SUNDIALS_LOCAL_CONFIG}" NO_DEFAULT_PATH)
file(STRINGS "${CL_SUNDIALS_LOCAL_DIR}/stamp" CL_SUNDIALS_BUILD REGEX "^description=")
string(REGEX REPLACE "^description=" "" CL_SUNDIALS_BUILD "${CL_SUNDIALS_BUILD}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CL_SUNDIALS_LOCAL_DIR}/stamp")
message(STATUS "SUNDIALS ${SUNDIALS_VERSION}: ${CL_SUNDIALS_BUILD}")
if(SUNDIALS_VERSION VERSION_LESS 7.1 OR NOT SUNDIALS_VERSION VERSION_LESS 8)
  message(FATAL_ERROR "chaoslab needs SUNDIALS 7.x, at least 7.1 (found ${SUNDIALS_VERSION}): run dev/build-sundials")
endif()
find_package(GSL 2.6 REQUIRED)
# The serial HDF5, explicitly: with libopenmpi-dev (and possibly libhdf5-openmpi-dev) installed, the
# `hdf5` pkg-config alias and h5pcc point at the MPI flavour; FindHDF5 with HDF5_PREFER_PARALLEL off
# uses h5cc, the serial build. Only rank 0 writes files, so the MPI flavour is never wanted.
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 REQUIRED COMPONENTS C HL)
if(HDF5_IS_PARALLEL)
  message(FATAL_ERROR "FindHDF5 found a parallel (MPI) HDF5 (${HDF5_C_LIBRARIES}): chaoslab needs the serial one "
          "(libhdf5-dev; set HDF5_C_COMPILER_EXECUTABLE=/usr/bin/h5cc)")
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
# Scene-defined systems: GiNaC (computer algebra, C++), nettle (SHA-256 of the compiled-code cache).
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
find_package(OpenMP REQUIRED COMPONENTS C)
# MPI (optional): found, src/sweep/mpi.c is built with it and CL_HAVE_MPI is defined (the "mpi" sweep
# executor, `mpirun -np N chaoslab run SCENE`); not found, chaoslab builds without it.
option(CL_MPI "Build the MPI sweep executor when MPI is found" ON)
if(CL_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(MPI_C_FOUND)
  message(STATUS "MPI ${MPI_C_VERSION}: the mpi sweep executor is built (${MPI_C_LIBRARIES})")
else()
  message(STATUS "MPI not found (or CL_MPI=OFF): no mpi sweep executor")
endif()

add_compile_definitions(_DEFAULT_SOURCE)
add_compile_options(-Wall -Wextra -Wshadow -Werror=deprecated-declarations $<$<COMPILE_LANGUAGE:C>:-Werror=implicit-function-declaration>
  $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes> $<$<COMPILE_LANGUAGE:C>:-Wmissing-prototypes>)
if(CL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Code version for the HDF5 provenance: git revision at configure time (plus "-dirty").
execute_process(COMMAND git describe --always --dirty --abbrev=12
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE CL_GIT_REVISION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CL_GIT_REVISION)
  set(CL_GIT_REVISION "unknown")
endif()

# The sources, folder by folder (src/README-less: docs/manual/layout.md says what each holds). Adding a
# system, engine, analysis, executor or command is a new file here plus its table row.
set(CL_CORE_SOURCES
  src/registry.c src/status.c src/util.c src/expr.c src/run.c src/run_scene.c src/member.c src/journal.c src/cost.c
  src/precision.c)
set(CL_SCENE_SOURCES src/scene/scene.c src/scene/keys.c src/scene/read.c src/scene/resolve.c src/scene/checks.c
  src/scene/sweep.c src/scene/derive.c)
set(CL_SYSTEM_SOURCES src/system/system.c src/system/model.c src/system/surface.c src/system/draw.c
  src/system/spring_pendulum.c src/system/pendulum.c src/system/thesis_ivp.c)
set(CL_USER_SOURCES src/system/user/read.c src/system/user/bind.c src/system/user/draw.c src/system/user/ode.c
  src/system/user/lagrangian.c src/system/user/massmatrix.c
  src/system/user/symbolic.cc src/system/user/cprint.cc src/system/user/compiled.c)
set(CL_ENGINE_SOURCES src/engine/engine.c src/engine/methods.c src/engine/arkode.c src/engine/erk.c src/engine/sprk.c
  src/engine/cvode.c src/engine/gsl.c src/engine/nvector_small.c src/engine/stability.c)
set(CL_ANALYSIS_SOURCES src/analysis/trajectory.c src/analysis/section.c src/analysis/sensitivity.c
  src/analysis/lyapunov.c src/analysis/lyapunov_qr.c src/analysis/chaos.c src/analysis/verify.c
  src/analysis/plan.c src/analysis/report.c)
set(CL_SWEEP_SOURCES src/sweep/sweep.c src/sweep/openmp.c src/sweep/serial.c)
if(MPI_C_FOUND)
  list(APPEND CL_SWEEP_SOURCES src/sweep/mpi.c)
endif()
set(CL_OUTPUT_SOURCES src/output/file.c src/output/provenance.c src/output/hdf5.c src/output/hdf5_read.c src/output/frames.c)
set(CL_CLI_SOURCES src/main.c src/cli/cli.c src/cli/datadir.c src/cli/run.c src/cli/precision.c src/cli/dump.c src/cli/info.c
  src/cli/plot.c src/cli/show.c src/cli/list.c
  src/cli/animate.c src/cli/gnuplot.c src/cli/man.c src/cli/complete.c)
list(APPEND CL_CORE_SOURCES ${CL_SCENE_SOURCES} ${CL_SYSTEM_SOURCES} ${CL_USER_SOURCES} ${CL_ENGINE_SOURCES}
  ${CL_ANALYSIS_SOURCES} ${CL_SWEEP_SOURCES} ${CL_OUTPUT_SOURCES})
add_library(chaoslab_core STATIC ${CL_CORE_SOURCES})
target_include_directories(chaoslab_core PUBLIC include src)
# Where the installed binary finds its data (datadir.c): PREFIX/share/chaoslab relative to PREFIX/bin;
# the source tree only for the binary in this build tree.
include(GNUInstallDirs)
set(CL_DATA_DESTINATION "${CMAKE_INSTALL_DATADIR}/chaoslab")
file(RELATIVE_PATH CL_DATA_REL "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${CL_DATA_DESTINATION}")
target_compile_definitions(chaoslab_core PRIVATE
  CL_VERSION="${PROJECT_VERSION}" CL_GIT_REVISION="${CL_GIT_REVISION}"
  CL_GSL_VERSION="${GSL_VERSION}" CL_SUNDIALS_BUILD="${CL_SUNDIALS_BUILD}"
  CL_DATA_REL="${CL_DATA_REL}" CL_BUILD_DIR="${CMAKE_BINARY_DIR}" CL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(chaoslab_core PUBLIC SUNDIALS::core SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::nvecserial
  GSL::gsl hdf5::hdf5 hdf5::hdf5_hl PkgConfig::INIH PkgConfig::GINAC PkgConfig::NETTLE OpenMP::OpenMP_C ${CMAKE_DL_LIBS} m)
if(MPI_C_FOUND)
  target_compile_definitions(chaoslab_core PUBLIC CL_HAVE_MPI=1)
  target_link_libraries(chaoslab_core PUBLIC MPI::MPI_C)
endif()

add_executable(chaoslab ${CL_CLI_SOURCES})
target_link_libraries(chaoslab PRIVATE chaoslab_core)
target_compile_definitions(chaoslab PRIVATE CL_DATA_REL="${CL_DATA_REL}" CL_BUILD_DIR="${CMAKE_BINARY_DIR}"
  CL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# ---- Installing: `cmake --install build --prefix P` (README "Install") ----
# P/bin/chaoslab, P/share/chaoslab/{scripts,scenes}, the man page generated from the key table
# (`chaoslab man`), the bash completion, and P/share/chaoslab/uninstall with the manifest it reads,
# P/share/chaoslab/install_manifest.txt (written last, below). Uninstall: P/share/chaoslab/uninstall.
install(TARGETS chaoslab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB CL_GP_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scripts/gnuplot/*.gp)
install(FILES ${CL_GP_SCRIPTS} DESTINATION ${CL_DATA_DESTINATION}/scripts)
file(GLOB CL_SCENES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/scenes/*.ini)
install(FILES ${CL_SCENES} DESTINATION ${CL_DATA_DESTINATION}/scenes)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/chaoslab.1
  COMMAND $<TARGET_FILE:chaoslab> man > ${CMAKE_BINARY_DIR}/chaoslab.1
  DEPENDS chaoslab COMMENT "chaoslab.1: the man page from the key table")
add_custom_target(manpage ALL DEPENDS ${CMAKE_BINARY_DIR}/chaoslab.1)
install(FILES ${CMAKE_BINARY_DIR}/chaoslab.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_SOURCE_DIR}/data/completion/chaoslab.bash
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME chaoslab)
install(PROGRAMS ${CMAKE_SOURCE_DIR}/scripts/uninstall DESTINATION ${CL_DATA_DESTINATION})
# The manifest in the prefix: every file this install wrote, relative to the prefix (so it moves with
# it), itself last; scripts/uninstall removes exactly those. The last install rule of the project.
install(CODE "set(CL_MANIFEST_REL \"${CL_DATA_DESTINATION}/install_manifest.txt\")")
install(CODE [[
  set(_cl_root "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}")
  set(_cl_text "# chaoslab install manifest: the files `cmake --install` wrote under its prefix, relative to it\n")
  foreach(_cl_f IN LISTS CMAKE_INSTALL_MANIFEST_FILES)
    foreach(_cl_p IN ITEMS "${_cl_root}/" "${CMAKE_INSTALL_PREFIX}/")
      string(LENGTH "${_cl_p}" _cl_n)
      string(SUBSTRING "${_cl_f}" 0 ${_cl_n} _cl_head)
      if(_cl_head STREQUAL _cl_p)
        string(SUBSTRING "${_cl_f}" ${_cl_n} -1 _cl_f)
        break()
      endif()
    endforeach()
    if(IS_ABSOLUTE "${_cl_f}")
      message(FATAL_ERROR "chaoslab: ${_cl_f} is installed outside the prefix ${_cl_root}")
    endif()
    string(APPEND _cl_text "${_cl_f}\n")
  endforeach()
  string(APPEND _cl_text "${CL_MANIFEST_REL}\n")
  message(STATUS "Installing: ${_cl_root}/${CL_MANIFEST_REL}")
  file(WRITE "${_cl_root}/${CL_MANIFEST_REL}" "${_cl_text}")
  list(APPEND CMAKE_INSTALL_MANIFEST_FILES "${_cl_root}/${CL_MANIFEST_REL}")
]])

# ---- The Debian package: scripts/package (cpack -G DEB) ----
# Installed under /usr; runtime dependencies from dpkg-shlibdeps on the binary (SUNDIALS is linked
# statically from build/sundials); gnuplot draws the figures, gcc compiles systems written in a scene.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME chaoslab)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "chaoslab maintainers <chaoslab@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "simulate chaotic mechanical systems from scene files (HDF5 out, gnuplot figures)")
set(CPACK_PACKAGE_DESCRIPTION "chaoslab turns a scene (an INI file: a dynamical system, its parameters, effects,
initial state, integrator and analyses) into an HDF5 file: trajectories, Poincare sections, bifurcation diagrams,
Lyapunov exponents, chaos indicators, work-precision studies; gnuplot scripts render the figures.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "gnuplot-nox | gnuplot")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gcc, libc6-dev, openmpi-bin")
set(CPACK_STRIP_FILES ON)
include(CPack)

enable_testing()
add_subdirectory(tests)
