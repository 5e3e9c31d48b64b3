add_subdirectory(src)
# The Python package `tribosim` (TRIBOSIM_PYTHON; on when pybind11 and Python 3 are found).
add_subdirectory(python)
