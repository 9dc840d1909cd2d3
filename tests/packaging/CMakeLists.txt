# A project outside the dodeca tree that uses the installed package: find_package(dodeca), link
# dodeca::dodeca, nothing else. Built and run by the packaging tests (tests/CMakeLists.txt) against
# a prefix that `cmake --install` filled; by hand:
#   cmake -S tests/packaging -B /tmp/consumer -DCMAKE_PREFIX_PATH=<prefix> && cmake --build /tmp/consumer
cmake_minimum_required(VERSION 3.21)
project(dodeca_consumer LANGUAGES CXX)

find_package(dodeca 0.1 CONFIG REQUIRED)
message(STATUS "dodeca ${dodeca_VERSION} from ${dodeca_DIR}")

add_executable(dodeca_consumer consumer.cpp)
target_link_libraries(dodeca_consumer PRIVATE dodeca::dodeca)
