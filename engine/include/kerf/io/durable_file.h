// Making a file's bytes, and its name, survive a power loss: fsync of the file, then of the
// directory that holds it (a rename or a new file is an entry in the directory, which has its
// own blocks). A job is marked done, or a checkpoint counted, only after both.
#pragma once

#include <string>

namespace kerf {

// Both throw std::runtime_error naming the path and the system's reason.
void sync_file(const std::string& path);
void sync_directory_of(const std::string& path);

}  // namespace kerf
