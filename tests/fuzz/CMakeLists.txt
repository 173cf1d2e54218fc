# libFuzzer targets (issue 17): a separate, minimal clang build of only the sources the
# harnesses need (never the whole project: CI has 2 cores). Configured by `make fuzz` and
# `make test-fuzz` into build-fuzz/ with clang++; see docs/testing.md "Fuzzing".
cmake_minimum_required(VERSION 3.20)
project(prehend_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(FUZZ_FLAGS -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

# One target per reader of ours (src/io): the file extension and the reader function.
foreach(spec "stl;read_stl;stl_reader" "ply;read_ply;ply_reader" "off;read_off;off_reader"
             "pcd;read_pcd;pcd_reader" "xyz;read_xyz;xyz_reader")
  list(GET spec 0 ext)
  list(GET spec 1 reader)
  list(GET spec 2 file)
  add_executable(fuzz_${ext} fuzz_reader.cpp ${ROOT}/src/io/${file}.cpp ${ROOT}/src/io/text.cpp)
  target_compile_definitions(fuzz_${ext} PRIVATE PREHEND_FUZZ_READER=${reader}
                                                 PREHEND_FUZZ_EXT="${ext}")
  target_include_directories(fuzz_${ext} PRIVATE ${ROOT}/include ${ROOT}/src)
  target_compile_options(fuzz_${ext} PRIVATE ${FUZZ_FLAGS})
  target_link_options(fuzz_${ext} PRIVATE ${FUZZ_FLAGS})
  target_link_libraries(fuzz_${ext} PRIVATE Eigen3::Eigen)
endforeach()

# The server's JSON request checks (src/serve/request_checks.cpp).
add_executable(fuzz_request fuzz_request.cpp ${ROOT}/src/serve/request_checks.cpp)
target_include_directories(fuzz_request PRIVATE ${ROOT}/include ${ROOT}/src)
target_compile_options(fuzz_request PRIVATE ${FUZZ_FLAGS})
target_link_options(fuzz_request PRIVATE ${FUZZ_FLAGS})
target_link_libraries(fuzz_request PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)

# ---- session 5: the model file, the recogniser file and the batch manifests ----------------
# The loaders' own sources are compiled here with the fuzzer's instrumentation. What they link
# to but never reach while loading (SHOT description, pair features, the palm-hold physics,
# sampling, k-d trees: src/features, src/physics, src/body, src/geometry) comes from the main build's
# static libraries, uninstrumented: PREHEND_BUILD is the main build directory (`make
# fuzz-build` builds those libraries there first).
set(PREHEND_BUILD ${ROOT}/build CACHE PATH "the main build directory (its libprehend_*.a)")
set(MAIN_LIBS)
foreach(m features physics body geometry)
  find_library(PREHEND_${m}_LIBRARY prehend_${m} PATHS ${PREHEND_BUILD}
               PATH_SUFFIXES lib src/${m} NO_DEFAULT_PATH REQUIRED)
  list(APPEND MAIN_LIBS ${PREHEND_${m}_LIBRARY})
endforeach()
# The recogniser's loader shares model_file.cpp with the classifiers' (load_classifier names
# the registry): the classifiers come from the main build's learn library there.
find_library(PREHEND_learn_LIBRARY prehend_learn PATHS ${PREHEND_BUILD}
             PATH_SUFFIXES lib src/learn NO_DEFAULT_PATH REQUIRED)
find_package(Threads REQUIRED)
include(${ROOT}/cmake/PrehendFindMl.cmake)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)

# The envelope and its classifier payloads (src/learn), as `prehend predict` loads them.
set(MODEL_FILE_SOURCES ${ROOT}/src/learn/model_file.cpp ${ROOT}/src/data/sha256.cpp
                       ${ROOT}/src/features/feature_set.cpp ${ROOT}/src/learn/libsvm_text.cpp)
set(CLASSIFIER_SOURCES ${ROOT}/src/learn/registry.cpp ${ROOT}/src/learn/common.cpp
    ${ROOT}/src/learn/weka_core.cpp ${ROOT}/src/learn/j48.cpp ${ROOT}/src/learn/nbtree.cpp
    ${ROOT}/src/learn/bayes_net.cpp ${ROOT}/src/learn/knn.cpp ${ROOT}/src/learn/smo.cpp
    ${ROOT}/src/learn/opencv_classifiers.cpp ${ROOT}/src/learn/xgb.cpp
    ${ROOT}/src/learn/xgb_trees.cpp)
add_executable(fuzz_model fuzz_model.cpp ${MODEL_FILE_SOURCES} ${CLASSIFIER_SOURCES})
# The recogniser file (src/recognize): the same envelope, multiple kNN and LIBSVM payloads.
add_executable(fuzz_recognizer fuzz_recognizer.cpp ${MODEL_FILE_SOURCES}
               ${ROOT}/src/recognize/recognizer_file.cpp ${ROOT}/src/recognize/recognize.cpp
               ${ROOT}/src/recognize/libraries.cpp)
foreach(t fuzz_model fuzz_recognizer)
  target_include_directories(${t} PRIVATE ${ROOT}/include ${ROOT}/src)
  target_include_directories(${t} SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR} ${LIBSVM_INCLUDE_DIR}
                                                 ${XGBOOST_INCLUDE_DIR} ${NANOFLANN_INCLUDE_DIR})
  target_compile_options(${t} PRIVATE ${FUZZ_FLAGS})
  target_link_options(${t} PRIVATE ${FUZZ_FLAGS})
  target_link_libraries(${t} PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json
                        ${MAIN_LIBS} ${OPENCV_ML_LIBRARY} ${OPENCV_CORE_LIBRARY} ${LIBSVM_LIBRARY}
                        ${XGBOOST_LIBRARY} Threads::Threads)
endforeach()
target_link_libraries(fuzz_recognizer PRIVATE ${PREHEND_learn_LIBRARY} ${MAIN_LIBS})

# The batch manifests (src/batch/catalogue.cpp): CSV and JSON lines, told apart by extension.
foreach(ext csv jsonl)
  add_executable(fuzz_manifest_${ext} fuzz_manifest.cpp ${ROOT}/src/batch/catalogue.cpp)
  target_compile_definitions(fuzz_manifest_${ext} PRIVATE PREHEND_FUZZ_EXT="${ext}")
  target_include_directories(fuzz_manifest_${ext} PRIVATE ${ROOT}/include ${ROOT}/src)
  target_compile_options(fuzz_manifest_${ext} PRIVATE ${FUZZ_FLAGS})
  target_link_options(fuzz_manifest_${ext} PRIVATE ${FUZZ_FLAGS})
  target_link_libraries(fuzz_manifest_${ext} PRIVATE nlohmann_json::nlohmann_json)
endforeach()

# ---- session 9: the hand file (src/robot/hand_file.cpp), a URDF read by Debian's liburdfdom,
# whose parser (and its TinyXML) is fuzzed with it, uninstrumented.
find_package(urdfdom REQUIRED CONFIG PATHS /usr/lib/x86_64-linux-gnu/urdfdom/cmake)
find_library(PREHEND_resources_LIBRARY prehend_resources PATHS ${PREHEND_BUILD}
             PATH_SUFFIXES lib src/resources NO_DEFAULT_PATH REQUIRED)
add_executable(fuzz_hand fuzz_hand.cpp ${ROOT}/src/robot/hand_file.cpp)
target_include_directories(fuzz_hand PRIVATE ${ROOT}/include ${ROOT}/src)
target_compile_options(fuzz_hand PRIVATE ${FUZZ_FLAGS})
target_link_options(fuzz_hand PRIVATE ${FUZZ_FLAGS})
target_link_libraries(fuzz_hand PRIVATE Eigen3::Eigen urdfdom::urdfdom_model ${PREHEND_resources_LIBRARY})
