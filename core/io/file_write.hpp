// Writing output files so that they are never lost: the bytes go to a new temporary
// file in the target's directory, every write is checked, the file is fsync'ed and closed (both
// checked), then renamed over the target (and the directory fsync'ed). On any failure the
// temporary file is removed, the old target is untouched, and an Error (Io) is thrown.
//
// Targets:
//  - a regular file or a new name: replaced atomically; an existing file's permission bits are
//    kept, a new one gets 0666 & ~umask;
//  - a symlink: followed (realpath), so the file it points to is replaced in its own directory
//    and the link stays a link;
//  - anything that is not a regular file (a directory, /dev/full or another device, a FIFO, or a
//    link to one) or a dangling symlink: refused with ErrorKind::Io before anything is written.
#pragma once

#include <cstddef>
#include <string>

namespace aerial {

void write_file_replace(const std::string& path, const void* data, std::size_t size);

}  // namespace aerial
