#ifndef EVOLOOP_GA_ATOMIC_FILE_H_
#define EVOLOOP_GA_ATOMIC_FILE_H_

#include <string>

namespace evoloop::ga {

// Writes `content` to `path` so that a reader (or a restart after a crash) sees either the old
// file or the whole new one: a temporary file in the same folder, fsync, rename, fsync of the
// folder. Throws std::runtime_error with one line (path and strerror) on failure; the temporary
// file is removed then.
void WriteFileAtomically(const std::string& path, const std::string& content);

// Appends `content` to `path` (created if missing) with one write and fsyncs it before
// returning, so a record is on disk once this returns. Throws std::runtime_error like above.
void AppendDurably(const std::string& path, const std::string& content);

}  // namespace evoloop::ga

#endif  // EVOLOOP_GA_ATOMIC_FILE_H_
