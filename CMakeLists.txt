cmake_minimum_required(VERSION 3.20)
project(hullmap VERSION 0.1.0 LANGUAGES CXX)

# hullmap: flat-port underwater stereo to textured hull models.
# SPDX-License-Identifier: GPL-3.0-or-later

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HULLMAP_BUILD_TESTS "Build the GoogleTest tests and benchmarks" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
# Debian's Ceres target names its static library, whose objects carry
# their own copies of Eigen's templates (product blocking sizes, GEMM
# buffers) compiled for plain x86-64. Linked statically they are merged
# with hullmap's copies of the same templates, compiled for this build's
# vector unit, and the linker keeps one of each: Ceres' code then ran on
# blocking computed for AVX-512 (`calibrate air` died freeing a buffer in
# Ceres' covariance). The shared library keeps its Eigen code to itself
# (it exports none of it), so it is linked instead.
find_library(HULLMAP_CERES_SHARED_LIBRARY NAMES libceres.so)
if(HULLMAP_CERES_SHARED_LIBRARY)
  set_target_properties(Ceres::ceres PROPERTIES IMPORTED_LOCATION "${HULLMAP_CERES_SHARED_LIBRARY}"
                                                IMPORTED_LOCATION_RELEASE "${HULLMAP_CERES_SHARED_LIBRARY}")
else()
  message(FATAL_ERROR "hullmap needs Ceres' shared library (Debian's libceres3; scripts/install-dependencies.sh installs it)")
endif()
# imgcodecs for the tests only: they read the program's files back with
# OpenCV's decoders, as a user's tools would. The program itself codes its
# images with the formats' own libraries (libs/dataset/image_codecs.h).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco features2d)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(TIFF REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
# Debian's PCL config looks for VTK (an optional dependency of its 2d
# module, which features pulls in), and VTK's config then fails for want of
# MPI: fusion needs neither, so VTK is not looked for. The filters for the
# tests, which compare fusion's with PCL's own.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK TRUE)
find_package(PCL 1.13 REQUIRED COMPONENTS common features filters)
# glTF export, and the tests that read it back.
find_package(TinyGLTF REQUIRED)
# Texturing's view selection: Boost.Graph's max-flow (headers only).
find_package(Boost 1.74 REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic)
# The model never reads errno after a maths call; without this flag every
# sqrt carries an errno branch and cannot be combined or scheduled freely.
add_compile_options(-fno-math-errno)
# The renderer traces rays several at a time in vectors of doubles
# (core/lanes.h), as wide as the target's SIMD registers: the project is
# built for the vector unit of the machine that builds it (the one the
# README's commands run on), x86-64-v4 where it has AVX-512 and x86-64-v3
# where it has AVX2 and FMA. Every translation unit is built for the same
# target, so GCC's warning that such vectors pass differently on other
# targets does not apply. Contraction into fused multiply-adds stays off,
# so that results are the same bytes on every target.
# -DHULLMAP_ARCH=x86-64 (or x86-64-v3, ...) builds for another target.
set(HULLMAP_ARCH "" CACHE STRING "the -march to build for; empty: the build machine's vector unit")
include(CheckCXXSourceRuns)
if(HULLMAP_ARCH)
  add_compile_options(-march=${HULLMAP_ARCH})
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  check_cxx_source_runs("
    int main() {
      return __builtin_cpu_supports(\"avx512f\") && __builtin_cpu_supports(\"avx512bw\") &&
             __builtin_cpu_supports(\"avx512cd\") && __builtin_cpu_supports(\"avx512dq\") &&
             __builtin_cpu_supports(\"avx512vl\") ? 0 : 1;
    }" HULLMAP_BUILD_MACHINE_HAS_AVX512)
  check_cxx_source_runs("
    int main() { return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
    HULLMAP_BUILD_MACHINE_HAS_AVX2)
  if(HULLMAP_BUILD_MACHINE_HAS_AVX512)
    add_compile_options(-march=x86-64-v4)
  elseif(HULLMAP_BUILD_MACHINE_HAS_AVX2)
    add_compile_options(-march=x86-64-v3)
  endif()
endif()
# Eigen aligns its fixed-size types to the widest vector the target has,
# which would change the layout of the structs that Debian's Ceres, built
# for plain x86-64, shares with hullmap: keep its alignment at 16 bytes.
add_compile_definitions(EIGEN_MAX_ALIGN_BYTES=16)
add_compile_options(-ffp-contract=off -Wno-psabi)

add_subdirectory(libs)
add_subdirectory(mapping)
add_subdirectory(meshing)
add_subdirectory(texturing)
add_subdirectory(slam)
add_subdirectory(cli)

if(HULLMAP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests)
endif()
