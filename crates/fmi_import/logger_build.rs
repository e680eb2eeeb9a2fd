// The build script of the crates with a C logger shim, `include!`d by crates/fmi_import/build.rs
// and crates/fmi_stress/build.rs after each defines LOGGER_LIBRARY: FMI 2's `fmi2CallbackLogger`
// is C-variadic, which stable Rust can call but not define, so `src/logger.c` formats the message
// and hands it to Rust. It is compiled into the static library LOGGER_LIBRARY.
fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .std("c99")
        .warnings(true)
        .extra_warnings(true)
        .compile(LOGGER_LIBRARY);
}
