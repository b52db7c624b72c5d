#pragma once
/// @file atomic_write.h
/// Outputs appear whole or not at all, and nothing of the user's is lost: every output is written
/// to a temporary path beside its target (same folder, so rename() stays atomic), then renamed
/// into place. A failed write leaves nothing behind; an existing target is replaced only when
/// `overwrite` is set, and an existing folder only when it is recognisably ours.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace vantage {

/// Writes into a temporary path: a file for file outputs, an existing empty folder for folders.
using WriteFn = std::function<void(const std::filesystem::path& tmp)>;
/// Whether an existing folder is one of ours (e.g. a bake bundle) and so may be replaced.
using IsOursFn = std::function<bool(const std::filesystem::path& existing)>;

/// The kind of file an output is, so that an existing file is replaced only when it is of the
/// same kind (a map over a map, never over a user's notes): `looks_like` checks its first bytes.
struct FileKind {
  const char* name = nullptr;  ///< "an OctoMap file", for the message
  bool (*looks_like)(const std::filesystem::path&) = nullptr;  ///< null: any file
  /// The extension an output of this kind must have (".png"), so that what is written is what
  /// the name says (a PNG named p.jpg opens nowhere); null: any name.
  const char* extension = nullptr;
};
namespace file_kind {
extern const FileKind kAny;      ///< no check (outputs whose earlier versions only vantage made)
extern const FileKind kOctoMap;  ///< "# Octomap OcTree" header (.bt and .ot)
extern const FileKind kRecord;   ///< a JSON object with "vantage_version" (a provenance record)
extern const FileKind kPng;      ///< the PNG signature
extern const FileKind kPcd;      ///< a PCD header ("# .PCD" or "VERSION")
extern const FileKind kNpy;      ///< the .npy magic
}  // namespace file_kind

/// Checks, before any long work, that `target` could be written: its folder exists and is
/// writable, and it does not exist unless `overwrite`. With `is_ours` (a folder output), an
/// existing target must also be a folder that is_ours accepts.
/// @throws Error naming the target and the fix; a fix that needs `overwrite` lists it in options().
void checkOutput(const std::filesystem::path& target, bool overwrite, const IsOursFn& is_ours = {});

/// checkOutput for a file output of `kind`: its name has the kind's extension, and an existing
/// file is replaced (with overwrite) only when it looks like one of that kind.
/// @throws Error as checkOutput, "<target>: ... name it with .png", and "<target>: exists and is
///         not a <kind>, so it is not replaced".
void checkFileOutput(const std::filesystem::path& target, bool overwrite, const FileKind& kind);

/// A set of outputs that appear together (a map and its provenance record; a bundle folder).
/// Each is staged to a temporary beside its target; commit() renames them all into place.
/// Destroyed without commit(), it removes what it staged.
class AtomicOutputs {
 public:
  explicit AtomicOutputs(bool overwrite) : overwrite_(overwrite) {}
  AtomicOutputs(const AtomicOutputs&) = delete;
  AtomicOutputs& operator=(const AtomicOutputs&) = delete;
  ~AtomicOutputs();

  /// Stages a file output: write(tmp) creates the file tmp.
  /// @throws Error when checkOutput fails, or whatever write throws (the temporary is removed).
  void file(const std::filesystem::path& target, const WriteFn& write,
            const FileKind& kind = file_kind::kAny);
  /// Stages a folder output: write(tmp) fills the new, empty folder tmp. An existing `target`
  /// is replaced only when overwrite is set and is_ours(target) says it is ours.
  void folder(const std::filesystem::path& target, const WriteFn& write, const IsOursFn& is_ours);
  /// Renames every staged output into place (a replaced folder is moved aside first and removed
  /// after). @throws Error when a rename fails.
  void commit();

 private:
  struct Staged {
    std::filesystem::path target, tmp;
    bool folder;
  };
  void stage(const std::filesystem::path& target, bool folder, const WriteFn& write);
  bool overwrite_;
  std::vector<Staged> staged_;
};

/// One file output: AtomicOutputs with a single file.
void writeAtomically(const std::filesystem::path& target, const WriteFn& write, bool overwrite,
                     const FileKind& kind = file_kind::kAny);

/// A temporary path beside `target` (same folder): TARGET.tmp-PID-N, unique within this process.
std::filesystem::path temporarySibling(const std::filesystem::path& target);

/// Removes the temporaries that runs killed while writing `target` left beside it (TARGET.tmp-
/// PID-N whose process PID no longer exists); every staged output calls it first.
/// @return how many were removed.
int removeStaleTemporaries(const std::filesystem::path& target);

}  // namespace vantage
