# libcanyon_adapters: readers that turn real receiver and dataset formats (u-blox UBX, RTKLIB time
# tags and solutions, IMU CSV, the GSDC Android files) into canyon's samples. The GNSS models they
# use (broadcast ephemerides, ionosphere, troposphere) are solver/gnss/ (canyon::gnss).
file(GLOB CANYON_ADAPTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(canyon_adapters STATIC ${CANYON_ADAPTER_SOURCES})
target_include_directories(canyon_adapters PUBLIC ${CANYON_SOURCE_DIR})
target_link_libraries(canyon_adapters PUBLIC canyon::gnss canyon::log)
