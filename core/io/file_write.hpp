// Writing output files so that they are never lost: the bytes go to a new temporary
// file in the target's directory, every write is checked, the file is closed (checked), then
// renamed over the target. On any failure the temporary file is removed, the old target is
// untouched, and an Error (Io) is thrown.
//
// What this guarantees: the target holds the old file or the whole new one, never a part, whatever
// happens to the process (a crash, a full disk, a write error). What it does not by default: that
// the new file survives a crash of the whole system (power loss) right after the call; the file
// system writes it back in its own time, as for most programs' output. With AERIAL_FSYNC=1 in the
// environment the file is also fsync'ed (checked) before the rename and its directory after it, so
// the new file is on the disk when the call returns; that waits for a disk write of the whole
// file, which for a large uncompressed image takes longer than encoding it.
//
// The temporary file is named .aerial-<pid>-<n>.tmp (short: it fits beside a target whose name
// has NAME_MAX bytes) and is flock'ed while it is written. A writer that died mid-write (kill -9,
// a crash) leaves its temporary file behind; the next write into that directory removes every
// such file whose pid is no longer a process and which no one holds locked.
//
// Targets:
//  - a regular file or a new name: replaced atomically; an existing file's permission bits,
//    owner and group are kept (owner and group where the writer may set them: root may, another
//    writer keeps the group when it belongs to it, and otherwise the new file is the writer's);
//    a new one gets 0666 & ~umask;
//  - a file with several hard links: the rename gives the target's name a new file; its other
//    names keep the old contents (the link is replaced, not written through);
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
