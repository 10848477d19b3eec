//! Reading a scene file from disk: regular files only, of bounded size.
//!
//! A path may name a named pipe (reading blocks until a writer comes, maybe never), a
//! device such as `/dev/zero` (endless) or a directory, also behind a symbolic link. The
//! file is opened non-blocking (a pipe opens at once instead of waiting for a writer), its
//! type and size are checked on the open handle, and at most `limit` + 1 bytes are read
//! even if it grows meanwhile.

use std::io::{Error, ErrorKind, Read};
use std::path::Path;

/// The largest `.g`, `.yml` or URDF file that is read (128 MiB; robot models take a few MB).
pub const MAX_SCENE_FILE_BYTES: u64 = 128 << 20;

/// The text of a regular file of at most [`MAX_SCENE_FILE_BYTES`] (invalid UTF-8 is an
/// error).
///
/// # Errors
/// The OS error; `InvalidInput` ("it is a named pipe, not a regular file") for anything
/// but a regular file; `InvalidData` for a file over the limit or not UTF-8.
pub fn read_scene_text(path: &Path) -> Result<String, Error> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    std::os::unix::fs::OpenOptionsExt::custom_flags(&mut options, libc::O_NONBLOCK);
    let file = options.open(path)?;
    let metadata = file.metadata()?;
    if !metadata.is_file() {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!("it is a {}, not a regular file", file_kind(&metadata.file_type())),
        ));
    }
    let limit = MAX_SCENE_FILE_BYTES;
    let too_large = |size: u64| {
        Error::new(
            ErrorKind::InvalidData,
            format!("it has {size} bytes, more than the limit of {limit} bytes"),
        )
    };
    if metadata.len() > limit {
        return Err(too_large(metadata.len()));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(metadata.len()).unwrap_or(0));
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    String::from_utf8(bytes).map_err(|e| {
        Error::new(
            ErrorKind::InvalidData,
            format!("it is not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        )
    })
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
