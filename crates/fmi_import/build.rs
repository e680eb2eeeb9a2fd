//! Compiles `src/logger.c`, the C side of the FMU logger callback: FMI 2's `fmi2CallbackLogger`
//! is C-variadic, which stable Rust can call but not define.

fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .std("c99")
        .warnings(true)
        .extra_warnings(true)
        .compile("fmi_import_logger");
}
