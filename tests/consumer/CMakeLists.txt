# A program built against an installed setae (tests/cli_install.sh):
#   cmake -S tests/consumer -B build-consumer -DCMAKE_PREFIX_PATH=PREFIX
# links setae::setae (libsetae.so), or setae::setae_static with -DCONSUMER_STATIC=ON.
cmake_minimum_required(VERSION 3.18)
project(setae_consumer LANGUAGES C)
option(CONSUMER_STATIC "link the static libsetae.a" OFF)
set(CONSUMER_SETAE_VERSION 0.1 CACHE STRING "the setae version asked for")

find_package(setae ${CONSUMER_SETAE_VERSION} REQUIRED)
add_executable(consumer main.c)
if(CONSUMER_STATIC)
  target_link_libraries(consumer PRIVATE setae::setae_static)
else()
  target_link_libraries(consumer PRIVATE setae::setae)
endif()
