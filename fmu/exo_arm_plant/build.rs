//! The build script: on macOS, the dylib's install name (`../dylib_install_name.rs`).
include!("../dylib_install_name.rs");
