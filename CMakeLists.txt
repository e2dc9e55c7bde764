# netdae: acausal DAE component modeling, sorted symbolically, integrated with SUNDIALS IDA + KLU.
cmake_minimum_required(VERSION 3.25)
project(netdae VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NETDAE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NETDAE_WERROR "Treat warnings as errors" OFF)

add_compile_options(-Wall -Wextra)
# g++ 12 reports -Wrestrict false positives inside libstdc++ for `"x" + std::string` at -O2
# (GCC bug 105329); the warning stays on for C, off for C++ until the compiler is fixed.
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wno-restrict>)
if(NETDAE_WERROR)
  add_compile_options(-Werror)
endif()
if(NETDAE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED CONFIG HINTS /usr/lib/x86_64-linux-gnu/cmake/sundials)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_path(UDUNITS2_INCLUDE_DIR udunits2.h PATHS /usr/include/udunits2 REQUIRED)
find_library(UDUNITS2_LIBRARY udunits2 REQUIRED)
find_path(KLU_INCLUDE_DIR klu.h PATHS /usr/include/suitesparse REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)

# Everything but the command's main() goes into one library that tests and benchmarks link.
file(GLOB_RECURSE NETDAE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/core/*.cc
  ${CMAKE_SOURCE_DIR}/components/*.cc
  ${CMAKE_SOURCE_DIR}/solver/*.cc
  ${CMAKE_SOURCE_DIR}/tools/netdae/*.cc)
list(FILTER NETDAE_SOURCES EXCLUDE REGEX ".*/tools/netdae/main\\.cc$")
add_library(netdae_lib STATIC ${NETDAE_SOURCES})
target_include_directories(netdae_lib PUBLIC ${CMAKE_SOURCE_DIR} ${UDUNITS2_INCLUDE_DIR} ${KLU_INCLUDE_DIR}
  ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(netdae_lib PUBLIC NETDAE_VERSION="${PROJECT_VERSION}"
  NETDAE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(netdae_lib PUBLIC
  Eigen3::Eigen nlohmann_json::nlohmann_json CLI11::CLI11
  SUNDIALS::ida_shared SUNDIALS::kinsol_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunmatrixdense_shared
  SUNDIALS::sunlinsolklu_shared SUNDIALS::sunlinsoldense_shared SUNDIALS::generic_shared
  ${KLU_LIBRARY} ${UDUNITS2_LIBRARY} ${HDF5_C_LIBRARIES} m)

add_executable(netdae tools/netdae/main.cc)
target_link_libraries(netdae PRIVATE netdae_lib)
set_target_properties(netdae PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
