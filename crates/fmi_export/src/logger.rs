//! The host's logger, copied at instantiation: FMI 2.0's variadic `fmi2CallbackLogger` (out of
//! `fmi2CallbackFunctions`) or FMI 3.0's non-variadic `fmi3LogMessageCallback`.

#![allow(unsafe_code)]

use std::ffi::{c_void, CString};

use fmi_ffi::fmi2::{fmi2CallbackLogger, fmi2Status};
use fmi_ffi::fmi3::{fmi3LogMessageCallback, fmi3Status};

/// Log categories this layer declares (`<LogCategories>`).
pub const LOG_CATEGORIES: [(&str, &str); 3] = [
    (
        "logStatusError",
        "Calls that return fmi2Error or fmi2Fatal, with the reason (always logged)",
    ),
    (
        "logStatusWarning",
        "Calls that return fmi2Warning or fmi2Discard",
    ),
    (
        "logEvents",
        "Lifecycle: instantiation, initialization, termination",
    ),
];

/// The host's callback, of either version.
#[derive(Debug, Clone, Copy)]
pub enum Callback {
    /// FMI 2.0: `(env, instanceName, status, category, format, ...)`.
    Fmi2(fmi2CallbackLogger),
    /// FMI 3.0: `(env, status, category, message)`.
    Fmi3(fmi3LogMessageCallback),
}

/// Sends messages to the host.
#[derive(Debug)]
pub struct Logger {
    callback: Option<Callback>,
    environment: *mut c_void,
    instance_name: CString,
    /// Debug logging switched on by the host (`loggingOn`, `fmi2SetDebugLogging`).
    pub logging_on: bool,
    /// Which categories are enabled when `logging_on` (by position in [`LOG_CATEGORIES`]).
    pub enabled: [bool; LOG_CATEGORIES.len()],
}

fn c_string(text: &str) -> CString {
    // An interior NUL would truncate the message; replace it instead of failing.
    CString::new(text.replace('\0', "\u{fffd}")).unwrap_or_default()
}

impl Logger {
    /// A logger calling `callback(environment, instance_name, ...)`.
    pub fn new(
        callback: Option<Callback>,
        environment: *mut c_void,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Self {
            callback,
            environment,
            instance_name: c_string(instance_name),
            logging_on,
            enabled: [true; LOG_CATEGORIES.len()],
        }
    }

    /// Logs `message` in `category` with `status`. Errors are always logged; other categories only
    /// when debug logging is on and the category is enabled.
    pub fn log(&self, status: fmi2Status, category: &str, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        let index = LOG_CATEGORIES.iter().position(|(c, _)| *c == category);
        let always = status >= fmi2Status::Error;
        let wanted = self.logging_on && index.is_none_or(|i| self.enabled[i]);
        if !(always || wanted) {
            return;
        }
        let category = c_string(category);
        let message = c_string(message);
        match callback {
            // SAFETY: `callback` is the host's fmi2CallbackLogger, copied at instantiation, which
            // the standard requires to stay valid for the instance's life. Every string argument is
            // a valid NUL-terminated CString that outlives the call, and the format is the literal
            // "%s" with exactly one string argument, so the host's vsnprintf reads nothing else.
            Callback::Fmi2(f) => unsafe {
                f(
                    self.environment,
                    self.instance_name.as_ptr(),
                    status,
                    category.as_ptr(),
                    c"%s".as_ptr(),
                    message.as_ptr(),
                );
            },
            // SAFETY: as above for the host's fmi3LogMessageCallback (valid for the instance's
            // life); the strings are NUL-terminated CStrings that outlive the call. fmi3Status has
            // fmi2Status's codes 0..4, which is all this layer logs.
            Callback::Fmi3(f) => unsafe {
                f(
                    self.environment,
                    fmi3Status(status.0),
                    category.as_ptr(),
                    message.as_ptr(),
                );
            },
        }
    }

    /// An error in `logStatusError`.
    pub fn error(&self, message: &str) {
        self.log(fmi2Status::Error, "logStatusError", message);
    }

    /// A lifecycle event in `logEvents`.
    pub fn event(&self, message: &str) {
        self.log(fmi2Status::OK, "logEvents", message);
    }
}
