// The standard library written in FELT (lib/felt/*.felt), compiled into the binary.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace felt::lang {

// (file name, source) of every library file, in the order they are loaded.
const std::vector<std::pair<std::string, std::string>>& stdlib_files();
// The source of one library file by name ("cumulo.felt"), or nullptr.
const std::string* stdlib_source(const std::string& name);

}  // namespace felt::lang
