//! The Rust half of the FMU logger callback, and the per-instance log sink.
//!
//! `fmi2CallbackLogger` is C-variadic. `logger.c` (compiled by `build.rs`) defines it, formats
//! the message with `vsnprintf`, and calls the non-variadic [`forward`] through the first field of
//! the [`LogSink`] that `componentEnvironment` points to; so no Rust symbol is exported by name.
//! [`forward`] is panic-free: no `unwrap`, a poisoned lock is recovered, and the body runs inside
//! `catch_unwind` (a panic unwinding into the FMU's C frames would abort the process).

#![allow(unsafe_code)]

use std::collections::VecDeque;
use std::ffi::{c_char, c_int, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

use fmi_ffi::fmi2::{fmi2CallbackFunctions, fmi2ComponentEnvironment, fmi2Status, fmi2String};

/// How many log messages an instance keeps; older ones are dropped first.
pub const MAX_LOG_MESSAGES: usize = 256;

/// One message the FMU logged.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogMessage {
    /// The status the FMU gave the message (`fmi2OK` … `fmi2Fatal`).
    pub status: fmi2Status,
    /// The log category (e.g. `logStatusError`), empty if the FMU passed NULL.
    pub category: String,
    /// The instance name the FMU passed.
    pub instance_name: String,
    /// The formatted text (invalid UTF-8 replaced).
    pub text: String,
}

/// The non-variadic forwarder `logger.c` calls: `(sink, instanceName, status, category, text, len)`.
type ForwardFn = unsafe extern "C" fn(
    sink: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    text: *const c_char,
    len: usize,
);

extern "C" {
    /// Defined in `logger.c`: the `fmi2CallbackLogger` handed to the FMU.
    fn exofmu_fmi_import_logger(
        component_environment: fmi2ComponentEnvironment,
        instance_name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
    fn calloc(nobj: usize, size: usize) -> *mut c_void;
    fn free(obj: *mut c_void);
}

/// Where one instance's log messages go. `componentEnvironment` points here.
///
/// `#[repr(C)]` with the forwarder first: `logger.c` reads that field and nothing else.
#[repr(C)]
pub(crate) struct LogSink {
    forward: ForwardFn,
    count: AtomicU64,
    messages: Mutex<VecDeque<LogMessage>>,
}

impl LogSink {
    /// A boxed sink: its address is handed to the FMU, so it must not move.
    pub(crate) fn new() -> Box<Self> {
        Box::new(Self {
            forward,
            count: AtomicU64::new(0),
            messages: Mutex::new(VecDeque::with_capacity(16)),
        })
    }

    /// The callbacks for `fmi2Instantiate`: the C logger, `calloc`/`free`, no `stepFinished`,
    /// and this sink as `componentEnvironment`. The caller keeps the sink (and the returned
    /// struct, boxed) alive as long as the instance.
    pub(crate) fn callbacks(&self) -> fmi2CallbackFunctions {
        fmi2CallbackFunctions {
            logger: Some(exofmu_fmi_import_logger),
            allocateMemory: Some(calloc),
            freeMemory: Some(free),
            stepFinished: None,
            componentEnvironment: std::ptr::from_ref(self).cast_mut().cast::<c_void>(),
        }
    }

    fn lock(&self) -> MutexGuard<'_, VecDeque<LogMessage>> {
        self.messages.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn push(&self, message: LogMessage) {
        let mut messages = self.lock();
        if messages.len() >= MAX_LOG_MESSAGES {
            messages.pop_front();
        }
        messages.push_back(message);
        self.count.fetch_add(1, Ordering::Release);
    }

    /// How many messages have arrived so far (a cheap atomic load; taken before each call).
    pub(crate) fn count(&self) -> u64 {
        self.count.load(Ordering::Acquire)
    }

    /// The text of the most severe message that arrived after `count()` was `before` (the last
    /// one among equally severe), if any.
    pub(crate) fn message_since(&self, before: u64) -> Option<String> {
        let new = usize::try_from(self.count().saturating_sub(before)).unwrap_or(usize::MAX);
        if new == 0 {
            return None;
        }
        let messages = self.lock();
        let skip = messages.len().saturating_sub(new);
        messages
            .iter()
            .skip(skip)
            .enumerate()
            .max_by_key(|(i, m)| (m.status, *i))
            .map(|(_, m)| m.text.clone())
    }

    /// Stores a finished message (FMI 3.0's logger is not variadic: no formatting needed). The
    /// 3.0 status codes 0..4 are the 2.0 ones, so [`LogMessage::status`] keeps its type.
    ///
    /// # Safety
    /// `category` and `message` are NULL or NUL-terminated and valid during the call.
    pub(crate) unsafe fn push_c(
        &self,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
    ) {
        self.push(LogMessage {
            status: fmi2Status(status),
            // SAFETY: per the function's contract.
            category: unsafe { copy_c_string(category) },
            instance_name: String::new(),
            // SAFETY: per the function's contract.
            text: unsafe { copy_c_string(message) },
        });
    }

    pub(crate) fn snapshot(&self) -> Vec<LogMessage> {
        self.lock().iter().cloned().collect()
    }

    pub(crate) fn take(&self) -> Vec<LogMessage> {
        self.lock().drain(..).collect()
    }

    pub(crate) fn last(&self) -> Option<LogMessage> {
        self.lock().back().cloned()
    }
}

/// Copies a C string that may be NULL.
///
/// # Safety
/// `ptr` is NULL or points to a NUL-terminated string that stays valid during the call.
unsafe fn copy_c_string(ptr: *const c_char) -> String {
    if ptr.is_null() {
        String::new()
    } else {
        // SAFETY: non-NULL and NUL-terminated per the caller's contract.
        unsafe { CStr::from_ptr(ptr) }
            .to_string_lossy()
            .into_owned()
    }
}

/// Called by `logger.c` with the formatted message.
///
/// # Safety
/// `sink` is the `componentEnvironment` given to `fmi2Instantiate`, i.e. a live [`LogSink`];
/// `instance_name` and `category` are NULL or NUL-terminated; `text` is NULL or points to `len`
/// readable bytes. All pointers are valid for the duration of the call only.
unsafe extern "C" fn forward(
    sink: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    text: *const c_char,
    len: usize,
) {
    let _ignored = catch_unwind(AssertUnwindSafe(|| {
        if sink.is_null() {
            return;
        }
        // SAFETY: `sink` is the address of the boxed LogSink owned by the instance, which
        // outlives every call into the FMU (it is dropped after fmi2FreeInstance).
        let sink = unsafe { &*sink.cast::<LogSink>() };
        let text = if text.is_null() {
            String::new()
        } else {
            // SAFETY: logger.c passes a buffer with `len` initialized bytes.
            let bytes = unsafe { std::slice::from_raw_parts(text.cast::<u8>(), len) };
            String::from_utf8_lossy(bytes).into_owned()
        };
        sink.push(LogMessage {
            status: fmi2Status(status),
            // SAFETY: the FMU passes NULL or NUL-terminated strings valid during the call.
            category: unsafe { copy_c_string(category) },
            // SAFETY: as above.
            instance_name: unsafe { copy_c_string(instance_name) },
            text,
        });
    }));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_c_shim_formats_and_forwards() {
        let sink = LogSink::new();
        let callbacks = sink.callbacks();
        let Some(logger) = callbacks.logger else {
            panic!("no logger")
        };
        // SAFETY: the arguments match the format; the sink outlives the calls.
        unsafe {
            logger(
                callbacks.componentEnvironment,
                c"inst".as_ptr(),
                fmi2Status::Error,
                c"logStatusError".as_ptr(),
                c"%s = %d (%.1f%%)".as_ptr(),
                c"m1".as_ptr(),
                4 as c_int,
                12.5_f64,
            );
            logger(
                callbacks.componentEnvironment,
                std::ptr::null(),
                fmi2Status::OK,
                std::ptr::null(),
                std::ptr::null(),
            );
        }
        let long = "x".repeat(5000);
        let long_c = std::ffi::CString::new(long.clone()).unwrap_or_default();
        // SAFETY: as above; "%s" with one string argument.
        unsafe {
            logger(
                callbacks.componentEnvironment,
                c"inst".as_ptr(),
                fmi2Status::Warning,
                c"c".as_ptr(),
                c"%s".as_ptr(),
                long_c.as_ptr(),
            );
        }
        let got = sink.snapshot();
        assert_eq!(got.len(), 3);
        assert_eq!(got[0].text, "m1 = 4 (12.5%)");
        assert_eq!(got[0].category, "logStatusError");
        assert_eq!(got[0].instance_name, "inst");
        assert_eq!(got[0].status, fmi2Status::Error);
        assert_eq!(got[1].text, "");
        assert_eq!(got[2].text, long);
        assert_eq!(sink.message_since(0).as_deref(), Some("m1 = 4 (12.5%)"));
        assert_eq!(sink.message_since(2).as_deref(), Some(long.as_str()));
        assert_eq!(sink.message_since(3), None);
    }

    #[test]
    fn the_sink_is_bounded() {
        let sink = LogSink::new();
        for i in 0..MAX_LOG_MESSAGES + 10 {
            sink.push(LogMessage {
                status: fmi2Status::OK,
                category: String::new(),
                instance_name: String::new(),
                text: i.to_string(),
            });
        }
        let got = sink.take();
        assert_eq!(got.len(), MAX_LOG_MESSAGES);
        assert_eq!(got[0].text, "10");
        assert!(sink.snapshot().is_empty());
    }
}
