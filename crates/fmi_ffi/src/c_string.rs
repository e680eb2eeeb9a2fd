//! The one copy of a C string crossing the ABI, in either direction (the host's strings in the
//! exporter, the FMU's in the importer).

#![allow(unsafe_code)]

use std::ffi::{c_char, CStr};

/// Copies a NUL-terminated C string, invalid UTF-8 replaced by U+FFFD; `None` for NULL.
///
/// # Safety
/// `ptr` is NULL or points to a NUL-terminated string valid until the copy is made.
pub unsafe fn copy(ptr: *const c_char) -> Option<String> {
    if ptr.is_null() {
        None
    } else {
        // SAFETY: non-NULL, and the caller guarantees a NUL-terminated string for this call; it
        // is copied at once.
        Some(
            unsafe { CStr::from_ptr(ptr) }
                .to_string_lossy()
                .into_owned(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn null_is_none_and_bytes_are_copied_lossily() {
        // SAFETY: NULL and a NUL-terminated literal, both allowed by the contract.
        let (null, text, bad) = unsafe {
            (
                copy(std::ptr::null()),
                copy(c"tau[1]".as_ptr()),
                copy(c"a\xffb".as_ptr()),
            )
        };
        assert_eq!(null, None);
        assert_eq!(text.as_deref(), Some("tau[1]"));
        assert_eq!(bad.as_deref(), Some("a\u{fffd}b"));
    }
}
