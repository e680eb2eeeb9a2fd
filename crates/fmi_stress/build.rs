//! Compiles `src/logger.c`: FMI 2's logger callback is C-variadic, which stable Rust cannot define.

fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .std("c99")
        .warnings(true)
        .extra_warnings(true)
        .compile("fmi_stress_logger");
}
