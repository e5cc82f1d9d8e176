# canyon-eval: evaluates recordings (canyon-record, canyon-offline --record) against ground truth:
# Table 2, the window sweep (Fig. 8), residual mixtures (Figs. 10-12) and PNG plots. The numbers
# come from the library canyon_eval; plots/*.py only draw the CSV files it writes.
file(GLOB CANYON_EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CANYON_EVAL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(canyon_eval STATIC ${CANYON_EVAL_SOURCES})
target_include_directories(canyon_eval PUBLIC ${CANYON_SOURCE_DIR})
target_link_libraries(canyon_eval PUBLIC canyon::evaluation fmt::fmt)

# Debian's interpreter, where python3-matplotlib lives (a python3 earlier on PATH may lack it).
find_program(CANYON_PLOT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT CANYON_PLOT_PYTHON)
  set(CANYON_PLOT_PYTHON python3)
endif()
target_compile_definitions(canyon_eval PRIVATE
  CANYON_PLOT_SCRIPT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots"
  CANYON_PLOT_PYTHON="${CANYON_PLOT_PYTHON}")

add_executable(canyon-eval main.cpp)
target_link_libraries(canyon-eval PRIVATE canyon_eval CLI11::CLI11)
install(TARGETS canyon-eval)
