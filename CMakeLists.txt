cmake_minimum_required(VERSION 3.18)
project(chaoslab VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
option(CL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# SUNDIALS: prefer the optimised static build of Debian's source package that scripts/build-sundials
# leaves in build/sundials (whatever the build directory), else the system one (Debian's binary
# package is compiled without optimisation: 2-3x slower, same results). 6.4.1 exports
# SameMajorVersion compatibility: give no version, check it here.
option(CL_SUNDIALS_LOCAL "Use the SUNDIALS built by scripts/build-sundials when there" ON)
set(CL_SUNDIALS_LOCAL_DIR "${CMAKE_SOURCE_DIR}/build/sundials")
set(CL_SUNDIALS_LOCAL_CONFIG "${CL_SUNDIALS_LOCAL_DIR}/install/lib/cmake/sundials")
set(_cl_sun_local OFF)
if(CL_SUNDIALS_LOCAL AND EXISTS "${CL_SUNDIALS_LOCAL_DIR}/stamp"
   AND EXISTS "${CL_SUNDIALS_LOCAL_CONFIG}/SUNDIALSConfig.cmake")
  set(_cl_sun_local ON)
endif()
# SUNDIALS_DIR is cached by find_package: forget it when it names the other choice.
if(DEFINED CACHE{SUNDIALS_DIR})
  string(FIND "${SUNDIALS_DIR}" "${CL_SUNDIALS_LOCAL_DIR}/" _cl_pos)
  if(_cl_sun_local AND NOT _cl_pos EQUAL 0 OR NOT _cl_sun_local AND _cl_pos EQUAL 0)
    unset(SUNDIALS_DIR CACHE)
  endif()
endif()
if(_cl_sun_local)
  find_package(SUNDIALS REQUIRED CONFIG COMPONENTS arkode cvode nvecserial
    PATHS "${CL_SUNDIALS_LOCAL_CONFIG}" NO_DEFAULT_PATH)
  file(STRINGS "${CL_SUNDIALS_LOCAL_DIR}/stamp" CL_SUNDIALS_BUILD REGEX "^description=")
  string(REGEX REPLACE "^description=" "" CL_SUNDIALS_BUILD "${CL_SUNDIALS_BUILD}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CL_SUNDIALS_LOCAL_DIR}/stamp")
else()
  find_package(SUNDIALS REQUIRED CONFIG COMPONENTS arkode cvode nvecserial)
  set(CL_SUNDIALS_BUILD "SUNDIALS from ${SUNDIALS_DIR}")
  execute_process(COMMAND dpkg-query -S "${SUNDIALS_DIR}/SUNDIALSConfig.cmake"
    OUTPUT_VARIABLE _cl_owner RESULT_VARIABLE _cl_rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_cl_rc EQUAL 0 AND _cl_owner MATCHES "^([^:]+)")
    set(_cl_pkg "${CMAKE_MATCH_1}")
    execute_process(COMMAND dpkg-query -W -f=\${Version} "${_cl_pkg}"
      OUTPUT_VARIABLE _cl_pver OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    set(CL_SUNDIALS_BUILD "Debian binary package ${_cl_pkg} ${_cl_pver}, unoptimised")
  endif()
endif()
if(NOT CL_SUNDIALS_BUILD)
  set(CL_SUNDIALS_BUILD "unknown build")
endif()
message(STATUS "SUNDIALS ${SUNDIALS_VERSION}: ${CL_SUNDIALS_BUILD}")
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

# Every src/*.c but the command line (main.c, cli*.c) is the library: adding a system, engine,
# analysis or sweep executor is a new file plus its table row, no edit here.
file(GLOB CL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.c)
file(GLOB CL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/main.c ${CMAKE_SOURCE_DIR}/src/cli*.c)
list(REMOVE_ITEM CL_CORE_SOURCES ${CL_CLI_SOURCES})
add_library(chaoslab_core STATIC ${CL_CORE_SOURCES})
target_include_directories(chaoslab_core PUBLIC include)
target_compile_definitions(chaoslab_core PRIVATE
  CL_VERSION="${PROJECT_VERSION}" CL_GIT_REVISION="${CL_GIT_REVISION}"
  CL_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts" CL_GSL_VERSION="${GSL_VERSION}"
  CL_SUNDIALS_BUILD="${CL_SUNDIALS_BUILD}")
target_link_libraries(chaoslab_core PUBLIC SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::nvecserial
  GSL::gsl hdf5::hdf5 hdf5::hdf5_hl PkgConfig::INIH OpenMP::OpenMP_C m)

add_executable(chaoslab ${CL_CLI_SOURCES})
target_link_libraries(chaoslab PRIVATE chaoslab_core)

enable_testing()
add_subdirectory(tests)
