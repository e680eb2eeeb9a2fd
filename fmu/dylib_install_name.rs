// The build script of each FMU crate (`include!`d by fmu/<model>/build.rs): on macOS, the dylib's
// install name is @rpath/<model>.dylib, the file name the FMU archive gives it (rustc's default is
// @rpath/lib<model>.dylib; tests/platforms/check_darwin.sh checks it). It is set here rather than
// by fmu/cross.sh because it names the crate, and cross.sh builds the three crates in one cargo
// call. No other target gets a flag.
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=../dylib_install_name.rs");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("macos") {
        println!("cargo:rustc-cdylib-link-arg=-install_name");
        println!(
            "cargo:rustc-cdylib-link-arg=@rpath/{}.dylib",
            env!("CARGO_PKG_NAME")
        );
    }
}
