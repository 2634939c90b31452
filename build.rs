//! The FMU library exports the FMI functions and nothing else: symbols that dependencies
//! export from their own archives (fmi-sys's logger callback, for one) are kept local to the
//! library on ELF targets.

fn main() {
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,--exclude-libs,ALL");
    }
}
