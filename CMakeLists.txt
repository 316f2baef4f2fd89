cmake_minimum_required(VERSION 3.18)
project(chaoslab VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
option(CL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# SUNDIALS 6.4.1 exports SameMajorVersion compatibility: give no version, check it here.
find_package(SUNDIALS REQUIRED CONFIG COMPONENTS arkode cvode nvecserial)
if(SUNDIALS_VERSION VERSION_LESS 6.4)
  message(FATAL_ERROR "chaoslab needs SUNDIALS >= 6.4 (found ${SUNDIALS_VERSION})")
endif()
find_package(GSL 2.6 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
find_package(OpenMP REQUIRED COMPONENTS C)

add_compile_definitions(_DEFAULT_SOURCE)
add_compile_options(-Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes)
if(CL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Code version for the HDF5 provenance: git revision at configure time (plus "-dirty").
execute_process(COMMAND git describe --always --dirty --abbrev=12
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE CL_GIT_REVISION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CL_GIT_REVISION)
  set(CL_GIT_REVISION "unknown")
endif()

add_library(chaoslab_core STATIC
  src/status.c src/expr.c src/scene.c src/registry.c src/model.c
  src/system_spring_pendulum.c src/system_thesis_ivp.c
  src/methods.c src/integrator_arkode_erk.c src/integrator_cvode.c src/integrator_gsl.c
  src/section.c src/lyapunov.c src/precision.c src/run.c src/output_hdf5.c)
target_include_directories(chaoslab_core PUBLIC include)
target_compile_definitions(chaoslab_core PRIVATE
  CL_VERSION="${PROJECT_VERSION}" CL_GIT_REVISION="${CL_GIT_REVISION}"
  CL_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts" CL_GSL_VERSION="${GSL_VERSION}")
target_link_libraries(chaoslab_core PUBLIC SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::nvecserial
  GSL::gsl hdf5::hdf5 hdf5::hdf5_hl PkgConfig::INIH OpenMP::OpenMP_C m)

add_executable(chaoslab src/main.c)
target_link_libraries(chaoslab PRIVATE chaoslab_core)

enable_testing()
add_subdirectory(tests)
