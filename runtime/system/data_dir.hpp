// Where dhgen's data files (the bundled model files under robots/) are: beside an installed
// dhgen, or in the source tree it was built from.
#pragma once

#include <filesystem>

namespace dhgen {

/// The folder that holds robots/: <prefix>/share/dhgen when the program or shared library this
/// code runs in lies under an install prefix that has it (<prefix>/bin/dhgen, a Python module
/// under <prefix>/lib/...), otherwise the source tree the build came from.
std::filesystem::path data_dir();

}  // namespace dhgen
