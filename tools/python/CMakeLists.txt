# The Python package rlnav: rlnav/ (pure Python: Gymnasium API, spaces, runs) and the extension
# rlnav._core. In the build tree it is importable with PYTHONPATH=<build>/python.
# NO_EXTRAS: no LTO (minutes of link time for nothing measurable here).
pybind11_add_module(_core NO_EXTRAS rlnav_core.cpp)
target_link_libraries(_core PRIVATE rlnav::run)
if(RLNAV_RENDER)
  target_link_libraries(_core PRIVATE rlnav::render)
  target_compile_definitions(_core PRIVATE RLNAV_HAVE_RENDER=1)
endif()
set(RLNAV_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/rlnav)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${RLNAV_PYTHON_DIR})
file(GLOB RLNAV_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rlnav/*.py)
foreach(f ${RLNAV_PY_SOURCES})
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${RLNAV_PYTHON_DIR}/${n} COPYONLY)
endforeach()
configure_file(_paths.py.in ${RLNAV_PYTHON_DIR}/_paths.py @ONLY)
set(RLNAV_PYTHON_INSTALL_DIR "lib/python3.${Python3_VERSION_MINOR}/dist-packages" CACHE STRING
    "Where cmake --install puts the rlnav package (relative to the prefix; on sys.path of Debian's python3 for /usr/local)")
install(TARGETS _core LIBRARY DESTINATION ${RLNAV_PYTHON_INSTALL_DIR}/rlnav)
install(FILES ${RLNAV_PY_SOURCES} ${RLNAV_PYTHON_DIR}/_paths.py DESTINATION ${RLNAV_PYTHON_INSTALL_DIR}/rlnav)
