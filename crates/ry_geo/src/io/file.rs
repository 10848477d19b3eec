//! Reading a mesh file from disk: regular files only, of bounded size.
//!
//! A path may name a named pipe (reading blocks until a writer comes, maybe never), a
//! device such as `/dev/zero` (endless), or a directory, also behind a symbolic link. The
//! file is opened non-blocking (a pipe opens at once instead of waiting for a writer),
//! then its type and size are checked on the open handle, so nothing can swap the file
//! between the check and the read; at most [`MAX_MESH_FILE_BYTES`] + 1 bytes are read
//! even if the file grows meanwhile.

use crate::error::GeoError;
use std::io::Read;
use std::path::Path;

/// The largest mesh file the readers accept (512 MiB). The meshes of robot models take a
/// few MB to a few tens of MB; past this a file is taken as a mistake rather than read
/// into memory (a mesh in memory takes up to several times its file size).
pub const MAX_MESH_FILE_BYTES: u64 = 1 << 29;

/// The bytes of a regular file of at most `limit` bytes.
pub(crate) fn read_regular_file(path: &Path, limit: u64) -> Result<Vec<u8>, GeoError> {
    let unreadable = |source| GeoError::MeshUnreadable {
        path: path.to_path_buf(),
        source,
    };
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    std::os::unix::fs::OpenOptionsExt::custom_flags(&mut options, libc::O_NONBLOCK);
    let file = options.open(path).map_err(unreadable)?;
    let metadata = file.metadata().map_err(unreadable)?;
    if !metadata.is_file() {
        return Err(GeoError::NotARegularFile {
            path: path.to_path_buf(),
            kind: file_kind(&metadata.file_type()),
        });
    }
    let too_large = |size| GeoError::FileTooLarge {
        path: path.to_path_buf(),
        size,
        limit,
    };
    if metadata.len() > limit {
        return Err(too_large(metadata.len()));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(metadata.len()).unwrap_or(0));
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(unreadable)?;
    let read = bytes.len() as u64;
    if read > limit {
        return Err(too_large(read));
    }
    Ok(bytes)
}

fn file_kind(kind: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "named pipe";
        }
        if kind.is_char_device() {
            return "character device";
        }
        if kind.is_block_device() {
            return "block device";
        }
        if kind.is_socket() {
            return "socket";
        }
    }
    if kind.is_dir() {
        "directory"
    } else {
        "special file"
    }
}
