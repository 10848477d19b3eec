//! The model directory that `$RAI_PATH` names in file tokens (`Include: <$RAI_PATH/...>`,
//! `mesh: <$RAI_PATH/...>`), as RAI expands it. Process-wide, like RAI's: the Python
//! package sets it at import and in `setRaiPath`, so `raiPath()` and `$RAI_PATH` always
//! name the same directory. Unset, `$RAI_PATH` is left as written.

use std::path::{Path, PathBuf};
use std::sync::RwLock;

static RAI_PATH: RwLock<Option<PathBuf>> = RwLock::new(None);

/// The word file tokens may start with.
pub const RAI_PATH_VARIABLE: &str = "$RAI_PATH";

/// Sets the directory `$RAI_PATH` expands to (`None`: no expansion).
pub fn set_rai_path(dir: Option<PathBuf>) {
    let mut guard = RAI_PATH
        .write()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    *guard = dir;
}

/// The directory `$RAI_PATH` expands to, if set.
#[must_use]
pub fn rai_path() -> Option<PathBuf> {
    RAI_PATH
        .read()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .clone()
}

/// `written` with a leading `$RAI_PATH` (followed by a separator or nothing) replaced by
/// the model directory; anything else unchanged.
#[must_use]
pub fn expand_rai_path(written: &str) -> PathBuf {
    if let Some(rest) = written.strip_prefix(RAI_PATH_VARIABLE) {
        if rest.is_empty() || rest.starts_with('/') || rest.starts_with('\\') {
            if let Some(dir) = rai_path() {
                let rest = rest.trim_start_matches(['/', '\\']);
                return if rest.is_empty() {
                    dir
                } else {
                    dir.join(Path::new(rest))
                };
            }
        }
    }
    PathBuf::from(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expands_only_the_leading_variable() {
        set_rai_path(Some(PathBuf::from("/models")));
        assert_eq!(
            expand_rai_path("$RAI_PATH/panda/panda.g"),
            PathBuf::from("/models/panda/panda.g")
        );
        assert_eq!(expand_rai_path("$RAI_PATH"), PathBuf::from("/models"));
        assert_eq!(expand_rai_path("$RAI_PATHx/a.g"), PathBuf::from("$RAI_PATHx/a.g"));
        assert_eq!(expand_rai_path("a/$RAI_PATH/b"), PathBuf::from("a/$RAI_PATH/b"));
    }
}
