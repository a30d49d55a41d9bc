# Every third-party dependency, found once. All are Debian 12 packages listed
# in cmake/debian-packages.txt.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(octomap REQUIRED)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
find_package(embree 3.13 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
# DDS-Security: the key folder checks (libcrypto); keys are made with the openssl tool.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree filters io)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(assimp REQUIRED)
include(GoogleTest)

# octomap's config exports plain variables and non-namespaced targets.
if(NOT TARGET mcq::octomap)
  add_library(mcq::octomap INTERFACE IMPORTED)
  target_include_directories(mcq::octomap INTERFACE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(mcq::octomap INTERFACE ${OCTOMAP_LIBRARIES})
endif()
# pcl_io drags in VTK, whose VTK::mpi names MPI::MPI_C; FindMPI cannot make
# that target in a C++-only project, so generation would fail. The MPI
# libraries reach the link through VTK's shared libraries, so an empty
# placeholder is enough.
if(NOT TARGET MPI::MPI_C)
  add_library(MPI::MPI_C INTERFACE IMPORTED GLOBAL)
endif()
# PCL likewise: one interface target with what we use.
if(NOT TARGET mcq::pcl)
  add_library(mcq::pcl INTERFACE IMPORTED)
  target_include_directories(mcq::pcl INTERFACE ${PCL_INCLUDE_DIRS})
  target_link_libraries(mcq::pcl INTERFACE pcl_common pcl_kdtree pcl_filters)
  add_library(mcq::pcl_io INTERFACE IMPORTED)
  target_link_libraries(mcq::pcl_io INTERFACE mcq::pcl pcl_io)
endif()
